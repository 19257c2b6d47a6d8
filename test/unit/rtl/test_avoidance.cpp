// Reactive obstacle avoidance (thesis Algorithm 1) and the panic reactions, on synthetic scans.
#include <doctest/doctest.h>

#include <cmath>

#include "actionpool/rtl/avoidance.hpp"
#include "actionpool/rtl/line_map.hpp"

using namespace actionpool;
using namespace actionpool::rtl;

namespace {

constexpr double kR = 0.23;

// A URG-04LX-like scan from the robot centre of the given walls (robot frame).
hal::LaserScan scan_of(const std::vector<Segment>& walls) {
  hal::LaserScan s;
  s.range_max = 5.6;
  s.angle_increment = 0.36 * M_PI / 180;
  const int n = 667;
  s.angle_min = -s.angle_increment * (n - 1) / 2;
  const LineMap map(walls);
  for (int i = 0; i < n; ++i) {
    const double a = s.angle_min + i * s.angle_increment;
    s.ranges.push_back(static_cast<float>(map.ray_cast({0, 0}, {std::cos(a), std::sin(a)}, s.range_max)));
  }
  return s;
}

// A wall across the way, `surface` metres ahead of the robot's front.
hal::LaserScan wall_ahead(double surface, double y_from = -1.0, double y_to = 1.0) {
  return scan_of({{{kR + surface, y_from}, {kR + surface, y_to}}});
}

DriveLimits limits() {
  DriveLimits l;
  l.radius = kR;
  l.max_speed = 0.45;
  l.max_omega = 1.2;
  return l;
}

const Twist kWish{0.4, 0, 0};

}  // namespace

TEST_CASE("polar map: free distance along the motion, clearance and the freer side") {
  PolarMap m;
  m.build(wall_ahead(0.5));
  CHECK(m.free_ahead(0, kR, 0, 5) == doctest::Approx(0.5).epsilon(0.02));
  CHECK(m.clearance(0, M_PI / 2, kR) == doctest::Approx(0.5).epsilon(0.02));
  // A wall on the right only: the left is freer.
  m.build(scan_of({{{0.3, -0.5}, {2.0, -0.5}}}));
  CHECK(m.freer_side(0, 1.0) == 1);
  CHECK(m.free_ahead(0, kR, 0.04, 5) == doctest::Approx(5.0));  // beside the way, not on it
}

TEST_CASE("free: the wish goes through unchanged") {
  Avoidance av(AvoidanceParams{}, limits());
  const Twist out = av.update(scan_of({}), kWish, 0.0);
  CHECK(av.zone() == Zone::Free);
  CHECK(out.vx == kWish.vx);
  CHECK(out.omega == kWish.omega);
}

TEST_CASE("near: slow down the linear velocity, do not steer") {
  Avoidance av(AvoidanceParams{}, limits());
  const Twist out = av.update(wall_ahead(0.7), kWish, 0.0);
  CHECK(av.zone() == Zone::Near);
  CHECK(out.vx < kWish.vx);
  CHECK(out.vx > 0.5 * kWish.vx - 1e-9);
  CHECK(out.omega == 0.0);
}

TEST_CASE("close: steer away from the obstacle and slow down") {
  Avoidance av(AvoidanceParams{}, limits());
  // An obstacle ahead, to the right: steer left (positive omega).
  const Twist out = av.update(scan_of({{{kR + 0.35, -0.6}, {kR + 0.35, 0.1}}}), kWish, 0.0);
  CHECK(av.zone() == Zone::Close);
  CHECK(av.mode() == AvoidMode::Follow);
  CHECK(out.vx == doctest::Approx(kWish.vx * AvoidanceParams{}.close_speed));
  CHECK(out.omega > 0.3);
  // Mirrored: steer right.
  Avoidance av2(AvoidanceParams{}, limits());
  const Twist out2 = av2.update(scan_of({{{kR + 0.35, -0.1}, {kR + 0.35, 0.6}}}), kWish, 0.0);
  CHECK(out2.omega < -0.3);
}

TEST_CASE("an obstacle beyond the goal does not count") {
  Avoidance av(AvoidanceParams{}, limits());
  const Twist out = av.update(wall_ahead(0.35), kWish, 0.0, /*goal_distance=*/0.2);
  CHECK(av.zone() == Zone::Free);
  CHECK(out.vx == kWish.vx);
}

