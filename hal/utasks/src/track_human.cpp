// TrackHuman: keep the PTU on a human of the world model (thesis §7.2.3 "Track Human" Action)
// until aborted (the "human too far" EL removes the Action) or the human is gone — no longer in
// the world model, or no evidence of it for `lostAfter` seconds.
#include <cmath>
#include <limits>

#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

namespace {

using hal::Step;

class TrackHuman final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "TrackHuman");
    auto id = p.integer("objectID");
    lost_after_ = p.number_or("lostAfter", 2.0);
    period_ = p.number_or("period", 0.2);
    const auto duration = p.number("duration");
    if (lost_after_ <= 0) p.invalid("lostAfter", "must be > 0");
    if (period_ <= 0) p.invalid("period", "must be > 0");
    std::string name;
    ptu_ = find_resource(ctx, p, "ptu", &name);
    if (!p.ok()) return p.failure();
    if (!ptu_) return fatal("TrackHuman", "robot has no '" + name + "' resource");
    world_ = ctx.robot.world();
    if (!world_) return fatal("TrackHuman", "robot has no world model");
    start_ = ctx.loop.now();
    end_ = duration ? start_ + *duration : std::numeric_limits<double>::infinity();
    if (!id) id = nearest_human(ctx);
    ctx.outputs["objectID"] = static_cast<std::int64_t>(id.value_or(0));
    if (!id) return Step::done();  // nobody to track: the human is already gone
    human_ = *id;
    return step(ctx);
  }
  Step step(hal::UTaskContext& ctx) override {
    const double now = ctx.loop.now();
    ctx.outputs["duration"] = now - start_;
    if (gone(now) || now >= end_) {
      driver_.cancel();
      return Step::done();
    }
    if (driver_.finished() && driver_.error()) {
      // The Resource cannot resolve the human any more (left the world model between checks).
      if (gone(now)) return Step::done();
      return from_error("TrackHuman", *driver_.error());
    }
    // Re-aim every period: a reservation that has reached the human ends, the next one (not
    // before the period is up, so an aimed PTU does not spin in zero time) follows it.
    if (!driver_.active() && now >= next_aim_) {
      hal::Target t;
      t.object_id = human_;
      driver_.begin(*ptu_, t, ctx);
      next_aim_ = now + period_;
    }
    return Step::running(std::min(end_, driver_.active() ? now + period_ : next_aim_));
  }
  void pause(hal::UTaskContext&) override { driver_.cancel(); }  // hold the PTU where it is
  void resume(hal::UTaskContext&) override {}                  // the next step re-aims
  void abort(hal::UTaskContext&) override { driver_.cancel(); }

 private:
  hal::Resource* ptu_ = nullptr;
  hal::WorldAccess* world_ = nullptr;
  hal::Id human_ = 0;
  double lost_after_ = 2, period_ = 0.2, start_ = 0, end_ = 0, next_aim_ = 0;
  ReservationDriver driver_;

  bool gone(double now) const {
    const auto o = world_->object(human_);
    return !o || (o->pose.stamp > 0 && now - o->pose.stamp > lost_after_);
  }
  std::optional<hal::Id> nearest_human(hal::UTaskContext& ctx) const {
    const auto at = robot_pose(ctx.robot);
    std::optional<hal::Id> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (const auto& h : world_->by_class("human")) {
      const double d = at ? std::hypot(h.pose.x - at->x, h.pose.y - at->y) : 0;
      if (d < best_d) best_d = d, best = h.id;
    }
    return best;
  }
};

}  // namespace

void register_track_human(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"TrackHuman",
                "",
                "keep the PTU on a human until aborted or the human is gone from the world model",
                {{"objectID", ValueType::Integer, false, "the human to track (default: the nearest object of class human)"},
                 {"lostAfter", ValueType::Double, false, "gone when its evidence is older than this [s] (default 2)"},
                 {"period", ValueType::Double, false, "re-aim period [s] (default 0.2)"},
                 {"duration", ValueType::Double, false, "stop (successfully) after this long [s]; default: never"},
                 {"resource", ValueType::String, false, "Resource to reserve (default \"ptu\")"}},
                {{"objectID", ValueType::Integer, false, "the human tracked (0: none found)"},
                 {"duration", ValueType::Double, false, "how long it was tracked [s]"}}},
               [] { return std::make_unique<TrackHuman>(); });
}

}  // namespace actionpool::utasks::hal_detail
