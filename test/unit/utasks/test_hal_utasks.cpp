// The HAL uTasks on a small kinematic robot: what each does, its errors (missing parameter ->
// Recoverable naming it; device failure -> Fatal) and pause / resume / abort of the long ones.
#include <doctest/doctest.h>

#include <cmath>

#include "actionpool/utasks/hal_utasks.hpp"
#include "utasks/kinematic_robot.hpp"
#include "utasks/utask_runner.hpp"

using namespace actionpool;
using test::KinematicRobot;
using test::UTaskRunner;

namespace {

hal::UTaskRegistry registry() {
  hal::UTaskRegistry r;
  utasks::register_hal_utasks(r);
  return r;
}

struct Fixture {
  hal::VirtualLoop loop;
  KinematicRobot robot{loop};
  hal::UTaskRegistry reg = registry();
  std::unique_ptr<UTaskRunner> run(const std::string& node, proto::ValueMap in) {
    auto task = reg.create(node);
    REQUIRE(task);
    auto r = std::make_unique<UTaskRunner>(loop, robot, std::move(task), std::move(in));
    r->start();
    return r;
  }
};

hal::ObjectInfo object(hal::Id id, std::string cls, double x, double y, double z, double stamp = 0) {
  hal::ObjectInfo o;
  o.id = id;
  o.name = cls + std::to_string(id);
  o.cls = std::move(cls);
  o.pose.x = x, o.pose.y = y, o.pose.z = z, o.pose.stamp = stamp;
  o.shape = "box";
  o.size = 0.3;
  o.existence = 0.9;
  return o;
}

}  // namespace

TEST_CASE("every HAL uTask is registered with its parameters and returns, under any category") {
  const auto reg = registry();
  for (const char* name : {"Goto", "PtuLookAt", "TakeImage", "ComputeWallShots", "StitchImages", "StoreTexture",
                           "TrackHuman", "SearchObject", "Say"}) {
    CAPTURE(name);
    for (const char* category : {"base", "ptu", "PS"}) {
      const std::string node = std::string(category) + "_uTask" + name;
      REQUIRE(reg.info(node));
      CHECK(reg.info(node)->name == name);
      CHECK(reg.create(node));
    }
    CHECK_FALSE(reg.info(std::string("PS_uTask") + name)->description.empty());
  }
  CHECK(reg.info("PS_uTaskGoto")->params.size() >= 4);
  CHECK(reg.info("PS_uTaskComputeWallShots")->params[0].name == "wallID");
  CHECK(reg.info("PS_uTaskComputeWallShots")->params[0].required);
  CHECK_FALSE(reg.info("PS_uTaskNoSuchThing"));
}

TEST_CASE("a missing or malformed parameter is a Recoverable error that names it") {
  Fixture f;
  struct Case {
    const char* node;
    proto::ValueMap in;
    const char* param;
  };
  const Case cases[] = {
      {"base_uTaskGoto", {{"x", 1.0}}, "'y'"},
      {"base_uTaskGoto", {{"x", "abc"}, {"y", 1.0}}, "'x'"},
      {"ptu_uTaskPtuLookAt", {}, "'pan'"},
      {"ptu_uTaskPtuLookAt", {{"x", 2.0}}, "'y'"},
      {"ptu_uTaskPtuLookAt", {{"pan", 0.1}, {"zoom", -1.0}}, "'zoom'"},
      {"PS_uTaskComputeWallShots", {}, "'wallID'"},
      {"PS_uTaskStitchImages", {{"wallID", 5}}, "'images'"},
      {"PS_uTaskStoreTexture", {{"objectID", 5}}, "'handle'"},
      {"PS_uTaskSay", {}, "'text'"},
      {"ptu_uTaskSearchObject", {}, "'objectID'"},
      {"ptu_uTaskTrackHuman", {{"lostAfter", -1.0}}, "'lostAfter'"},
      {"ptu_uTaskTakeImage", {{"settle", -2.0}}, "'settle'"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.node);
    auto r = f.run(c.node, c.in);
    REQUIRE(r->failed());
    CHECK(r->error().severity == proto::Severity::Recoverable);
    CHECK(r->error().message.find(c.param) != std::string::npos);
    CHECK(f.robot.base().reserves + f.robot.ptu().reserves == 0);  // nothing moved
  }
}