TEST_CASE("very close: stop and turn until the way ahead is clear, then go ahead a little") {
  const AvoidanceParams p;
  Avoidance av(p, limits());
  Twist out = av.update(wall_ahead(0.12, -0.8, 0.3), kWish, 0.0);
  CHECK(av.zone() == Zone::VeryClose);
  CHECK(av.mode() == AvoidMode::TurnUntilClear);
  CHECK(out.vx == 0.0);
  CHECK(out.omega > 0);  // the wall extends more to the right: turn left
  out = av.update(wall_ahead(0.12, -0.8, 0.3), kWish, 0.1);
  CHECK(av.mode() == AvoidMode::TurnUntilClear);
  // The way ahead is clear now (it turned): go ahead a little ...
  out = av.update(scan_of({}), kWish, 0.2);
  CHECK(av.mode() == AvoidMode::GoAheadLittle);
  CHECK(out.vx > 0);
  CHECK(out.omega == 0.0);
  // ... for go_ahead_distance, then follow the path again.
  const double speed = out.vx;
  double t = 0.2;
  int steps = 0;
  while (av.mode() == AvoidMode::GoAheadLittle && steps < 1000) {
    t += 0.05;
    av.update(scan_of({}), kWish, t);
    ++steps;
  }
  CHECK(av.mode() == AvoidMode::Follow);
  CHECK(steps * 0.05 * speed == doctest::Approx(p.go_ahead_distance).epsilon(0.2));
}

TEST_CASE("very very close with a 360° scanner: stop, back up a little and turn more than 45 degrees") {
  const AvoidanceParams p;
  Avoidance av(p, limits());
  auto all_round = [](double surface) {  // a scanner that sees behind the robot too
    hal::LaserScan s;
    s.range_max = 5.6;
    const int n = 1000;
    s.angle_increment = 2 * M_PI / n;
    s.angle_min = -M_PI;
    const LineMap map({{{kR + surface, -0.3}, {kR + surface, 0.8}}});
    for (int i = 0; i < n; ++i) {
      const double a = s.angle_min + i * s.angle_increment;
      s.ranges.push_back(static_cast<float>(map.ray_cast({0, 0}, {std::cos(a), std::sin(a)}, s.range_max)));
    }
    return s;
  };
  Twist out = av.update(all_round(0.03), kWish, 0.0);
  CHECK(av.zone() == Zone::VeryVeryClose);
  CHECK(av.mode() == AvoidMode::BackUp);
  CHECK(out.vx < 0);
  double t = 0, backed = 0, turned = 0;
  Twist last = out;
  while (av.mode() == AvoidMode::BackUp && t < 20) {
    t += 0.05;
    backed += -last.vx * 0.05;
    last = av.update(all_round(0.03 + backed), kWish, t);
  }
  CHECK(av.mode() == AvoidMode::TurnAway);
  CHECK(backed == doctest::Approx(p.backup_distance).epsilon(0.3));
  CHECK(last.vx == 0.0);
  CHECK(last.omega < 0);  // the wall extends more to the left: turn right
  while (av.mode() == AvoidMode::TurnAway && t < 40) {
    t += 0.05;
    turned += std::abs(last.omega) * 0.05;
    last = av.update(scan_of({}), kWish, t);
  }
  CHECK(av.mode() == AvoidMode::Follow);
  CHECK(turned > M_PI / 4);
}

TEST_CASE("very very close with the 240° laser: never back up blind, turn away on the spot") {
  const AvoidanceParams p;
  Avoidance av(p, limits());
  Twist out = av.update(wall_ahead(0.03, -0.3, 0.8), kWish, 0.0);
  CHECK(av.zone() == Zone::VeryVeryClose);
  CHECK(av.mode() == AvoidMode::TurnAway);
  CHECK(out.vx == 0.0);
  CHECK(out.omega < 0);
  double t = 0, turned = 0;
  Twist last = out;
  while (av.mode() == AvoidMode::TurnAway && t < 40) {
    t += 0.05;
    turned += std::abs(last.omega) * 0.05;
    CHECK(last.vx >= 0.0);
    last = av.update(scan_of({}), kWish, t);
  }
  CHECK(av.mode() == AvoidMode::Follow);
  CHECK(turned > M_PI / 4);
}

