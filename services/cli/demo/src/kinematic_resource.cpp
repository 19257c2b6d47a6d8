#include "actionpool/demo/kinematic_resource.hpp"

#include <algorithm>
#include <cmath>

namespace actionpool::demo {

struct KinematicResource::Motion {
  KinematicResource* owner = nullptr;
  std::vector<double> from, to;
  double start = 0;      // when the current leg started
  double duration = 0;   // of the current leg
  double paused_at = -1;
  hal::EventLoop::TimerId timer = 0;
  hal::ReserveDone done;
  bool active = true;

  double progress(double now) const {
    const double t = paused_at >= 0 ? paused_at : now;
    return duration <= 0 ? 1.0 : std::clamp((t - start) / duration, 0.0, 1.0);
  }
  std::vector<double> pose_at(double now) const {
    const double f = progress(now);
    std::vector<double> p = from;
    for (std::size_t i = 0; i < p.size() && i < to.size(); ++i) p[i] = from[i] + f * (to[i] - from[i]);
    return p;
  }
};

namespace {
double planar(const std::vector<double>& a, const std::vector<double>& b) {
  const double dx = (b.size() > 0 ? b[0] : 0) - (a.size() > 0 ? a[0] : 0);
  const double dy = (b.size() > 1 ? b[1] : 0) - (a.size() > 1 ? a[1] : 0);
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

class KinematicReservation final : public hal::Reservation {
 public:
  explicit KinematicReservation(std::shared_ptr<KinematicResource::Motion> m) : m_(std::move(m)) {}
  ~KinematicReservation() override = default;
  void cancel() override {
    if (!m_->active) return;
    auto* r = m_->owner;
    r->settle(*m_);
    r->loop_.cancel(m_->timer);
    m_->active = false;
    if (r->motion_ == m_) r->motion_.reset();
  }
  void pause() override {
    if (!m_->active || m_->paused_at >= 0) return;
    m_->paused_at = m_->owner->loop_.now();
    m_->owner->loop_.cancel(m_->timer);
  }
  void resume() override {
    if (!m_->active || m_->paused_at < 0) return;
    auto* r = m_->owner;
    const double done_part = m_->progress(r->loop_.now());
    const auto here = m_->pose_at(r->loop_.now());
    r->travelled_ += planar(m_->from, here);  // the next leg starts here
    m_->from = here;
    const double remaining = m_->duration * (1.0 - done_part);
    m_->start = r->loop_.now();
    m_->duration = remaining;
    m_->paused_at = -1;
    std::weak_ptr<KinematicResource::Motion> w = m_;
    m_->timer = r->loop_.call_after(remaining, [w] {
      if (auto m = w.lock(); m && m->active) {
        m->owner->settle(*m);
        m->active = false;
        if (m->owner->motion_ == m) m->owner->motion_.reset();
        m->done(proto::Status{});
      }
    });
  }

 private:
  std::shared_ptr<KinematicResource::Motion> m_;
};

KinematicResource::KinematicResource(hal::EventLoop& loop, KinematicConfig config, const hal::ObjectLocator* locator)
    : loop_(loop), config_(std::move(config)), locator_(locator), pose_(config_.pose) {}

KinematicResource::~KinematicResource() {
  if (motion_) {
    loop_.cancel(motion_->timer);
    motion_->active = false;
  }
}

void KinematicResource::settle(Motion& m) const {
  auto* self = const_cast<KinematicResource*>(this);
  const auto p = m.pose_at(loop_.now());
  self->travelled_ += planar(m.from, p);
  self->pose_ = p;
}

hal::ResourceState KinematicResource::state() const {
  hal::ResourceState s;
  s.pose = motion_ && motion_->active ? motion_->pose_at(loop_.now()) : pose_;
  s.variance.assign(s.pose.size(), 0.0);
  s.stamp = loop_.now();
  return s;
}

std::optional<std::vector<double>> KinematicResource::goal_of(const hal::Target& target) const {
  if (target.object_id) {
    if (!locator_) return std::nullopt;
    auto p = locator_->locate(*target.object_id);
    if (!p) return std::nullopt;
    return std::vector<double>{p->x, p->y, p->yaw};
  }
  return target.location;
}

double KinematicResource::travel_time(const std::vector<double>& from, const std::vector<double>& to) const {
  double t = planar(from, to) / std::max(config_.speed, 1e-9);
  if (config_.turn_rate > 0 && from.size() > 2 && to.size() > 2) {
    double d = std::remainder(to[2] - from[2], 2 * M_PI);
    t += std::abs(d) / config_.turn_rate;
  }
  return t;
}

hal::Estimate KinematicResource::estimate(const hal::ResourceState& from, const hal::Target& target) const {
  hal::Estimate e;
  if (target.is_self()) return e;
  auto goal = goal_of(target);
  if (!goal) {
    e.reachable = false;
    return e;
  }
  e.time = travel_time(from.pose, *goal);
  const double sd = config_.time_stddev_ratio * e.time;
  e.variance = sd * sd;
  return e;
}

void KinematicResource::estimate_batch(const hal::ResourceState& from, std::span<const hal::Target* const> targets,
                                       std::span<hal::Estimate> out) const {
  const std::size_t n = std::min(targets.size(), out.size());
  const double fx = from.pose.size() > 0 ? from.pose[0] : 0, fy = from.pose.size() > 1 ? from.pose[1] : 0;
  const double inv_speed = 1.0 / std::max(config_.speed, 1e-9);
  const double r2 = config_.time_stddev_ratio * config_.time_stddev_ratio;
  const bool turns = config_.turn_rate > 0 && from.pose.size() > 2;
  for (std::size_t i = 0; i < n; ++i) {
    const hal::Target& t = *targets[i];
    if (t.object_id || turns || t.location.size() < 2) {  // the general path
      out[i] = estimate(from, t);
      continue;
    }
    const double dx = t.location[0] - fx, dy = t.location[1] - fy;
    const double time = std::sqrt(dx * dx + dy * dy) * inv_speed;
    out[i] = hal::Estimate{time, r2 * time * time, true};
  }
}

std::unique_ptr<hal::Reservation> KinematicResource::reserve(const hal::Target& target, hal::ReserveDone done) {
  if (motion_) {  // a new reservation replaces the old one (the pool cancels first anyway)
    settle(*motion_);
    loop_.cancel(motion_->timer);
    motion_->active = false;
    motion_.reset();
  }
  auto m = std::make_shared<Motion>();
  m->owner = this;
  m->from = pose_;
  m->done = std::move(done);
  auto goal = target.is_self() ? std::optional<std::vector<double>>(pose_) : goal_of(target);
  if (!goal) {
    m->active = false;
    auto d = m->done;
    const std::string what = target.object_id ? "object " + std::to_string(*target.object_id) + " is not known"
                                              : std::string("no target location");
    loop_.post([d, what, n = config_.name] { d(proto::Error{"cannot reserve " + n + ": " + what, proto::Severity::Fatal, "resource " + n}); });
    return std::make_unique<KinematicReservation>(m);
  }
  m->to = m->from;
  for (std::size_t i = 0; i < m->to.size() && i < goal->size(); ++i) m->to[i] = (*goal)[i];
  if (config_.turn_rate <= 0 && m->to.size() > 2 && goal->size() > 2) m->to[2] = (*goal)[2];
  m->start = loop_.now();
  m->duration = travel_time(m->from, m->to);
  motion_ = m;
  std::weak_ptr<Motion> w = m;
  m->timer = loop_.call_after(m->duration, [w] {
    if (auto mm = w.lock(); mm && mm->active) {
      mm->owner->settle(*mm);
      mm->active = false;
      if (mm->owner->motion_ == mm) mm->owner->motion_.reset();
      mm->done(proto::Status{});
    }
  });
  return std::make_unique<KinematicReservation>(m);
}

}  // namespace actionpool::demo
