// The simulated URG-04LX: geometry of walls, legs and objects within the noise.
#include <cmath>

#include "sim_test_support.hpp"

using namespace actionpool;

namespace {
// The noise-free range of beam i from the ground truth (walls and obstacle objects only).
double truth(const sim::Simulator& s, const hal::LaserScan& sc, std::size_t i) {
  const auto p = s.true_pose();
  const auto& m = sc.sensor_in_robot;
  const double c = std::cos(p.theta), sn = std::sin(p.theta);
  const rtl::Vec2 o{p.x + c * m.x - sn * m.y, p.y + sn * m.x + c * m.y};
  const double a = p.theta + m.theta + sc.angle_min + static_cast<double>(i) * sc.angle_increment;
  return s.map().ray_cast(o, {std::cos(a), std::sin(a)}, sc.range_max);
}
}  // namespace

TEST_CASE("the scan is a URG-04LX: 240 degrees at 0.36 degrees, 5.6 m") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"),
                      simtest::params_for(sim::PlatformKind::Omni, {1.2, 3.0, 0.0}), loop);
  const auto sc = robot.laser()->scan();
  CHECK(sc.ranges.size() == 667);
  CHECK(sc.angle_increment == doctest::Approx(0.36 * M_PI / 180));
  CHECK(-2 * sc.angle_min == doctest::Approx(666 * 0.36 * M_PI / 180));
  CHECK(sc.range_max == doctest::Approx(5.6));
}

TEST_CASE("ranges match the walls within the noise") {
  hal::VirtualLoop loop;
  auto params = simtest::params_for(sim::PlatformKind::Differential, {4.0, 3.0, 0.3});
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), params, loop);
  loop.run_for(0.5);  // before the visitor appears at t = 3 s
  const auto& s = robot.simulator();
  const auto sc = robot.laser()->scan();
  int hits = 0;
  double sum_sq = 0;
  for (std::size_t i = 0; i < sc.ranges.size(); ++i) {
    const double t = truth(s, sc, i);
    if (t >= sc.range_max) {
      CHECK(sc.ranges[i] >= sc.range_max);
      continue;
    }
    const double err = sc.ranges[i] - t;
    CHECK(std::abs(err) < 5 * params.sim.laser.noise);  // 5 sigma
    sum_sq += err * err;
    ++hits;
  }
  CHECK(hits > 600);
  const double rms = std::sqrt(sum_sq / hits);
  CHECK(rms == doctest::Approx(params.sim.laser.noise).epsilon(0.25));  // the noise is really there
  // Straight ahead (theta = 0.3 rad) from (4.15, 3.05) the east wall at x = 8.
  const std::size_t mid = sc.ranges.size() / 2;
  const double expect = (8.0 - (4.0 + 0.15 * std::cos(0.3))) / std::cos(0.3);
  CHECK(sc.ranges[mid] == doctest::Approx(expect).epsilon(0.01));
}

TEST_CASE("legs are circles the laser sees") {
  hal::VirtualLoop loop;
  auto params = simtest::params_for(sim::PlatformKind::Differential, {4.3, 1.2, M_PI / 2});
  params.sim.laser.noise = 0;
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), params, loop);
  loop.run_for(5.2);  // the visitor walks down x = 4.3 from y = 5.4; at t = 5.2 s at y ~ 3.86
  const auto& h = robot.simulator().humans().at(0);
  REQUIRE(h.present);
  const auto sc = robot.simulator().scan_now();
  // The beam towards each leg centre returns the distance to the leg surface.
  const auto p = robot.simulator().true_pose();
  const rtl::Vec2 o{p.x + 0.15 * std::cos(p.theta), p.y + 0.15 * std::sin(p.theta)};
  for (const auto& leg : h.legs) {
    const double bearing = rtl::wrap_angle(std::atan2(leg.y - o.y, leg.x - o.x) - p.theta);
    const auto i = static_cast<std::size_t>(std::lround((bearing - sc.angle_min) / sc.angle_increment));
    REQUIRE(i < sc.ranges.size());
    const double d = rtl::distance(o, leg) - h.leg_radius;
    CHECK(sc.ranges[i] == doctest::Approx(d).epsilon(0.01));
    CHECK(sc.ranges[i] < truth(robot.simulator(), sc, i));  // in front of the wall behind
  }
}

TEST_CASE("obstacle objects block the beam, small ones do not") {
  hal::VirtualLoop loop;
  auto params = simtest::params_for(sim::PlatformKind::Differential, {2.0, 2.6, -M_PI / 2});
  params.sim.laser.noise = 0;
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), params, loop);
  const auto sc = robot.laser()->scan();
  // The table (x 1.6..2.4, y 0.2..1.8 rotated: width 1.6 along x, depth 0.8 along y -> y 0.6..1.4).
  const double ahead = sc.ranges[sc.ranges.size() / 2];
  CHECK(ahead == doctest::Approx(2.6 - 0.15 - 1.4).epsilon(0.01));
  // The second half of the name: the same small object in the beam, as an obstacle and not.
  for (const bool obstacle : {true, false}) {
    CAPTURE(obstacle);
    auto w = sim::parse_world(std::string("<World><Walls><Wall x1=\"5\" y1=\"-5\" x2=\"5\" y2=\"5\"/></Walls>"
                                          "<Objects><Object id=\"10\" name=\"cup\" x=\"2\" y=\"0\" width=\"0.1\" "
                                          "depth=\"0.1\" height=\"0.1\" obstacle=\"") +
                              (obstacle ? "1" : "0") + "\"/></Objects></World>");
    REQUIRE(w);
    hal::VirtualLoop l;
    auto p = simtest::params_for(sim::PlatformKind::Differential, {0.0, 0.0, 0.0});
    p.sim.laser.noise = 0;
    sim::SimRobot r(std::move(*w.value), p, l);
    const auto s = r.laser()->scan();
    const double straight = s.ranges[s.ranges.size() / 2];
    if (obstacle) CHECK(straight == doctest::Approx(2.0 - 0.05 - 0.15).epsilon(0.01));
    else CHECK(straight == doctest::Approx(5.0 - 0.15).epsilon(0.01));
  }
}

TEST_CASE("the bumper reports contact") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"),
                      simtest::params_for(sim::PlatformKind::Differential, {7.0, 3.0, 0.0}), loop);
  CHECK_FALSE(robot.bumper()->pressed());
  robot.simulator().command_velocity(0.3, 0, 0);  // straight into the east wall, no avoidance
  loop.run_for(6.0);
  CHECK(robot.bumper()->pressed());
  CHECK(robot.simulator().collisions() == 1);
  CHECK(robot.simulator().true_pose().x <= 8.0 - 0.23 + 1e-6);  // stopped at the wall, not through it
}
