// The base and PTU Resources' estimates: batch equals single, the planner's length, PTU geometry.
#include <cmath>
#include <random>

#include "sim_test_support.hpp"

using namespace actionpool;

namespace {
std::vector<hal::Target> free_targets(const sim::World& w, int n, unsigned seed, bool with_theta) {
  const rtl::LineMap map(w.obstacle_segments(), 0.5);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.3, 23.7), uy(0.3, 11.7), ut(-M_PI, M_PI);
  std::vector<hal::Target> out;
  while (static_cast<int>(out.size()) < n) {
    const rtl::Vec2 p{ux(rng), uy(rng)};
    if (map.clearance(p) < 0.35) continue;
    bool inside = false;  // not inside a piece of furniture
    for (const auto& o : w.objects) {
      if (!o.obstacle) continue;
      const auto f = sim::footprint(o);
      bool in = true;
      for (std::size_t k = 0; k < f.size(); ++k) in = in && (f[(k + 1) % f.size()] - f[k]).cross(p - f[k]) >= 0;
      inside = inside || in;
    }
    if (inside) continue;
    hal::Target t;
    t.location = {p.x, p.y};
    if (with_theta) t.location.push_back(ut(rng));
    out.push_back(t);
  }
  return out;
}
}  // namespace

TEST_CASE("estimate_batch equals per-target estimate, for thousands of targets") {
  hal::VirtualLoop loop;
  const auto world = simtest::shipped_world("office.xml");
  sim::SimRobot robot(world, simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  auto& base = robot.base();
  auto targets = free_targets(world, 3000, 5, true);
  hal::Target place;  // an object target: the stove_front place by id
  place.object_id = world.place("stove_front")->id;
  targets.push_back(place);
  hal::Target unknown;
  unknown.object_id = 424242;
  targets.push_back(unknown);
  std::vector<const hal::Target*> ptrs;
  for (const auto& t : targets) ptrs.push_back(&t);
  for (const hal::ResourceState& from : {base.state(), hal::ResourceState{{12.0, 2.5, 1.0}, {}, 0}, hal::ResourceState{{20.0, 9.5, -2.0}, {}, 0}}) {
    std::vector<hal::Estimate> batch(targets.size());
    base.estimate_batch(from, ptrs, batch);
    int reachable = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const hal::Estimate one = base.estimate(from, targets[i]);
      REQUIRE(one.reachable == batch[i].reachable);
      if (!one.reachable) continue;
      ++reachable;
      REQUIRE(one.time == batch[i].time);  // the same code path: exactly equal
      REQUIRE(one.variance == batch[i].variance);
    }
    // All but the unknown object, and the odd corner no roadmap node sees.
    CHECK(reachable >= static_cast<int>(0.995 * static_cast<double>(targets.size())));
    CHECK_FALSE(batch.back().reachable);
  }
}