TEST_CASE("Goto reaches the location and returns the reached pose") {
  Fixture f;
  auto r = f.run("base_uTaskGoto", {{"x", 2.0}, {"y", 1.0}, {"theta", 0.5}});
  CHECK(r->running());
  REQUIRE(r->run_to_end(100));
  REQUIRE(r->done());
  CHECK(r->outputs().at("x").as_double().value() == doctest::Approx(2.0));
  CHECK(r->outputs().at("y").as_double().value() == doctest::Approx(1.0));
  CHECK(r->outputs().at("theta").as_double().value() == doctest::Approx(0.5));
  // Straight line at 0.5 m/s: sqrt(5) m takes about 4.5 s (within a control tick).
  CHECK(f.loop.now() == doctest::Approx(std::sqrt(5.0) / 0.5).epsilon(0.03));

  SUBCASE("to an object") {
    f.robot.put(object(20, "object", 3.0, 1.0, 0.5));
    auto g = f.run("base_uTaskGoto", {{"objectID", 20}});
    REQUIRE(g->run_to_end(200));
    REQUIRE(g->done());
    const auto s = f.robot.base().state().pose;
    CHECK(std::hypot(s[0] - 3.0, s[1] - 1.0) == doctest::Approx(0.6).epsilon(0.05));
  }
}

TEST_CASE("Goto pauses, resumes and aborts its reservation") {
  Fixture f;
  auto r = f.run("base_uTaskGoto", {{"x", 4.0}, {"y", 0.0}});
  f.loop.run_for(2.0);
  const double x_at_pause = f.robot.base().state().pose[0];
  CHECK(x_at_pause == doctest::Approx(1.0).epsilon(0.1));
  r->pause();
  CHECK(f.robot.base().pauses == 1);
  f.loop.run_for(10.0);
  CHECK(f.robot.base().state().pose[0] == doctest::Approx(x_at_pause).epsilon(0.02));  // held
  CHECK(r->running());
  r->resume();
  CHECK(f.robot.base().resumes == 1);
  REQUIRE(r->run_to_end(100));
  CHECK(r->done());
  CHECK(f.robot.base().state().pose[0] == doctest::Approx(4.0));
  CHECK(f.loop.now() == doctest::Approx(18.0).epsilon(0.03));  // 8 s driving + 10 s held

  auto b = f.run("base_uTaskGoto", {{"x", 0.0}, {"y", 0.0}});
  f.loop.run_for(1.0);
  b->abort();
  CHECK(f.robot.base().cancels == 1);
  f.loop.run_for(10.0);
  CHECK(f.robot.base().state().pose[0] == doctest::Approx(3.5).epsilon(0.03));  // stopped where aborted
}

TEST_CASE("a failing Resource or a missing device is reported with the right severity") {
  Fixture f;
  f.robot.base().failures.push_back({"motor driver not responding", proto::Severity::Fatal, "base"});
  auto r = f.run("base_uTaskGoto", {{"x", 1.0}, {"y", 0.0}});
  REQUIRE(r->run_to_end(10));
  REQUIRE(r->failed());
  CHECK(r->error().severity == proto::Severity::Fatal);
  CHECK(r->error().message == "Goto: motor driver not responding");

  auto g = f.run("base_uTaskGoto", {{"x", 1.0}, {"y", 0.0}, {"resource", "arm"}});
  REQUIRE(g->failed());
  CHECK(g->error().severity == proto::Severity::Fatal);
  CHECK(g->error().message.find("'arm'") != std::string::npos);

  f.robot.has_speaker = false;
  auto s = f.run("PS_uTaskSay", {{"text", "hello"}});
  REQUIRE(s->failed());
  CHECK(s->error().severity == proto::Severity::Fatal);

  f.robot.camera_broken = true;
  auto t = f.run("ptu_uTaskTakeImage", {});
  REQUIRE(t->run_to_end(10));
  REQUIRE(t->failed());
  CHECK(t->error().severity == proto::Severity::Fatal);
  CHECK(f.robot.images().size() == 0);
}

