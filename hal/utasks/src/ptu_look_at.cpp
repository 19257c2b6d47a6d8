// PtuLookAt: reserve the PTU to pan/tilt/zoom, or to look at an object or a world point.
#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

std::optional<hal::Target> ptu_target(hal::UTaskContext& ctx, Params& p, const hal::Resource& ptu) {
  const auto state = ptu.state().pose;
  const double cur_pan = state.size() > 0 ? state[0] : 0, cur_tilt = state.size() > 1 ? state[1] : 0;
  const double cur_zoom = state.size() > 2 ? state[2] : 1;
  const auto zoom = p.number("zoom");
  if (zoom && *zoom <= 0) p.invalid("zoom", "must be > 0");
  hal::Target t;
  if (auto id = p.integer("objectID")) {
    t.object_id = *id;
    if (zoom) t.location = {cur_pan, cur_tilt, *zoom};  // the PTU Resource reads the zoom from location[2]
  } else if (p.has("x") || p.has("y") || p.has("z")) {
    auto x = p.require_number("x"), y = p.require_number("y");
    if (!x || !y) return std::nullopt;
    auto pose = robot_pose(ctx.robot);
    if (!pose) {
      p.invalid("x", "cannot be looked at: the robot has no pose (no localisation, no base)");
      return std::nullopt;
    }
    const hal::CameraGeometry cam = ctx.robot.camera() ? ctx.robot.camera()->geometry() : hal::CameraGeometry{};
    double pan = 0, tilt = 0;
    look_at(cam, *pose, *x, *y, p.number_or("z", cam.height_above_floor), &pan, &tilt);
    t.location = {pan, tilt, zoom.value_or(cur_zoom)};
  } else if (p.has("pan") || p.has("tilt")) {
    t.location = {p.number_or("pan", cur_pan), p.number_or("tilt", cur_tilt), zoom.value_or(cur_zoom)};
  } else if (zoom) {
    t.location = {cur_pan, cur_tilt, *zoom};
  } else {
    return std::nullopt;
  }
  if (auto sigma = p.number("sigma")) {
    if (*sigma <= 0) p.invalid("sigma", "must be > 0");
    t.sigma = {*sigma, *sigma};
  }
  if (!p.ok()) return std::nullopt;
  return t;
}

namespace {

using hal::Step;

class PtuLookAt final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "PtuLookAt");
    std::string name;
    hal::Resource* ptu = find_resource(ctx, p, "ptu", &name);
    if (!p.ok()) return p.failure();
    if (!ptu) return fatal("PtuLookAt", "robot has no '" + name + "' resource");
    auto target = ptu_target(ctx, p, *ptu);
    if (!p.ok()) return p.failure();
    if (!target) return Step::fail("PtuLookAt: parameter 'pan' (or 'objectID', or 'x'/'y'/'z') is missing",
                                   proto::Severity::Recoverable);
    ptu_ = ptu;
    driver_.begin(*ptu, *target, ctx);
    return step(ctx);
  }
  Step step(hal::UTaskContext& ctx) override {
    if (!driver_.finished()) return Step::running(ctx.loop.now() + kPoll);
    if (driver_.error()) return from_error("PtuLookAt", *driver_.error());
    const auto s = ptu_->state().pose;
    if (s.size() >= 3) {
      ctx.outputs["pan"] = s[0];
      ctx.outputs["tilt"] = s[1];
      ctx.outputs["zoom"] = s[2];
    }
    return Step::done();
  }
  void pause(hal::UTaskContext&) override { driver_.pause(); }
  void resume(hal::UTaskContext&) override { driver_.resume(); }
  void abort(hal::UTaskContext&) override { driver_.cancel(); }

 private:
  hal::Resource* ptu_ = nullptr;
  ReservationDriver driver_;
};

}  // namespace

std::vector<hal::UTaskParam> pointing_params() {
  using proto::ValueType;
  return {{"pan", ValueType::Double, false, "pan [rad] (with tilt, zoom; unspecified axes keep their value)"},
          {"tilt", ValueType::Double, false, "tilt [rad], up positive"},
          {"zoom", ValueType::Double, false, "zoom factor (1 = widest)"},
          {"objectID", ValueType::Integer, false, "look at this world-model object (followed while moving)"},
          {"x", ValueType::Double, false, "look at world point (x, y, z) [m]"},
          {"y", ValueType::Double, false, "world point y [m]"},
          {"z", ValueType::Double, false, "world point z [m] (default: camera height)"},
          {"sigma", ValueType::Double, false, "pan/tilt tolerance [rad]"},
          {"resource", ValueType::String, false, "Resource to reserve (default \"ptu\")"}};
}

void register_ptu_look_at(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"PtuLookAt",
                "",
                "reserve the PTU to pan/tilt/zoom, or to look at an object or a world point",
                pointing_params(),
                {{"pan", ValueType::Double, false, "reached pan [rad]"},
                 {"tilt", ValueType::Double, false, "reached tilt [rad]"},
                 {"zoom", ValueType::Double, false, "reached zoom"}}},
               [] { return std::make_unique<PtuLookAt>(); });
}

}  // namespace actionpool::utasks::hal_detail
