#pragma once
// KinematicRobot: a small hal::Robot for uTask tests, independent of the simulator core. The base
// and the PTU move straight to their targets at fixed rates on the EventLoop (pausable,
// cancellable, with scripted failures); the camera renders a scene of textured quads with
// sim::render_view from the current base and PTU state; the world model is a map.
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "actionpool/hal/camera_model.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/sim/camera_view.hpp"

namespace actionpool::test {

// A Resource whose state moves towards the target at `rate` per axis (the first two axes of a
// planar resource together, in a straight line). Object targets go through `resolve`.
class KinematicAxes final : public hal::Resource {
 public:
  using Resolve = std::function<std::optional<std::vector<double>>(const hal::Target&)>;
  KinematicAxes(hal::EventLoop& loop, std::string name, std::vector<double> start, std::vector<double> rate, bool planar)
      : loop_(loop), name_(std::move(name)), state_(std::move(start)), rate_(std::move(rate)), planar_(planar) {}

  std::string name() const override { return name_; }
  hal::ResourceState state() const override { return {state_, std::vector<double>(state_.size(), 1e-4), loop_.now()}; }
  hal::Estimate estimate(const hal::ResourceState&, const hal::Target&) const override { return {1, 0, true}; }
  std::unique_ptr<hal::Reservation> reserve(const hal::Target& target, hal::ReserveDone done) override {
    ++reserves;
    auto run = std::make_shared<Run>();
    run->target = target;
    run->done = std::move(done);
    if (!failures.empty()) {
      proto::Error e = failures.front();
      failures.pop_front();
      loop_.post([run, e] {
        if (!run->cancelled) run->done(e);
      });
      return std::make_unique<Handle>(*this, run);
    }
    current_ = run;
    loop_.post([this, w = std::weak_ptr<Run>(run)] { tick(w); });
    return std::make_unique<Handle>(*this, run);
  }

  Resolve resolve;
  std::deque<proto::Error> failures;  // the next reserve() calls fail with these
  int reserves = 0, cancels = 0, pauses = 0, resumes = 0;
  std::vector<double>& raw_state() { return state_; }
  bool moving() const { return current_ && !current_->cancelled && !current_->paused && !current_->finished; }

 private:
  struct Run {
    hal::Target target;
    hal::ReserveDone done;
    bool cancelled = false, paused = false, finished = false;
  };
  class Handle final : public hal::Reservation {
   public:
    Handle(KinematicAxes& o, std::shared_ptr<Run> r) : o_(o), r_(std::move(r)) {}
    void cancel() override {
      ++o_.cancels;
      r_->cancelled = true;
    }
    void pause() override {
      ++o_.pauses;
      r_->paused = true;
    }
    void resume() override {
      ++o_.resumes;
      if (!r_->paused) return;
      r_->paused = false;
      o_.loop_.post([&o = o_, w = std::weak_ptr<Run>(r_)] { o.tick(w); });
    }

   private:
    KinematicAxes& o_;
    std::shared_ptr<Run> r_;
  };
  static constexpr double kDt = 0.05;

  void tick(const std::weak_ptr<Run>& w) {
    auto run = w.lock();
    if (!run || run->cancelled || run->paused || run->finished) return;
    std::vector<double> goal = state_;
    if (run->target.object_id) {
      auto g = resolve ? resolve(run->target) : std::nullopt;
      if (!g) {
        run->finished = true;
        run->done(proto::Error{name_ + ": unknown object " + std::to_string(*run->target.object_id), proto::Severity::Fatal, name_});
        return;
      }
      goal = *g;
    } else {
      for (std::size_t i = 0; i < goal.size() && i < run->target.location.size(); ++i) goal[i] = run->target.location[i];
    }
    bool there = true;
    std::size_t i = 0;
    if (planar_) {
      const double dx = goal[0] - state_[0], dy = goal[1] - state_[1], d = std::hypot(dx, dy), step = rate_[0] * kDt;
      if (d > step) {
        state_[0] += dx / d * step, state_[1] += dy / d * step;
        there = false;
      } else {
        state_[0] = goal[0], state_[1] = goal[1];
      }
      i = 2;
    }
    for (; i < state_.size(); ++i) {
      const double d = goal[i] - state_[i], step = rate_[i] * kDt;
      if (std::abs(d) > step) {
        state_[i] += std::copysign(step, d);
        there = false;
      } else {
        state_[i] = goal[i];
      }
    }
    if (there) {
      run->finished = true;
      run->done(proto::Status{});
      return;
    }
    loop_.call_after(kDt, [this, w] { tick(w); });
  }

  hal::EventLoop& loop_;
  std::string name_;
  std::vector<double> state_, rate_;
  bool planar_;
  std::shared_ptr<Run> current_;
};

class KinematicRobot final : public hal::Robot {
 public:
  explicit KinematicRobot(hal::EventLoop& loop)
      : loop_(loop),
        base_(loop, "base", {0, 0, 0}, {0.5, 0.5, 1.0}, true),
        ptu_(loop, "ptu", {0, 0, 1}, {1.5, 1.0, 5.0}, false),
        loc_(*this),
        cam_(*this),
        world_(*this) {
    base_.resolve = [this](const hal::Target& t) -> std::optional<std::vector<double>> {
      auto o = world_.object(*t.object_id);
      if (!o) return std::nullopt;
      const auto& s = base_.raw_state();
      const double dx = o->pose.x - s[0], dy = o->pose.y - s[1], d = std::hypot(dx, dy);
      if (d < 0.6) return std::vector<double>{s[0], s[1], s[2]};
      return std::vector<double>{o->pose.x - dx / d * 0.6, o->pose.y - dy / d * 0.6, std::atan2(dy, dx)};
    };
    ptu_.resolve = [this](const hal::Target& t) -> std::optional<std::vector<double>> {
      auto o = world_.object(*t.object_id);
      if (!o) return std::nullopt;
      const hal::Pose2 at = loc_.pose().pose;
      const double dx = o->pose.x - at.x - geometry.ptu_in_robot.x, dy = o->pose.y - at.y;
      const double zoom = t.location.size() > 2 ? t.location[2] : ptu_.raw_state()[2];
      return std::vector<double>{std::remainder(std::atan2(dy, dx) - at.theta, 2 * M_PI),
                                 std::atan2(o->pose.z - geometry.height_above_floor, std::hypot(dx, dy)), zoom};
    };
  }

