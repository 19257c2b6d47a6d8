// Task execution (thesis §5.6, §6.2.1; SPEC §1.3): sets and walls, OR alternatives, last,
// episodic / permanent / periodic Tasks, parameters and targets, instances, placeholder Tasks.
#include <doctest/doctest.h>

#include "engine/fixtures.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::EventKind;
using engine::TaskStatus;

TEST_CASE("sets separated by walls run one after another; inside a set in any order") {
  PoolFixture f;
  // [A0 ∧ A1, A2] — A2 is added only when the first set is done.
  auto t = make_task("walls", 1.0, {entry(make_action("A0", {3, 0}), 0), entry(make_action("A1", {1, 0}), 1),
                                     wall_entry(2), entry(make_action("A2", {0, 0}), 3)});
  const auto id = f.add_task(t);
  f.loop.run_until(0.0);
  CHECK(f.pool->task(id)->actions.size() == 2);
  f.loop.run_until(100);
  CHECK(f.events.completed() == std::vector<std::string>{"A1", "A0", "A2"});  // nearest first, wall respected
  CHECK(f.pool->task(id)->status == TaskStatus::Completed);
}

TEST_CASE("OR alternatives: when one completes, the others of the same order are removed") {
  PoolFixture f;
  // fetch drink: [ (water ∨ coffee ∨ tea), bring ]
  auto t = make_task("fetch drink", 1.0,
                     {entry(make_action("water", {8, 0}), 0), entry(make_action("coffee", {2, 0}), 0),
                      entry(make_action("tea", {5, 0}), 0), wall_entry(1), entry(make_action("bring", {0, 0}), 2)});
  const auto id = f.add_task(t);
  f.loop.run_until(100);
  CHECK(f.events.completed() == std::vector<std::string>{"coffee", "bring"});
  int removed = 0;
  for (const auto& e : f.events.events)
    if (e.kind == EventKind::Removed) {
      ++removed;
      CHECK(e.detail.find("alternative") != std::string::npos);
    }
  CHECK(removed == 2);
  CHECK(f.pool->task(id)->status == TaskStatus::Completed);
}

TEST_CASE("last=\"1\" ends the Task: later entries are not run") {
  PoolFixture f;
  auto t = make_task("short", 1.0, {entry(make_action("A", {0, 0}), 0), wall_entry(1, true), entry(make_action("never", {0, 0}), 2)});
  const auto id = f.add_task(t);
  f.loop.run_until(100);
  CHECK(f.events.completed() == std::vector<std::string>{"A"});
  CHECK(f.pool->task(id)->status == TaskStatus::Completed);
}

TEST_CASE("episodic Task: removed with its ELs when done") {
  PoolFixture f;
  auto a = make_action("A", {0, 0});
  proto::ElInteraction add;
  add.el_id = 3;
  add.header = proto::ElDef{};
  a.el_start.push_back(add);
  const auto id = f.add_task(make_task("episodic", 1.0, {entry(a, 0)}));
  f.loop.run_until(100);
  CHECK(f.pool->task(id)->status == TaskStatus::Completed);
  CHECK(f.els.running.empty());
  CHECK(f.els.stops(3) == 1);
}

TEST_CASE("permanent Task stays with its ELs after its Actions; EL-added Actions still run") {
  PoolFixture f;
  auto a = make_action("A", {0, 0});
  proto::ElInteraction add;
  add.el_id = 3;
  add.header = proto::ElDef{};
  a.el_start.push_back(add);
  auto t = make_task("permanent", 1.0, {entry(a, 0)});
  t.permanent = true;
  const auto id = f.add_task(t);
  f.loop.run_until(100);
  CHECK(f.pool->task(id)->status == TaskStatus::Idle);
  CHECK(f.els.running.count({id, 3}) == 1);
  CHECK(f.els.stops(3) == 0);
  REQUIRE(f.pool->add_action_to_task(id, make_action("later", {1, 0})).ok());
  f.loop.run_until(200);
  CHECK(f.events.completed() == std::vector<std::string>{"A", "later"});
  CHECK(f.pool->task(id)->status == TaskStatus::Idle);
  CHECK(f.els.running.count({id, 3}) == 1);
}

TEST_CASE("periodic Task (replay) restarts from its first set") {
  PoolFixture f;
  auto t = make_task("patrol", 1.0, {entry(make_action("P1", {2, 0}), 0), wall_entry(1), entry(make_action("P2", {0, 0}), 2)});
  t.replay = true;
  const auto id = f.add_task(t);
  f.loop.run_until(20.5);  // each cycle: 2 s travel + 1 s + 2 s back + 1 s = 6 s
  const auto order = f.events.completed();
  REQUIRE(order.size() >= 6);
  CHECK(std::vector<std::string>(order.begin(), order.begin() + 6) ==
        std::vector<std::string>{"P1", "P2", "P1", "P2", "P1", "P2"});
  CHECK(f.pool->task(id)->cycles >= 3);
  CHECK(f.events.count(EventKind::TaskRestarted) >= 3);
  CHECK(f.pool->task(id)->status == TaskStatus::Active);
}

