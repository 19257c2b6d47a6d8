#pragma once
// Shared set-up for the simulator tests: load a shipped world, build a SimRobot on a VirtualLoop,
// and drive the base Resource to a target until it reports.
#include <doctest/doctest.h>

#include <optional>
#include <string>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/sim/sim_robot.hpp"

namespace simtest {

using namespace actionpool;

inline sim::World shipped_world(const std::string& name) {
  auto w = sim::load_world(std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/worlds/" + name);
  INFO(w.diagnostics.str());
  REQUIRE(w.value.has_value());
  return std::move(*w.value);
}

inline sim::SimRobotParams params_for(sim::PlatformKind kind, hal::Pose2 start, std::uint64_t seed = 1) {
  sim::SimRobotParams p;
  p.sim.platform = kind == sim::PlatformKind::Omni ? sim::PlatformParams::mary() : sim::PlatformParams::rolloottori();
  p.sim.start = start;
  p.sim.seed = seed;
  p.sim.laser.mount = {kind == sim::PlatformKind::Omni ? 0.3 : 0.15, 0, 0};
  p.speech_to_stderr = false;
  return p;
}

inline hal::Target pose_target(double x, double y, double sxy = 0.15) {
  hal::Target t;
  t.location = {x, y};
  t.sigma = {sxy, sxy};
  return t;
}

struct Outcome {
  bool reported = false;
  std::optional<proto::Error> error;
  double time = 0;
};

// Reserve `target` on `res` and run the loop until it reports or `limit` seconds pass.
inline Outcome drive(hal::VirtualLoop& loop, hal::Resource& res, const hal::Target& target, double limit = 300) {
  Outcome out;
  const double t0 = loop.now();
  auto r = res.reserve(target, [&](proto::Status s) {
    out.reported = true;
    if (!s.ok()) out.error = s.error();
    out.time = loop.now() - t0;
  });
  loop.run_until_true([&] { return out.reported; }, t0 + limit);
  return out;
}

}  // namespace simtest
