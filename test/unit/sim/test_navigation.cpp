// The base Resource drives the simulated robot: goals reached around a crossing human without a
// collision, the same Goto list on both platforms, cancel stops the robot.
#include <cmath>

#include "sim_test_support.hpp"

using namespace actionpool;
using simtest::drive;
using simtest::pose_target;

TEST_CASE("MARY reaches the goal while the visitor crosses its path, without a collision") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"),
                      simtest::params_for(sim::PlatformKind::Omni, {1.2, 3.0, 0.0}), loop);
  auto& sim = robot.simulator();
  // The visitor walks from (4.3, 5.4) to (4.3, 0.7) from t = 3 s: right across the line to the goal.
  bool avoided = false;
  sim.on_step([&] { avoided = avoided || robot.base().drive().mode != rtl::AvoidMode::Follow; });
  const auto out = drive(loop, *robot.resource("base"), pose_target(6.8, 3.0), 120);
  REQUIRE(out.reported);
  CHECK_MESSAGE(!out.error, (out.error ? out.error->message : ""));
  CHECK(avoided);                          // the human really was in the way ...
  CHECK(sim.min_human_clearance() > 0.3);  // ... and kept at 0.3 m or more (issue 11)
  CHECK(sim.min_human_clearance() < 1.5);  // ... though close
  CHECK(sim.collisions() == 0);
  CHECK(sim.min_clearance() > 0.0);
  MESSAGE("MARY: reached in " << out.time << " s, min clearance to anything " << sim.min_clearance()
                              << " m, to the human's legs " << sim.min_human_clearance() << " m, to walls/furniture "
                              << sim.min_static_clearance() << " m");
  const auto p = sim.true_pose();
  CHECK(std::abs(p.x - 6.8) < 0.25);
  CHECK(std::abs(p.y - 3.0) < 0.25);
}

TEST_CASE("Rolloottori passes a human walking towards it down the corridor, without a collision") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("office.xml"),
                      simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  auto& sim = robot.simulator();
  // alice starts at (22.5, 6.3) at t = 5 s and walks west along the corridor.
  const auto out = drive(loop, *robot.resource("base"), pose_target(22.5, 6.0), 300);
  REQUIRE(out.reported);
  CHECK_MESSAGE(!out.error, (out.error ? out.error->message : ""));
  CHECK(sim.collisions() == 0);
  CHECK(sim.min_human_clearance() < 1.0);  // they did meet
  MESSAGE("Rolloottori corridor: reached in " << out.time << " s, min clearance " << sim.min_clearance()
                                              << " m, to legs " << sim.min_human_clearance() << " m, static "
                                              << sim.min_static_clearance() << " m");
}

TEST_CASE("both platforms complete the same Goto list through the base Resource") {
  struct Goal {
    double x, y;
  };
  const std::vector<Goal> goals = {{6.5, 1.0}, {1.5, 4.8}, {5.8, 4.6}, {2.0, 2.2}, {6.8, 3.0}};
  for (auto kind : {sim::PlatformKind::Differential, sim::PlatformKind::Omni}) {
    CAPTURE(static_cast<int>(kind));
    hal::VirtualLoop loop;
    sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), simtest::params_for(kind, {1.2, 3.0, 0.0}), loop);
    auto* base = robot.resource("PS");  // the thesis' name for the base
    REQUIRE(base != nullptr);
    for (const auto& g : goals) {
      CAPTURE(g.x);
      CAPTURE(g.y);
      const auto out = drive(loop, *base, pose_target(g.x, g.y), 200);
      REQUIRE(out.reported);
      CHECK_MESSAGE(!out.error, (out.error ? out.error->message : ""));
      const auto s = base->state();
      CHECK(std::abs(s.pose[0] - g.x) <= 0.15 + 1e-9);
      CHECK(std::abs(s.pose[1] - g.y) <= 0.15 + 1e-9);
    }
    CHECK(robot.simulator().collisions() == 0);
    MESSAGE((kind == sim::PlatformKind::Omni ? std::string("MARY") : std::string("Rolloottori"))
            << " Goto list: min clearance " << robot.simulator().min_clearance() << " m, static "
            << robot.simulator().min_static_clearance() << " m, legs " << robot.simulator().min_human_clearance());
  }
}

