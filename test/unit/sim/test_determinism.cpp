// Same world, parameters and seed: a bitwise identical run; another seed: a different one.
#include <cstring>

#include "sim_test_support.hpp"

using namespace actionpool;

namespace {
std::vector<double> run(std::uint64_t seed) {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("office.xml"),
                      simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}, seed), loop);
  std::vector<double> trace;
  auto& s = robot.simulator();
  s.on_step([&] {
    const auto p = s.true_pose();
    const auto e = s.localization();
    trace.insert(trace.end(), {p.x, p.y, p.theta, e.pose.x, e.pose.y, s.odometry().x});
    for (const auto& h : s.humans()) trace.insert(trace.end(), {h.legs[0].x, h.legs[1].y});
  });
  for (const auto& goal : {simtest::pose_target(12.0, 2.5), simtest::pose_target(20.0, 9.5)}) {
    const auto out = simtest::drive(loop, robot.base(), goal, 200);
    REQUIRE(out.reported);
    CHECK_MESSAGE(!out.error, (out.error ? out.error->message : ""));
  }
  trace.push_back(robot.laser()->scan().ranges[300]);
  return trace;
}
}  // namespace

TEST_CASE("the same seed gives a bitwise identical trajectory") {
  const auto a = run(42), b = run(42);
  REQUIRE(a.size() == b.size());
  CHECK(a.size() > 10000);
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  const auto c = run(43);
  const bool differs = c.size() != a.size() || std::memcmp(a.data(), c.data(), a.size() * sizeof(double)) != 0;
  CHECK(differs);
}
