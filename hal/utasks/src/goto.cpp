// Goto: reserve the base to a pose or to an object (thesis §7.1.1 / §7.2.1 pose reservation).
#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

namespace {

using hal::Step;

class Goto final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "Goto");
    hal::Target target;
    if (auto id = p.integer("objectID")) {
      target.object_id = *id;
    } else if (p.ok()) {
      auto x = p.require_number("x"), y = p.require_number("y");
      if (x && y) target.location = {*x, *y};
      if (auto theta = p.number("theta"); theta && x && y) target.location.push_back(*theta);
    }
    const double sxy = p.number_or("sigmaXY", -1), sth = p.number_or("sigmaTheta", -1);
    if (sxy > 0 || sth > 0) {
      target.sigma = {sxy > 0 ? sxy : 0.15, sxy > 0 ? sxy : 0.15};
      if (sth > 0) target.sigma.push_back(sth);
    }
    std::string name;
    hal::Resource* base = find_resource(ctx, p, "base", &name);
    if (!p.ok()) return p.failure();
    if (!base) return fatal("Goto", "robot has no '" + name + "' resource");
    driver_.begin(*base, target, ctx);
    return step(ctx);
  }
  Step step(hal::UTaskContext& ctx) override {
    if (!driver_.finished()) return Step::running(ctx.loop.now() + kPoll);
    if (driver_.error()) return from_error("Goto", *driver_.error());
    if (auto pose = robot_pose(ctx.robot)) {
      ctx.outputs["x"] = pose->x;
      ctx.outputs["y"] = pose->y;
      ctx.outputs["theta"] = pose->theta;
    }
    return Step::done();
  }
  void pause(hal::UTaskContext&) override { driver_.pause(); }
  void resume(hal::UTaskContext&) override { driver_.resume(); }
  void abort(hal::UTaskContext&) override { driver_.cancel(); }

 private:
  ReservationDriver driver_;
};

}  // namespace

void register_goto(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"Goto",
                "",
                "reserve the base (the `resource` parameter, default \"base\") to a pose or to an object",
                {{"x", ValueType::Double, false, "target x in the map [m] (required unless objectID)"},
                 {"y", ValueType::Double, false, "target y in the map [m] (required unless objectID)"},
                 {"theta", ValueType::Double, false, "target heading [rad]; any heading if absent"},
                 {"objectID", ValueType::Integer, false, "go to this world-model object instead of (x, y)"},
                 {"sigmaXY", ValueType::Double, false, "position tolerance [m] (default: the resource's)"},
                 {"sigmaTheta", ValueType::Double, false, "heading tolerance [rad]"},
                 {"resource", ValueType::String, false, "Resource to reserve (default \"base\")"}},
                {{"x", ValueType::Double, false, "reached x [m]"},
                 {"y", ValueType::Double, false, "reached y [m]"},
                 {"theta", ValueType::Double, false, "reached heading [rad]"}}},
               [] { return std::make_unique<Goto>(); });
}

}  // namespace actionpool::utasks::hal_detail