TEST_CASE("a heading in the target is reached too") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("office.xml"),
                      simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  hal::Target t;
  t.location = {4.0, 2.5, -M_PI / 2};
  t.sigma = {0.15, 0.15, 0.1};
  const auto out = drive(loop, robot.base(), t, 200);
  REQUIRE(out.reported);
  CHECK(!out.error);
  CHECK(std::abs(rtl::wrap_angle(robot.base().state().pose[2] + M_PI / 2)) <= 0.1 + 1e-9);
}

TEST_CASE("cancel stops the robot and the completion is never called") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("office.xml"),
                      simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  bool called = false;
  auto r = robot.base().reserve(pose_target(18.0, 6.0), [&](auto) { called = true; });
  loop.run_for(8.0);
  const auto moving = robot.simulator().true_velocity();
  CHECK(moving.x > 0.2);  // it was under way
  r->cancel();
  loop.run_for(3.0);  // deceleration is limited; after 3 s it stands
  const auto v = robot.simulator().true_velocity();
  CHECK(std::abs(v.x) < 1e-9);
  CHECK(std::abs(v.theta) < 1e-9);
  const auto p = robot.simulator().true_pose();
  loop.run_for(10.0);
  CHECK(robot.simulator().true_pose().x == p.x);  // and stays
  CHECK_FALSE(called);
  CHECK_FALSE(robot.base().drive().active);
}

TEST_CASE("pause holds the robot, resume continues to the goal") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"),
                      simtest::params_for(sim::PlatformKind::Differential, {1.2, 3.0, 0.0}), loop);
  std::optional<proto::Status> done;
  auto r = robot.base().reserve(pose_target(6.5, 1.0), [&](auto e) { done = e; });
  loop.run_for(3.0);
  r->pause();
  loop.run_for(4.0);
  const auto held = robot.simulator().true_pose();
  loop.run_for(5.0);
  CHECK(robot.simulator().true_pose().x == doctest::Approx(held.x).epsilon(1e-12));
  CHECK_FALSE(done.has_value());
  r->resume();
  loop.run_until_true([&] { return done.has_value(); }, loop.now() + 120);
  REQUIRE(done.has_value());
  CHECK(done->ok());
}

TEST_CASE("unreachable and malformed targets fail with a message") {
  hal::VirtualLoop loop;
  sim::SimRobot robot(simtest::shipped_world("office.xml"),
                      simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  auto out = drive(loop, robot.base(), pose_target(50.0, 50.0), 10);  // outside the building
  REQUIRE(out.reported);
  REQUIRE(out.error);
  CHECK(out.error->message.find("no path") != std::string::npos);
  hal::Target bad;
  bad.location = {1.0};
  out = drive(loop, robot.base(), bad, 10);
  REQUIRE(out.error);
  CHECK(out.error->message.find("location") != std::string::npos);
  hal::Target unknown;
  unknown.object_id = 99999;
  out = drive(loop, robot.base(), unknown, 10);
  REQUIRE(out.error);
  CHECK(out.error->message == "base: object 99999 is not in the world model");
}

TEST_CASE("every object of the office is reached as a target, at an approach pose in front of it") {
  hal::VirtualLoop loop;
  auto world = simtest::shipped_world("office.xml");
  world.humans.clear();
  const auto objects = world.objects;
  sim::SimRobot robot(world, simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  auto& base = robot.base();
  int reached = 0;
  for (const auto& o : objects) {
    CAPTURE(o.name);
    hal::Target t;
    t.object_id = o.id;
    const hal::Estimate e = base.estimate(base.state(), t);
    CHECK(e.reachable);
    const auto out = drive(loop, base, t, 300);
    REQUIRE(out.reported);
    CHECK_MESSAGE(!out.error, (out.error ? out.error->message : ""));
    if (out.error) continue;
    ++reached;
    // In front of the object (within 1.2 m of its centre, on its facing side or beside it), facing it.
    const auto p = robot.simulator().true_pose();
    const double dx = o.x - p.x, dy = o.y - p.y;
    CHECK(std::hypot(dx, dy) < 0.35 + 0.5 * std::max(o.width, o.depth) + 0.8);
    CHECK(std::abs(rtl::wrap_angle(std::atan2(dy, dx) - p.theta)) < 0.6);
  }
  CHECK(reached == static_cast<int>(objects.size()));
  CHECK(robot.simulator().collisions() == 0);
}