TEST_CASE("PtuLookAt: explicit angles, a world point and an object") {
  Fixture f;
  auto a = f.run("ptu_uTaskPtuLookAt", {{"pan", 0.6}, {"tilt", -0.2}, {"zoom", 2.0}});
  REQUIRE(a->run_to_end(20));
  REQUIRE(a->done());
  CHECK(a->outputs().at("pan").as_double().value() == doctest::Approx(0.6));
  CHECK(a->outputs().at("tilt").as_double().value() == doctest::Approx(-0.2));
  CHECK(a->outputs().at("zoom").as_double().value() == doctest::Approx(2.0));

  // A world point: afterwards the point projects to the image centre.
  f.robot.set_pose(1.0, 1.0, 0.3);
  f.robot.geometry.ptu_in_robot = {0.1, 0.0, 0.0};
  auto p = f.run("ptu_uTaskPtuLookAt", {{"x", 3.0}, {"y", 2.5}, {"z", 1.6}, {"zoom", 1.0}});
  REQUIRE(p->run_to_end(40));
  REQUIRE(p->done());
  auto px = f.robot.camera_model_now().project({3.0, 2.5, 1.6});
  REQUIRE(px);
  CHECK((*px)[0] == doctest::Approx(319.5).epsilon(0.002));
  CHECK((*px)[1] == doctest::Approx(239.5).epsilon(0.002));

  // An object: looked up in the world model by the Resource.
  f.robot.put(object(30, "object", -1.0, 3.0, 0.4));
  auto o = f.run("ptu_uTaskPtuLookAt", {{"objectID", 30}});
  REQUIRE(o->run_to_end(80));
  REQUIRE(o->done());
  px = f.robot.camera_model_now().project({-1.0, 3.0, 0.4});
  REQUIRE(px);
  CHECK(std::abs((*px)[0] - 319.5) < 25);  // the test PTU aims from the pan axis, not the lens
  CHECK(std::abs((*px)[1] - 239.5) < 2);

  // An object that is not in the world model fails (the Resource cannot resolve it).
  auto u = f.run("ptu_uTaskPtuLookAt", {{"objectID", 99}});
  REQUIRE(u->run_to_end(100));
  CHECK(u->failed());
}

TEST_CASE("TakeImage points, captures and stores; re-taking under a handle replaces the image") {
  Fixture f;
  auto t = f.run("ptu_uTaskTakeImage", {{"handle", "wall_1"}, {"pan", 0.4}, {"settle", 0.5}});
  CHECK(t->running());
  REQUIRE(t->run_to_end(20));
  REQUIRE(t->done());
  CHECK(t->outputs().at("handle").as_string() == "wall_1");
  auto im = f.robot.images().get("wall_1");
  REQUIRE(im);
  CHECK(im->width == 640);
  CHECK(im->pan == doctest::Approx(0.4));
  const double first = im->stamp;
  CHECK(first == doctest::Approx(0.4 / 1.5 + 0.5).epsilon(0.1));  // pointing + settle

  f.loop.run_for(1.0);
  auto again = f.run("ptu_uTaskTakeImage", {{"handle", "wall_1"}});
  REQUIRE(again->run_to_end(20));
  CHECK(f.robot.images().size() == 1);
  CHECK(f.robot.images().get("wall_1")->stamp > first);

  auto anon = f.run("ptu_uTaskTakeImage", {});
  REQUIRE(anon->run_to_end(20));
  const std::string h = anon->outputs().at("handle").as_string();
  CHECK(h.rfind("image", 0) == 0);
  CHECK(f.robot.images().get(h));

  SUBCASE("pause holds the pointing and the settle time; abort stores nothing") {
    auto p = f.run("ptu_uTaskTakeImage", {{"handle", "late"}, {"pan", -1.5}, {"settle", 1.0}});
    f.loop.run_for(0.3);
    p->pause();
    f.loop.run_for(5.0);
    CHECK_FALSE(f.robot.images().get("late"));
    p->resume();
    REQUIRE(p->run_to_end(f.loop.now() + 20));
    CHECK(p->done());
    CHECK(f.robot.images().get("late"));
    auto q = f.run("ptu_uTaskTakeImage", {{"handle", "never"}, {"pan", 1.5}});
    f.loop.run_for(0.2);
    q->abort();
    f.loop.run_for(5.0);
    CHECK_FALSE(f.robot.images().get("never"));
    CHECK(f.robot.ptu().cancels >= 1);
  }
}