TEST_CASE("no translation outside the laser's field of view, whatever the wish") {
  Avoidance av(AvoidanceParams{}, [] {
    DriveLimits l = limits();
    l.holonomic = true;
    l.max_lateral = 0.4;
    return l;
  }());
  // Free space all round; sideways (90°) and backwards wishes are not driven, 30° is.
  const auto free = scan_of({});
  Twist side = av.update(free, {0, 0.3, 0}, 0.0);
  CHECK(std::hypot(side.vx, side.vy) < 1e-9);
  Twist back = av.update(free, {-0.3, 0, 0}, 0.1);
  CHECK(std::hypot(back.vx, back.vy) < 1e-9);
  Twist ahead = av.update(free, {0.3 * std::cos(0.5), 0.3 * std::sin(0.5), 0}, 0.2);
  CHECK(std::hypot(ahead.vx, ahead.vy) == doctest::Approx(0.3));
}

TEST_CASE("stress rises while avoiding, falls in free space, and triggers the three panic reactions in turn") {
  const AvoidanceParams p;
  Avoidance av(p, limits());
  const auto close = scan_of({{{kR + 0.35, -0.6}, {kR + 0.35, 0.1}}});
  double t = 0;
  auto run = [&](const hal::LaserScan& s, double seconds) {
    Twist out;
    for (double end = t + seconds; t < end - 1e-9;) {
      t += 0.1;
      out = av.update(s, kWish, t);
    }
    return out;
  };
  run(close, 5.0);
  CHECK(av.stress() == doctest::Approx(5.0 - 0.1).epsilon(0.05));  // the first update has no dt
  run(scan_of({}), 4.0);
  CHECK(av.stress() == doctest::Approx(4.9 - 0.5 * 4.0).epsilon(0.05));
  CHECK(av.panics() == 0);

  // Reaction 1: go ahead for five seconds.
  while (av.panics() == 0 && t < 100) run(close, 0.1);
  CHECK(av.mode() == AvoidMode::PanicGoAhead);
  CHECK(av.stress() == 0.0);
  const double began = t;
  Twist out = run(close, 0.1);
  CHECK(out.vx == doctest::Approx(p.panic_speed * limits().max_speed));
  while (av.mode() == AvoidMode::PanicGoAhead && t < began + 20) run(close, 0.1);
  CHECK(t - began == doctest::Approx(p.panic_go_ahead_time).epsilon(0.05));

  // Reaction 2: turn a lot, then go ahead for three seconds.
  while (av.panics() == 1 && t < 200) run(close, 0.1);
  CHECK(av.mode() == AvoidMode::PanicTurn);
  double turned = 0;
  while (av.mode() == AvoidMode::PanicTurn && t < 300) turned += std::abs(run(close, 0.1).omega) * 0.1;
  CHECK(av.mode() == AvoidMode::PanicTurnGoAhead);
  CHECK(turned >= p.panic_turn_angle - 0.2);
  const double go = t;
  while (av.mode() == AvoidMode::PanicTurnGoAhead && t < go + 20) run(close, 0.1);
  CHECK(t - go == doctest::Approx(p.panic_turn_go_time).epsilon(0.1));

  // Reaction 3: wait for ten seconds.
  while (av.panics() == 2 && t < 400) run(close, 0.1);
  CHECK(av.mode() == AvoidMode::PanicWait);
  const double wait = t;
  while (av.mode() == AvoidMode::PanicWait && t < wait + 30) {
    out = run(close, 0.1);
    if (av.mode() == AvoidMode::PanicWait) {
      CHECK(out.vx == 0.0);
      CHECK(out.omega == 0.0);
    }
  }
  CHECK(t - wait == doctest::Approx(p.panic_wait_time).epsilon(0.05));
  CHECK(av.panics() == 3);
}

TEST_CASE("even in panic the robot does not drive into what touches its front") {
  Avoidance av(AvoidanceParams{}, limits());
  const auto close = scan_of({{{kR + 0.35, -0.6}, {kR + 0.35, 0.1}}});
  double t = 0;
  while (av.panics() == 0 && t < 100) av.update(close, kWish, t += 0.1);
  REQUIRE(av.mode() == AvoidMode::PanicGoAhead);
  const Twist out = av.update(wall_ahead(0.02), kWish, t += 0.1);
  CHECK(out.vx == 0.0);
}