TEST_CASE("the base estimate is path length / nominal speed + start/stop + the turning on the spot") {
  hal::VirtualLoop loop;
  const auto world = simtest::shipped_world("office.xml");
  sim::SimRobot robot(world, simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  auto& base = robot.base();
  const auto& bp = base.params();
  const auto corr = base.estimate_correction();  // nothing learnt yet: the prior
  CHECK(corr.count == 0);
  CHECK(corr.log_mean == 0.0);
  // Straight ahead down the corridor, no turning.
  const hal::Estimate e = base.estimate({{1.5, 6.0, 0.0}, {}, 0}, simtest::pose_target(10.0, 6.0));
  const double t = 8.5 / bp.nominal_speed + bp.start_stop_time;
  CHECK(e.time == doctest::Approx(t));
  // The variance grows with the length (and its square) and with the learned spread of the ratio.
  const double sdl = bp.sd_per_metre * 8.5;
  CHECK(e.variance == doctest::Approx(bp.var_per_metre * 8.5 + sdl * sdl + t * t * corr.log_var));
  // Facing backwards: the part of the half turn beyond what is turned while moving, on the spot.
  const hal::Estimate back = base.estimate({{1.5, 6.0, M_PI}, {}, 0}, simtest::pose_target(10.0, 6.0));
  CHECK(back.time == doctest::Approx(t + (M_PI - bp.turn_while_moving) / bp.turn_rate));
  // Twice as far: the variance grows faster than the length (the error grows with the length).
  const hal::Estimate far = base.estimate({{1.5, 6.0, 0.0}, {}, 0}, simtest::pose_target(18.5, 6.0));
  CHECK(far.variance > 2 * e.variance);
  // Into office A: over the roadmap, longer than the straight line.
  const auto path = base.planner().plan({1.5, 6.0}, {12.0, 2.5});
  REQUIRE(path);
  CHECK_FALSE(path->direct);
  const hal::Estimate via = base.estimate({{1.5, 6.0, 0.0}, {}, 0}, simtest::pose_target(12.0, 2.5));
  CHECK(via.time > path->length / bp.nominal_speed);
  CHECK(via.time < path->length / bp.nominal_speed + bp.start_stop_time + 2 * M_PI / bp.turn_rate);
  // The robot itself: nothing to reserve.
  hal::Target self;
  self.object_id = hal::kRobotId;
  CHECK(base.estimate(base.state(), self).time == 0.0);
  // An unreachable point is reported as such.
  CHECK_FALSE(base.estimate(base.state(), simtest::pose_target(60, 60)).reachable);
}

TEST_CASE("the estimate predicts the time the reservation takes") {
  hal::VirtualLoop loop;
  auto world = simtest::shipped_world("office.xml");
  world.humans.clear();  // no one in the way: the estimate assumes free passage
  sim::SimRobot robot(world,
                      simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  const auto target = simtest::pose_target(12.0, 2.5);
  const hal::Estimate e = robot.base().estimate(robot.base().state(), target);
  const auto out = simtest::drive(loop, robot.base(), target, 300);
  REQUIRE(out.reported);
  REQUIRE_FALSE(out.error);
  MESSAGE("estimate " << e.time << " s (sd " << std::sqrt(e.variance) << "), driven " << out.time << " s");
  CHECK(std::abs(out.time - e.time) < 0.2 * e.time);
}

TEST_CASE("PTU: estimate = slowest axis / rate + zoom time; reservation reaches the target within sigma") {
  hal::VirtualLoop loop;
  auto params = simtest::params_for(sim::PlatformKind::Differential, {4.0, 3.0, 0.0});
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), params, loop);
  auto* ptu = robot.resource("ptu");
  REQUIRE(ptu != nullptr);
  const auto& q = params.sim.ptu;
  hal::Target t;
  t.location = {1.0, -0.3, 3.0};
  const hal::Estimate e = ptu->estimate(ptu->state(), t);
  CHECK(e.time == doctest::Approx(std::max(1.0 / q.pan_rate, 0.3 / q.tilt_rate) + 2.0 / q.zoom_rate));
  const auto out = simtest::drive(loop, *ptu, t, 20);
  REQUIRE(out.reported);
  CHECK_FALSE(out.error);
  const auto s = ptu->state();
  CHECK(std::abs(s.pose[0] - 1.0) <= 0.02);
  CHECK(std::abs(s.pose[1] + 0.3) <= 0.02);
  CHECK(std::abs(s.pose[2] - 3.0) <= 0.1);
  CHECK(out.time == doctest::Approx(e.time).epsilon(0.15));
  // Outside the limits: an error that says which axis.
  hal::Target bad;
  bad.location = {4.0, 0.0};
  CHECK_FALSE(ptu->estimate(ptu->state(), bad).reachable);
  const auto fail = simtest::drive(loop, *ptu, bad, 5);
  REQUIRE(fail.error);
  CHECK(fail.error->message.find("ptu: pan 4 rad is outside") == 0);
}