TEST_CASE("Say speaks and lasts about as long as the utterance; pause holds the time") {
  Fixture f;
  auto s = f.run("PS_uTaskSay", {{"text", "Hello, nice to see you!"}});
  REQUIRE(f.robot.said.size() == 1);
  CHECK(f.robot.said[0] == "Hello, nice to see you!");
  f.loop.run_for(0.5);
  s->pause();
  f.loop.run_for(3.0);
  CHECK(s->running());
  s->resume();
  REQUIRE(s->run_to_end(20));
  CHECK(s->done());
  CHECK(f.loop.now() == doctest::Approx(23.0 / 14.0 + 3.0).epsilon(0.01));
}

TEST_CASE("StoreTexture stores an image of the store on an object; errors name what is wrong") {
  Fixture f;
  f.robot.put(object(40, "human", 2, 0, 0));
  auto t = f.run("ptu_uTaskTakeImage", {{"handle", "portrait"}});
  REQUIRE(t->run_to_end(10));
  auto s = f.run("PS_uTaskStoreTexture", {{"objectID", 40}, {"handle", "portrait"}});
  REQUIRE(s->done());
  REQUIRE(f.robot.textures_stored.size() == 1);
  CHECK(f.robot.textures_stored[0] == std::pair<hal::Id, int>(40, 640));

  auto missing = f.run("PS_uTaskStoreTexture", {{"objectID", 40}, {"handle", "nope"}});
  REQUIRE(missing->failed());
  CHECK(missing->error().severity == proto::Severity::Recoverable);
  CHECK(missing->error().message.find("'nope'") != std::string::npos);
  auto unknown = f.run("PS_uTaskStoreTexture", {{"objectID", 41}, {"handle", "portrait"}});
  REQUIRE(unknown->failed());
  CHECK(unknown->error().message.find("41") != std::string::npos);
  CHECK(f.robot.textures_stored.size() == 1);
}

TEST_CASE("TrackHuman keeps the PTU on a walking human until the human is gone") {
  Fixture f;
  f.robot.put(object(50, "human", 3.0, -1.0, 1.2, 0.0));
  auto t = f.run("ptu_uTaskTrackHuman", {});  // the nearest human
  CHECK(t->outputs().at("objectID").as_int() == 50);
  // The human walks along y at 0.4 m/s; the world model follows it.
  double worst = 0;
  for (int i = 0; i < 100; ++i) {
    f.loop.run_for(0.1);
    hal::ObjectInfo& h = f.robot.at(50);
    h.pose.y += 0.04;
    h.pose.stamp = f.loop.now();
    if (i > 20) {
      const auto px = f.robot.camera_model_now().project({h.pose.x, h.pose.y, h.pose.z});
      REQUIRE(px);
      worst = std::max(worst, std::abs((*px)[0] - 319.5));
    }
  }
  MESSAGE("worst horizontal tracking error: " << worst << " px");
  CHECK(worst < 60);
  CHECK(t->running());

  SUBCASE("pause holds the PTU, resume follows again") {
    t->pause();
    const double pan = f.robot.ptu().state().pose[0];
    f.robot.at(50).pose.y += 1.0;
    f.loop.run_for(1.0);
    CHECK(f.robot.ptu().state().pose[0] == doctest::Approx(pan));
    t->resume();
    for (int i = 0; i < 20; ++i) {
      f.loop.run_for(0.1);
      f.robot.at(50).pose.stamp = f.loop.now();
    }
    CHECK(f.robot.ptu().state().pose[0] > pan + 0.1);
    CHECK(t->running());
  }
  SUBCASE("the human leaves the world model: done") {
    f.robot.remove(50);
    REQUIRE(t->run_to_end(f.loop.now() + 2));
    CHECK(t->done());
    CHECK(t->outputs().at("duration").as_double().value() == doctest::Approx(10.0).epsilon(0.05));
  }
  SUBCASE("no evidence for lostAfter seconds: done") {
    REQUIRE(t->run_to_end(f.loop.now() + 5));
    CHECK(t->done());
  }
  SUBCASE("abort stops the tracking") {
    t->abort();
    const double pan = f.robot.ptu().state().pose[0];
    f.robot.at(50).pose.y += 1.0;
    f.loop.run_for(2.0);
    CHECK(f.robot.ptu().state().pose[0] == doctest::Approx(pan));
  }
}