  std::string name() const override { return "kinematic"; }
  hal::Resource* resource(std::string_view n) override {
    if (n == "base") return &base_;
    if (n == "ptu") return &ptu_;
    return nullptr;
  }
  hal::Localization* localization() override { return &loc_; }
  hal::Laser* laser() override { return nullptr; }
  hal::Camera* camera() override { return has_camera ? &cam_ : nullptr; }
  hal::Bumper* bumper() override { return nullptr; }
  hal::Speaker* speaker() override { return has_speaker ? &speaker_ : nullptr; }
  hal::WorldAccess* world() override { return &world_; }

  KinematicAxes& base() { return base_; }
  KinematicAxes& ptu() { return ptu_; }
  void set_pose(double x, double y, double theta) { base_.raw_state() = {x, y, theta}; }
  void put(const hal::ObjectInfo& o) { world_.objects[o.id] = o; }
  void remove(hal::Id id) { world_.objects.erase(id); }
  hal::ObjectInfo& at(hal::Id id) { return world_.objects.at(id); }  // throws if absent
  // The camera's view now (ground truth: the robot's pose here is exact).
  hal::CameraModel camera_model_now() {
    hal::Image probe;
    fill_pose(probe);
    return hal::camera_model(probe);
  }

  hal::CameraGeometry geometry;                 // what camera()->geometry() reports
  std::vector<sim::TexturedQuad> scene;         // what the camera sees
  bool has_camera = true, has_speaker = true, camera_broken = false;
  std::vector<std::string> said;
  std::vector<std::pair<hal::Id, int>> textures_stored;  // (object, image width)
  std::optional<proto::Error> store_error;

 private:
  void fill_pose(hal::Image& im) {
    const auto& p = ptu_.raw_state();
    im.width = geometry.width;
    im.height = geometry.height;
    im.pan = p[0], im.tilt = p[1], im.zoom = p[2];
    im.hfov = geometry.hfov(p[2]);
    im.camera_height = geometry.height_above_floor;
    im.robot_pose = loc_.pose().pose;
    im.ptu_in_robot = geometry.ptu_in_robot;
  }

  struct Loc final : hal::Localization {
    explicit Loc(KinematicRobot& r) : r_(r) {}
    hal::PoseEstimate pose() const override {
      hal::PoseEstimate e;
      const auto& s = r_.base_.raw_state();
      e.stamp = r_.loop_.now();
      e.pose = {s[0], s[1], s[2]};
      return e;
    }
    KinematicRobot& r_;
  };
  struct Cam final : hal::Camera {
    explicit Cam(KinematicRobot& r) : r_(r) {}
    hal::Image capture() override {
      hal::Image im;
      if (r_.camera_broken) return im;
      r_.fill_pose(im);
      im.stamp = r_.loop_.now();
      const hal::CameraModel m = hal::camera_model(im);
      sim::CameraPose pose;
      pose.position = Eigen::Vector3d(m.position[0], m.position[1], m.position[2]);
      pose.yaw = m.yaw, pose.pitch = m.pitch;
      sim::CameraIntrinsics k;
      k.width = im.width, k.height = im.height, k.hfov = im.hfov;
      const cv::Mat img = sim::render_view(r_.scene, pose, k);
      im.bgr.assign(img.data, img.data + img.total() * 3);
      return im;
    }
    hal::CameraGeometry geometry() const override { return r_.geometry; }
    KinematicRobot& r_;
  };
  struct Spk final : hal::Speaker {
    explicit Spk(KinematicRobot& r) : r_(r) {}
    void say(const std::string& text) override { r_.said.push_back(text); }
    KinematicRobot& r_;
  };
  struct World final : hal::WorldAccess {
    explicit World(KinematicRobot& r) : r_(r) {}
    std::optional<hal::ObjectInfo> object(hal::Id id) const override {
      auto it = objects.find(id);
      if (it == objects.end()) return std::nullopt;
      return it->second;
    }
    std::vector<hal::ObjectInfo> by_class(std::string_view cls) const override {
      std::vector<hal::ObjectInfo> out;
      for (const auto& [id, o] : objects)
        if (o.cls == cls) out.push_back(o);
      return out;
    }
    proto::Status store_texture(hal::Id id, const hal::Image& image, bool) override {
      if (r_.store_error) return *r_.store_error;
      if (!objects.contains(id)) return proto::Error{"no object " + std::to_string(id), proto::Severity::Recoverable, "world"};
      r_.textures_stored.emplace_back(id, image.width);
      return {};
    }
    KinematicRobot& r_;
    std::map<hal::Id, hal::ObjectInfo> objects;
  };

  hal::EventLoop& loop_;
  KinematicAxes base_, ptu_;
  Loc loc_;
  Cam cam_;
  Spk speaker_{*this};
  World world_;
};

}  // namespace actionpool::test