TEST_CASE("Task parameters override the Action's; entry parameters, targets and start parameters too") {
  PoolFixture f;
  auto a = make_action("Sleep", {0, 0}, 1.0);  // plan parameter duration = 1
  auto t = make_task("params", 1.0, {entry(a, 0)});
  t.parameters.push_back({"duration", proto::ValueType::Double, "4", "", 0});
  t.parameters.push_back({"speed", proto::ValueType::Double, "0.3", "", 0});
  t.targets.push_back({42, "human", "", 0});
  t.entries[0].parameters.push_back({"speed", proto::ValueType::Double, "0.7", "", 0});
  engine::TaskStart start;
  start.parameters["mode"] = proto::Value("fast");
  f.add_task(t, start);
  f.loop.run_until(100);
  REQUIRE(f.runner.records.size() == 1);
  const auto& p = f.runner.records[0].params;
  CHECK(p.at("duration") == proto::Value(4.0));
  CHECK(p.at("speed") == proto::Value(0.7));
  CHECK(p.at("human") == proto::Value(std::int64_t{42}));
  CHECK(p.at("mode") == proto::Value("fast"));
  CHECK(f.runner.records[0].ended - f.runner.records[0].started == doctest::Approx(4.0));
}

TEST_CASE("a Target or parameter named objectID retargets the Action to that world-model object") {
  hal::VirtualLoop loop;
  struct Loc final : hal::ObjectLocator {
    std::optional<hal::ObjectPose> locate(proto::Id id) const override {
      if (id == 9) return hal::ObjectPose{0, 3, 0, 0};
      return std::nullopt;
    }
  } loc;
  TestResource res(loop, {0, 0}, &loc);
  ScriptedPlanRunner runner(loop);
  engine::InMemoryStatsStore stats;
  engine::ActionPool pool(PoolFixture::default_config(), loop, res, runner, stats);
  auto t = make_task("target", 1.0, {entry(make_action("Visit", {5, 5}), 0)});
  t.targets.push_back({9, "objectID", "the thing to visit", 0});
  REQUIRE(pool.add_task(t).ok());
  loop.run_until(100);
  REQUIRE(res.calls.reserve_objects.size() == 1);
  CHECK(res.calls.reserve_objects[0] == std::optional<proto::Id>(9));
  CHECK(res.state().pose[1] == doctest::Approx(3.0));
}

TEST_CASE("several instances of the same Task run with their own ids and priorities") {
  PoolFixture f;
  auto t = make_task("photo", 0.5, {entry(make_action("shot", {1, 0}), 0)});
  engine::TaskStart hi;
  hi.priority = 2.0;
  const auto a = f.add_task(t);
  const auto b = f.add_task(t, hi);
  CHECK(a != b);
  CHECK(f.pool->task(a)->priority == doctest::Approx(0.5));
  CHECK(f.pool->task(b)->priority == doctest::Approx(2.0));
  f.loop.run_until(0.0);
  CHECK(f.events.last(EventKind::Selected)->chosen->task == b);
  f.loop.run_until(100);
  CHECK(f.pool->task(a)->status == TaskStatus::Completed);
  CHECK(f.pool->task(b)->status == TaskStatus::Completed);
}

TEST_CASE("adding a single Action creates a one-Action placeholder Task") {
  PoolFixture f;
  const auto id = f.add(make_action("alone", {1, 0}), 0.3);
  const auto task = f.pool->action(id)->task;
  const auto info = f.pool->task(task);
  REQUIRE(info);
  CHECK(info->placeholder);
  CHECK(info->name == "alone");
  CHECK(info->actions == std::vector<proto::Id>{id});
  CHECK(info->priority == doctest::Approx(0.3));
  f.loop.run_until(100);
  CHECK(f.pool->task(task)->status == TaskStatus::Completed);
}

TEST_CASE("a Task with an unresolved entry is refused and changes nothing") {
  PoolFixture f;
  auto t = make_task("broken", 1.0, {});
  proto::TaskEntry e;
  e.filename = "Missing.xml";
  e.line = 7;
  t.entries.push_back(e);
  auto r = f.pool->add_task(t);
  REQUIRE(!r.ok());
  CHECK(r.error().message.find("Missing.xml") != std::string::npos);
  CHECK(f.pool->tasks().empty());
}
