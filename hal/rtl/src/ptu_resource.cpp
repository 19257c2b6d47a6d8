#include "actionpool/rtl/ptu_resource.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "actionpool/rtl/vec2.hpp"

namespace actionpool::rtl {

PtuPose look_at(const hal::Pose2& robot, double x, double y, double z, const PtuLimits& lim, double zoom) {
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const double px = robot.x + c * lim.mount_x - s * lim.mount_y;  // PTU position in the world
  const double py = robot.y + s * lim.mount_x + c * lim.mount_y;
  const double dx = x - px, dy = y - py;
  PtuPose p;
  p.pan = wrap_angle(std::atan2(dy, dx) - robot.theta);
  p.tilt = std::atan2(z - lim.camera_height, std::hypot(dx, dy));
  p.zoom = zoom;
  return p;
}

struct PtuResource::Run {
  hal::Target target;
  hal::ReserveDone done;
  PtuPose goal;
  double sp = 0.02, st = 0.02, sz = 0.1;
  double deadline = 0;
  bool paused = false, over = false;
  hal::EventLoop::TimerId timer = 0;
};

class PtuReservation final : public hal::Reservation {
 public:
  PtuReservation(PtuResource& owner, std::weak_ptr<PtuResource::Run> run) : owner_(owner), run_(std::move(run)) {}
  void cancel() override {
    if (auto r = run_.lock()) {
      r->done = nullptr;
      owner_.finish(r, proto::Status{});
    }
  }
  void pause() override {
    if (auto r = run_.lock()) {
      r->paused = true;
      owner_.driver_.set_target(owner_.driver_.current());  // hold where it is
    }
  }
  void resume() override {
    if (auto r = run_.lock()) r->paused = false;
  }

 private:
  PtuResource& owner_;
  std::weak_ptr<PtuResource::Run> run_;
};

PtuResource::PtuResource(hal::EventLoop& loop, PtuDriver& driver, const hal::Localization* localization,
                         PtuParams params, const hal::ObjectLocator* locator)
    : loop_(loop), driver_(driver), localization_(localization), params_(params), locator_(locator) {}

PtuResource::~PtuResource() {
  if (run_) {
    loop_.cancel(run_->timer);
    run_->over = true;
  }
}

hal::ResourceState PtuResource::state() const {
  const PtuPose p = driver_.current();
  return {{p.pan, p.tilt, p.zoom}, {1e-6, 1e-6, 1e-4}, loop_.now()};
}

proto::Result<PtuPose> PtuResource::resolve(const hal::Target& t, const PtuPose& current) const {
  const PtuLimits lim = driver_.limits();
  PtuPose want = current;
  if (t.object_id && !t.is_self()) {
    if (!locator_) return proto::Error{"ptu: no world model to look up object " + std::to_string(*t.object_id), proto::Severity::Fatal, "ptu"};
    auto o = locator_->locate(*t.object_id);
    if (!o) return proto::Error{"ptu: object " + std::to_string(*t.object_id) + " is not in the world model", proto::Severity::Fatal, "ptu"};
    const hal::Pose2 robot = localization_ ? localization_->pose().pose : hal::Pose2{};
    want = look_at(robot, o->x, o->y, o->z, lim, t.location.size() >= 3 ? t.location[2] : current.zoom);
  } else if (t.is_self()) {
    return current;
  } else {
    if (t.location.empty()) return proto::Error{"ptu: target needs location=\"pan, tilt[, zoom]\"", proto::Severity::Fatal, "ptu"};
    want.pan = t.location[0];
    if (t.location.size() > 1) want.tilt = t.location[1];
    if (t.location.size() > 2) want.zoom = t.location[2];
  }
  std::ostringstream m;
  if (want.pan < lim.pan_min - 1e-9 || want.pan > lim.pan_max + 1e-9)
    m << "ptu: pan " << want.pan << " rad is outside [" << lim.pan_min << ", " << lim.pan_max << "]";
  else if (want.tilt < lim.tilt_min - 1e-9 || want.tilt > lim.tilt_max + 1e-9)
    m << "ptu: tilt " << want.tilt << " rad is outside [" << lim.tilt_min << ", " << lim.tilt_max << "]";
  else if (want.zoom < lim.zoom_min - 1e-9 || want.zoom > lim.zoom_max + 1e-9)
    m << "ptu: zoom " << want.zoom << " is outside [" << lim.zoom_min << ", " << lim.zoom_max << "]";
  if (!m.str().empty()) return proto::Error{m.str(), proto::Severity::Fatal, "ptu"};
  return want;
}

hal::Estimate PtuResource::estimate(const hal::ResourceState& from, const hal::Target& target) const {
  PtuPose cur;
  if (from.pose.size() > 0) cur.pan = from.pose[0];
  if (from.pose.size() > 1) cur.tilt = from.pose[1];
  if (from.pose.size() > 2) cur.zoom = from.pose[2];
  auto r = resolve(target, cur);
  if (!r.ok()) return {0, 0, false};
  const PtuPose g = r.value();
  const PtuLimits lim = driver_.limits();
  // The axes move at the same time: the slowest one decides, plus the zoom (thesis §5.1, SPEC §1.1).
  const double t = std::max(std::abs(g.pan - cur.pan) / lim.pan_rate, std::abs(g.tilt - cur.tilt) / lim.tilt_rate) +
                   std::abs(g.zoom - cur.zoom) / lim.zoom_rate;
  return {t, 0.01 * t * t + 1e-4, true};
}

std::unique_ptr<hal::Reservation> PtuResource::reserve(const hal::Target& target, hal::ReserveDone done) {
  if (run_ && !run_->over) finish(run_, proto::Error{"ptu: superseded by a new reservation", proto::Severity::Fatal, "ptu"});
  auto run = std::make_shared<Run>();
  run->target = target;
  run->done = std::move(done);
  run->sp = target.sigma.size() > 0 ? target.sigma[0] : params_.default_sigma;
  run->st = target.sigma.size() > 1 ? target.sigma[1] : run->sp;
  run->sz = target.sigma.size() > 2 ? target.sigma[2] : 0.1;
  run_ = run;
  const hal::Estimate e = estimate(state(), target);
  run->deadline = loop_.now() + std::max(params_.timeout_min, 3 * e.time);
  run->timer = loop_.post([this, run] { tick(run); });
  return std::make_unique<PtuReservation>(*this, run);
}

void PtuResource::finish(const std::shared_ptr<Run>& run, proto::Status status) {
  if (run->over) return;
  run->over = true;
  loop_.cancel(run->timer);
  if (!status.ok()) driver_.set_target(driver_.current());
  auto done = std::move(run->done);
  run->done = nullptr;
  if (done) done(std::move(status));
}

void PtuResource::tick(const std::shared_ptr<Run>& run) {
  if (run->over) return;
  const double now = loop_.now();
  run->timer = loop_.call_at(now + params_.control_period, [this, run] { tick(run); });
  if (run->paused) return;
  const PtuPose cur = driver_.current();
  auto r = resolve(run->target, cur);  // every step: a moving object is followed
  if (!r.ok()) return finish(run, r.error());
  run->goal = r.value();
  driver_.set_target(run->goal);
  if (std::abs(cur.pan - run->goal.pan) <= run->sp && std::abs(cur.tilt - run->goal.tilt) <= run->st &&
      std::abs(cur.zoom - run->goal.zoom) <= run->sz)
    return finish(run, proto::Status{});
  if (now > run->deadline) return finish(run, proto::Error{"ptu: did not reach the target in time", proto::Severity::Fatal, "ptu"});
}

}  // namespace actionpool::rtl