TEST_CASE("SearchObject succeeds on fresh evidence, ignores old evidence, and times out") {
  Fixture f;
  f.robot.put(object(60, "object", 2.0, 2.0, 0.8, /*stamp=*/0.0));  // known before, old evidence
  f.loop.run_for(1.0);
  auto s = f.run("ptu_uTaskSearchObject", {{"objectID", 60}, {"timeout", 30.0}, {"dwell", 0.5}});
  f.loop.run_for(8.0);
  CHECK(s->running());                    // old evidence does not count
  CHECK(f.robot.ptu().reserves >= 3);     // it has been looking around
  // A perception agent recognises the object and writes fresh evidence.
  hal::ObjectInfo& o = f.robot.at(60);
  o.pose.stamp = f.loop.now();
  o.pose.x = 2.1;
  REQUIRE(s->run_to_end(f.loop.now() + 1));
  REQUIRE(s->done());
  CHECK(s->outputs().at("x").as_double().value() == doctest::Approx(2.1));
  CHECK(s->outputs().at("views").as_int().value() >= 3);

  auto c = f.run("ptu_uTaskSearchObject", {{"class", "drink"}, {"timeout", 10.0}});
  f.loop.run_for(4.0);
  c->pause();
  f.loop.run_for(20.0);  // paused time does not count against the timeout
  CHECK(c->running());
  c->resume();
  REQUIRE(c->run_to_end(f.loop.now() + 20));
  REQUIRE(c->failed());
  CHECK(c->error().message.find("class 'drink' not found") != std::string::npos);
  CHECK(f.loop.now() == doctest::Approx(9.0 + 30.0).epsilon(0.02));

  auto a = f.run("ptu_uTaskSearchObject", {{"objectID", 60}});
  f.loop.run_for(1.0);
  const int reserves = f.robot.ptu().reserves;
  a->abort();
  f.loop.run_for(10.0);
  CHECK(f.robot.ptu().reserves == reserves);
}

TEST_CASE("PtuLookAt pauses, resumes and aborts its reservation") {
  Fixture f;
  auto r = f.run("ptu_uTaskPtuLookAt", {{"pan", 1.5}});
  f.loop.run_for(0.5);
  const double pan = f.robot.ptu().state().pose[0];
  CHECK(pan == doctest::Approx(0.75).epsilon(0.1));
  r->pause();
  f.loop.run_for(5.0);
  CHECK(f.robot.ptu().state().pose[0] == doctest::Approx(pan));
  r->resume();
  REQUIRE(r->run_to_end(f.loop.now() + 5));
  CHECK(r->done());
  CHECK(f.robot.ptu().state().pose[0] == doctest::Approx(1.5));
  auto a = f.run("ptu_uTaskPtuLookAt", {{"pan", -1.5}});
  f.loop.run_for(0.5);
  a->abort();
  const double stopped = f.robot.ptu().state().pose[0];
  f.loop.run_for(5.0);
  CHECK(f.robot.ptu().state().pose[0] == doctest::Approx(stopped));
  CHECK(stopped > 0.5);
}
