// SearchObject: look around with random PTU poses (thesis §7.1.2's "search for an object"); the
// perception agent does the recognising (SIFT) and writes the object to the world model. The
// uTask succeeds when the world model shows evidence of the object newer than the uTask's start,
// and fails after `timeout` seconds of searching (time paused does not count).
#include <cmath>
#include <random>

#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

namespace {

using hal::Step;

class SearchObject final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "SearchObject");
    id_ = p.integer("objectID");
    cls_ = p.text("class").value_or("");
    const double timeout = p.number_or("timeout", 60);
    dwell_ = p.number_or("dwell", 1.0);
    pan_lo_ = p.number_or("panMin", -2.5), pan_hi_ = p.number_or("panMax", 2.5);
    tilt_lo_ = p.number_or("tiltMin", -0.4), tilt_hi_ = p.number_or("tiltMax", 0.2);
    zoom_ = p.number("zoom");
    rng_.seed(static_cast<std::uint32_t>(p.integer("seed").value_or(1)));
    if (p.ok() && !id_ && cls_.empty()) p.require_integer("objectID");  // names what is missing
    if (timeout <= 0) p.invalid("timeout", "must be > 0");
    if (dwell_ < 0) p.invalid("dwell", "must be >= 0");
    if (pan_lo_ > pan_hi_) p.invalid("panMin", "must not exceed panMax");
    if (tilt_lo_ > tilt_hi_) p.invalid("tiltMin", "must not exceed tiltMax");
    std::string name;
    ptu_ = find_resource(ctx, p, "ptu", &name);
    if (!p.ok()) return p.failure();
    if (!ptu_) return fatal("SearchObject", "robot has no '" + name + "' resource");
    world_ = ctx.robot.world();
    if (!world_) return fatal("SearchObject", "robot has no world model");
    start_ = ctx.loop.now();
    deadline_ = start_ + timeout;
    next_view(ctx);
    return step(ctx);
  }
  Step step(hal::UTaskContext& ctx) override {
    const double now = ctx.loop.now();
    if (auto found = fresh_evidence()) {
      driver_.cancel();
      ctx.outputs["objectID"] = static_cast<std::int64_t>(found->id);
      ctx.outputs["x"] = found->pose.x;
      ctx.outputs["y"] = found->pose.y;
      ctx.outputs["z"] = found->pose.z;
      ctx.outputs["views"] = views_;
      return Step::done();
    }
    if (now >= deadline_) {
      driver_.cancel();
      return Step::fail("SearchObject: " + what() + " not found in " + std::to_string(views_) + " views within the timeout",
                        proto::Severity::Fatal);
    }
    if (driver_.finished()) {
      if (driver_.error()) return from_error("SearchObject", *driver_.error());
      if (dwell_end_ < 0) dwell_end_ = now + dwell_;  // arrived: look for a while
      if (now >= dwell_end_) next_view(ctx);
    }
    return Step::running(std::min(deadline_, now + 0.2));
  }
  void pause(hal::UTaskContext& ctx) override {
    driver_.pause();
    paused_at_ = ctx.loop.now();
  }
  void resume(hal::UTaskContext& ctx) override {
    const double held = ctx.loop.now() - paused_at_;
    deadline_ += held;
    if (dwell_end_ >= 0) dwell_end_ += held;
    driver_.resume();
  }
  void abort(hal::UTaskContext&) override { driver_.cancel(); }

 private:
  std::optional<hal::Id> id_;
  std::string cls_;
  std::optional<double> zoom_;
  double dwell_ = 1, pan_lo_ = 0, pan_hi_ = 0, tilt_lo_ = 0, tilt_hi_ = 0;
  double start_ = 0, deadline_ = 0, dwell_end_ = -1, paused_at_ = 0;
  int views_ = 0;
  std::mt19937 rng_;
  hal::Resource* ptu_ = nullptr;
  hal::WorldAccess* world_ = nullptr;
  ReservationDriver driver_;

  std::string what() const { return id_ ? "object " + std::to_string(*id_) : "an object of class '" + cls_ + "'"; }

  std::optional<hal::ObjectInfo> fresh_evidence() const {
    if (id_) {
      auto o = world_->object(*id_);
      if (o && o->pose.stamp > start_) return o;
      return std::nullopt;
    }
    for (auto& o : world_->by_class(cls_))
      if (o.pose.stamp > start_) return o;
    return std::nullopt;
  }

  void next_view(hal::UTaskContext& ctx) {
    std::uniform_real_distribution<double> pan(pan_lo_, pan_hi_), tilt(tilt_lo_, tilt_hi_);
    hal::Target t;
    const auto s = ptu_->state().pose;
    t.location = {pan(rng_), tilt(rng_), zoom_.value_or(s.size() > 2 ? s[2] : 1.0)};
    dwell_end_ = -1;
    ++views_;
    driver_.begin(*ptu_, t, ctx);
  }
};

}  // namespace

void register_search_object(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"SearchObject",
                "",
                "random PTU views until the world model shows fresh evidence of the object (found by a perception agent)",
                {{"objectID", ValueType::Integer, false, "the object to find (required unless class)"},
                 {"class", ValueType::String, false, "or: any object of this world-model class"},
                 {"timeout", ValueType::Double, false, "give up after this much searching [s] (default 60)"},
                 {"dwell", ValueType::Double, false, "look this long at each view [s] (default 1)"},
                 {"panMin", ValueType::Double, false, "random pan range [rad] (default -2.5 .. 2.5)"},
                 {"panMax", ValueType::Double, false, ""},
                 {"tiltMin", ValueType::Double, false, "random tilt range [rad] (default -0.4 .. 0.2)"},
                 {"tiltMax", ValueType::Double, false, ""},
                 {"zoom", ValueType::Double, false, "zoom for the views (default: unchanged)"},
                 {"seed", ValueType::Integer, false, "seed of the random views (default 1)"},
                 {"resource", ValueType::String, false, "Resource to reserve (default \"ptu\")"}},
                {{"objectID", ValueType::Integer, false, "the object found"},
                 {"x", ValueType::Double, false, "its position [m]"},
                 {"y", ValueType::Double, false, ""},
                 {"z", ValueType::Double, false, ""},
                 {"views", ValueType::Integer, false, "PTU views used"}}},
               [] { return std::make_unique<SearchObject>(); });
}

}  // namespace actionpool::utasks::hal_detail