TEST_CASE("PTU: an object target is looked at from the robot's pose, and followed when it moves") {
  hal::VirtualLoop loop;
  auto params = simtest::params_for(sim::PlatformKind::Differential, {4.0, 3.0, 0.0});
  params.sim.platform.loc_sigma_xy = params.sim.platform.loc_sigma_theta = 0;  // exact geometry
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), params, loop);
  hal::Target box;
  box.object_id = 603;  // target_box on the shelf at (7.45, 5.0), 1.0 .. 1.25 m high
  const auto out = simtest::drive(loop, robot.ptu(), box, 20);
  REQUIRE_FALSE(out.error);
  const auto s = robot.ptu().state();
  CHECK(s.pose[0] == doctest::Approx(std::atan2(2.0, 3.45)).epsilon(0.02));
  CHECK(s.pose[1] == doctest::Approx(std::atan2(1.125 - params.sim.camera.height_above_floor, std::hypot(2.0, 3.45))).epsilon(0.1));
  // The visitor (a human, id 801) walks: the reservation keeps pointing at them until within sigma.
  loop.run_for(4.0);
  hal::Target human;
  human.object_id = 801;
  const auto follow = simtest::drive(loop, robot.ptu(), human, 20);
  REQUIRE_FALSE(follow.error);
  const auto h = robot.sim_world().object(801);
  REQUIRE(h);
  const double want = std::atan2(h->pose.y - 3.0, h->pose.x - 4.0);
  CHECK(std::abs(rtl::wrap_angle(robot.ptu().state().pose[0] - want)) < 0.05);
}

TEST_CASE("the base learns a correction of its estimates: a robot whose nominal speed is off converges") {
  hal::VirtualLoop loop;
  auto world = simtest::shipped_world("mary_lab.xml");
  world.humans.clear();
  auto params = simtest::params_for(sim::PlatformKind::Differential, {1.2, 3.0, 0.0});
  params.base.nominal_speed = 0.25;  // the robot really makes about 0.42 m/s: estimates 60 % high
  sim::SimRobot robot(world, params, loop);
  auto& base = robot.base();
  const std::vector<std::pair<double, double>> goals = {{6.5, 1.0}, {1.5, 4.8}, {6.8, 3.0}, {2.0, 2.2},
                                                        {5.8, 4.6}, {1.2, 3.0}, {6.5, 1.0}, {1.5, 4.8}};
  std::vector<double> err;
  for (int round = 0; round < 2; ++round)
    for (auto [x, y] : goals) {
      const auto target = simtest::pose_target(x, y);
      const hal::Estimate e = base.estimate(base.state(), target);
      const auto out = simtest::drive(loop, base, target, 200);
      REQUIRE(out.reported);
      REQUIRE_FALSE(out.error);
      err.push_back(std::abs(e.time - out.time) / out.time);
    }
  const auto c = base.estimate_correction();
  MESSAGE("learned ratio " << std::exp(c.log_mean) << " (sd of log " << std::sqrt(c.log_var) << ") after " << c.count
                           << " reservations; first error " << err.front() << ", last " << err.back());
  CHECK(c.count == static_cast<long>(err.size()));
  CHECK(std::exp(c.log_mean) < 0.8);  // learnt that the robot is faster than its nominal figure
  CHECK(err.front() > 0.3);           // the first estimate was far off ...
  double late = 0;
  for (std::size_t i = err.size() - 6; i < err.size(); ++i) late += err[i];
  CHECK(late / 6 < 0.12);  // ... the late ones are within about 10 %
  // A correction set from the statistics store (another run) is used as given.
  rtl::EstimateCorrection prior;
  prior.log_mean = std::log(0.5);
  base.set_estimate_correction(prior);
  const hal::Estimate half = base.estimate({{1.2, 3.0, 0.0}, {}, 0}, simtest::pose_target(4.0, 3.0));
  base.set_estimate_correction({});
  const hal::Estimate full = base.estimate({{1.2, 3.0, 0.0}, {}, 0}, simtest::pose_target(4.0, 3.0));
  CHECK(half.time == doctest::Approx(0.5 * full.time));
}
