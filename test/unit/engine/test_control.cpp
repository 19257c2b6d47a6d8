// Control of the pool (thesis §5.7; SPEC §1.6): pause/resume Task, pool and robot, removal,
// EL response commands, and error handling with the query API.
#include <doctest/doctest.h>

#include "actionpool/engine/pool_network.hpp"
#include "engine/fixtures.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::ActionStatus;
using engine::EventKind;
using engine::TaskStatus;

namespace {
proto::Action with_el(proto::Action a, int el) {
  proto::ElInteraction add;
  add.el_id = el;
  add.header = proto::ElDef{};
  add.header->exe_filename = "watch";
  a.el_start.push_back(add);
  return a;
}
proto::Response response(std::string command) {
  proto::Response r;
  r.command = std::move(command);
  return r;
}
}  // namespace

TEST_CASE("pause Task: aborts its running Action; its Actions, also EL-added ones, are skipped; its ELs keep running") {
  PoolFixture f;
  auto t = make_task("watcher", 2.0, {entry(with_el(make_action("A", {0, 0}, 5.0), 4), 0)});
  const auto task = f.add_task(t);
  const auto other = f.add(make_action("other", {1, 0}, 1.0), 0.0);
  f.loop.run_until(1.0);
  const auto a = f.pool->task(task)->actions.at(0);
  REQUIRE(f.status(a) == ActionStatus::Running);
  REQUIRE(f.pool->pause_task(task).ok());
  f.loop.run_until(1.0);
  CHECK(f.runner.records[0].aborts == 1);
  CHECK(f.status(a) == ActionStatus::Waiting);
  CHECK(f.pool->task(task)->status == TaskStatus::Paused);
  // an EL of the Task adds an Action while the Task is paused: it is skipped too
  REQUIRE(f.pool->add_action_to_task(task, make_action("el-added", {0, 0}, 1.0), 9.0).ok());
  f.loop.run_until(50);
  CHECK(!f.present(other));  // the other Task was not held up
  CHECK(f.present(a));
  for (const auto& e : f.events.events)
    if (e.kind == EventKind::Selected)
      for (const auto& T : e.candidates)
        if (e.time > 1.0) CHECK(T.task != task);
  REQUIRE(f.pool->resume_task(task).ok());
  f.loop.run_until(100);
  CHECK(f.pool->task(task)->status == TaskStatus::Completed);
  CHECK(f.events.completed() == std::vector<std::string>{"other", "el-added", "A"});
}

TEST_CASE("pause Task keeps the Task's ELs running (EL port shows no stop)") {
  PoolFixture f;
  auto t = make_task("watcher", 1.0, {entry(make_action("A", {0, 0}, 1.0), 0), wall_entry(1),
                                      entry(make_action("B", {0, 0}, 5.0), 2)});
  proto::ElInteraction add;  // ELstart of A adds EL 8; it outlives A (no RM)
  add.el_id = 8;
  add.header = proto::ElDef{};
  t.entries[0].action->el_start.push_back(add);
  const auto task = f.add_task(t);
  f.loop.run_until(2.5);  // A done at 1, B running
  REQUIRE(f.els.running.count({task, 8}) == 1);
  REQUIRE(f.pool->pause_task(task).ok());
  f.loop.run_until(10);
  CHECK(f.els.running.count({task, 8}) == 1);
  CHECK(f.els.stops(8) == 0);
  CHECK(f.pool->task(task)->els == std::vector<int>{8});
}

TEST_CASE("removing a Task mid-aPlan calls the aPlan's interruption routine and stops the Task's ELs") {
  PoolFixture f;
  auto t = make_task("guarded", 1.0, {entry(with_el(make_action("A", {0, 0}, 5.0), 4), 0), wall_entry(1),
                                      entry(make_action("B", {0, 0}, 1.0), 2)});
  const auto task = f.add_task(t);
  f.loop.run_until(1.0);
  REQUIRE(f.runner.records.size() == 1);
  REQUIRE(f.els.running.count({task, 4}) == 1);
  REQUIRE(f.pool->remove_task(task).ok());
  f.loop.run_until(1.0);
  CHECK(f.runner.records[0].aborts == 1);
  CHECK(f.els.running.empty());
  CHECK(f.els.stops(4) >= 1);
  CHECK(f.pool->task(task)->status == TaskStatus::Removed);
  CHECK(f.pool->size() == 0);
  f.loop.run_until(100);
  CHECK(f.runner.records.size() == 1);  // B never ran
  CHECK(!f.pool->remove_task(task).ok());  // a second removal names the problem
  CHECK(f.pool->remove_task(task).error().message.find("no Task") != std::string::npos);
}

TEST_CASE("pool pause: the running aPlan gets pause, not abort; resume continues it") {
  PoolFixture f;
  const auto a = f.add(make_action("A", {0, 0}, 4.0), 1.0);
  f.loop.run_until(1.0);
  f.pool->pause();
  f.add(make_action("B", {0, 0}, 1.0), 0.0);  // no selection while paused
  f.loop.run_until(30);
  CHECK(f.runner.records.size() == 1);
  CHECK(f.runner.records[0].pauses == 1);
  CHECK(f.runner.records[0].aborts == 0);
  CHECK(f.status(a) == ActionStatus::Running);
  CHECK(f.events.count(EventKind::Selected) == 1);
  f.pool->resume();
  f.loop.run_until(30);
  CHECK(f.runner.records[0].resumes == 1);
  f.loop.run_until(100);
  CHECK(f.events.completed().front() == "A");
  // the learned aPlan time of A excludes the paused time: it ran 4 s
  CHECK(f.pool->plan_stats("A")->mean == doctest::Approx(4.0));
}

TEST_CASE("pool pause during reservation pauses the reservation") {
  PoolFixture f;
  f.add(make_action("far", {10, 0}, 1.0), 1.0);
  f.loop.run_until(2.0);
  f.pool->pause();
  f.loop.run_until(50);
  CHECK(f.resource.calls.pauses == 1);
  CHECK(f.resource.calls.cancels == 0);
  CHECK(f.resource.state().pose[0] == doctest::Approx(2.0));
  f.pool->resume();
  f.loop.run_until(58.5);
  CHECK(f.resource.calls.resumes == 1);
  CHECK(f.resource.state().pose[0] == doctest::Approx(10.0));
}

TEST_CASE("removing the running Action while the pool is paused: the pool waits for resume before selecting") {
  PoolFixture f;
  const auto a = f.add(make_action("A", {0, 0}, 4.0), 1.0);
  const auto b = f.add(make_action("B", {0, 0}, 1.0), 0.0);
  f.loop.run_until(1.0);
  f.pool->pause();
  REQUIRE(f.pool->remove_action(a).ok());
  f.loop.run_until(20);
  CHECK(!f.present(a));
  CHECK(f.runner.records[0].aborts == 1);
  CHECK(f.status(b) == ActionStatus::Waiting);
  CHECK(!f.pool->running());
  f.pool->resume();
  f.loop.run_until(20);
  CHECK(f.status(b) != ActionStatus::Waiting);
}

TEST_CASE("robot pause pauses every pool") {
  hal::VirtualLoop loop;
  TestResource base(loop), ptu(loop);
  ScriptedPlanRunner runner(loop);
  engine::InMemoryStatsStore stats;
  engine::PoolNetwork net;
  auto cb = PoolFixture::default_config();
  auto cp = cb;
  cp.name = "ptu";
  engine::ActionPool pb(cb, loop, base, runner, stats, nullptr, &net), pp(cp, loop, ptu, runner, stats, nullptr, &net);
  net.attach(pb);
  net.attach(pp);
  REQUIRE(pb.add_action(make_action("drive", {0, 0}, 5.0), 1.0).ok());
  REQUIRE(pp.add_action(make_action("look", {0, 0}, 5.0), 1.0).ok());
  loop.run_until(1.0);
  net.pause_robot();
  CHECK(pb.paused());
  CHECK(pp.paused());
  CHECK(runner.total(&ScriptedPlanRunner::Record::pauses) == 2);
  CHECK(runner.total(&ScriptedPlanRunner::Record::aborts) == 0);
  net.resume_robot();
  loop.run_until(100);
  CHECK(pb.size() == 0);
  CHECK(pp.size() == 0);
}

TEST_CASE("fatal error: the Action fails, is retried up to the limit, then the Task fails") {
  auto cfg = PoolFixture::default_config();
  cfg.retry_limit = 1;
  PoolFixture f(cfg);
  auto t = make_task("breaks", 1.0, {entry(make_action("bad", {0, 0}, 1.0), 0)});
  t.parameters.push_back({"fail", proto::ValueType::String, "fatal", "", 0});
  const auto task = f.add_task(t);
  f.loop.run_until(100);
  CHECK(f.runner.records.size() == 2);  // first try + one retry
  CHECK(f.events.count(EventKind::Failed) == 2);
  CHECK(f.pool->task(task)->status == TaskStatus::Failed);
  REQUIRE(f.pool->errors().size() == 2);
  const auto& e = f.pool->errors().back();
  CHECK(e.error.message == "scripted fatal error");
  CHECK(e.error.source == "uTask test");
  CHECK(e.error.severity == proto::Severity::Fatal);
  CHECK(e.task == task);
  CHECK(f.pool->task(task)->error->message == "scripted fatal error");
}

TEST_CASE("recoverable error: the Task is paused with its error until resumed") {
  PoolFixture f;
  auto t = make_task("needs fix", 1.0, {entry(make_action("A", {0, 0}, 1.0), 0)});
  t.parameters.push_back({"fail", proto::ValueType::String, "recoverable", "", 0});
  const auto task = f.add_task(t);
  const auto other = f.add(make_action("other", {0, 0}, 1.0), 0.0);
  f.loop.run_until(50);
  const auto info = f.pool->task(task);
  CHECK(info->status == TaskStatus::Paused);
  REQUIRE(info->error);
  CHECK(info->error->severity == proto::Severity::Recoverable);
  CHECK(info->error->message == "scripted missing parameter");
  CHECK(f.runner.records.size() == 2);  // A once (paused after), other ran
  CHECK(!f.present(other));
  CHECK(f.events.count(EventKind::Failed) == 0);
  REQUIRE(f.pool->resume_task(task).ok());
  CHECK(!f.pool->task(task)->error);
  f.loop.run_until(51.5);
  CHECK(f.runner.records.size() == 3);  // runs again after resume
}

TEST_CASE("EL response commands are applied to the engine") {
  PoolFixture f;
  auto t = make_task("T", 1.0, {entry(make_action("A", {0, 0}, 10.0), 0)});
  const auto task = f.add_task(t);
  f.loop.run_until(1.0);
  const auto a = f.pool->task(task)->actions.at(0);
  const engine::ElContext ctx{task, a, 2};

  auto sp = response("setPriority");
  sp.priority = 3.0;
  CHECK(f.pool->apply_response(sp, ctx).ok());
  CHECK(f.pool->task(task)->priority == doctest::Approx(3.0));

  CHECK(f.pool->apply_response(response("restartAction"), ctx).ok());
  f.loop.run_until(1.0);
  CHECK(f.events.count(EventKind::Interrupted, a) == 1);
  CHECK(f.runner.records.size() == 2);  // restarted from its reservation (zero travel here)

  CHECK(f.pool->apply_response(response("pauseTask"), ctx).ok());
  CHECK(f.pool->task(task)->status == TaskStatus::Paused);
  CHECK(f.pool->apply_response(response("resumeTask"), ctx).ok());
  CHECK(f.pool->task(task)->status == TaskStatus::Active);

  auto rm = response("removeEL");
  rm.el_id = 2;
  CHECK(f.pool->apply_response(rm, ctx).ok());
  CHECK(f.els.stops(2) == 1);

  auto bad = response("launchRocket");
  auto s = f.pool->apply_response(bad, ctx);
  REQUIRE(!s.ok());
  CHECK(s.error().message.find("unknown command") != std::string::npos);
  CHECK(s.error().code == proto::ErrorCode::InvalidArgument);
  auto wrong_pool = response("removeTask");
  wrong_pool.pool = "ptu";
  REQUIRE(!f.pool->apply_response(wrong_pool, ctx).ok());
  CHECK(f.pool->task(task)->status == TaskStatus::Active);  // changed nothing

  CHECK(f.pool->apply_response(response("removeAction"), ctx).ok());
  f.loop.run_until(2.0);
  CHECK(!f.present(a));
  CHECK(f.pool->task(task)->status == TaskStatus::Completed);  // its only Action was removed
}

TEST_CASE("EL response: removeTask and an EL error that pauses its Task") {
  PoolFixture f;
  const auto t1 = f.add_task(make_task("T1", 1.0, {entry(make_action("A", {0, 0}, 10.0), 0)}));
  const auto t2 = f.add_task(make_task("T2", 0.5, {entry(make_action("B", {0, 0}, 10.0), 0)}));
  f.loop.run_until(1.0);
  CHECK(f.pool->apply_response(response("removeTask"), {t1, 0, 1}).ok());
  CHECK(f.pool->task(t1)->status == TaskStatus::Removed);
  f.pool->report_el_error({t2, 0, 1}, proto::Error{"camera unplugged", proto::Severity::Recoverable, "EL 1"});
  CHECK(f.pool->task(t2)->status == TaskStatus::Paused);
  CHECK(f.pool->errors().back().error.source == "EL 1");
}

TEST_CASE("unknown ids give errors that name them and change nothing") {
  PoolFixture f;
  const auto no_action = f.pool->remove_action(77);
  REQUIRE(!no_action.ok());
  CHECK(no_action.error().message.find("77") != std::string::npos);
  CHECK(no_action.error().code == proto::ErrorCode::NotFound);
  const auto no_task = f.pool->pause_task(12);
  REQUIRE(!no_task.ok());
  CHECK(no_task.error().message.find("12") != std::string::npos);
  CHECK(no_task.error().code == proto::ErrorCode::NotFound);
  CHECK(!f.pool->set_priority(12, 1.0).ok());
  CHECK(!f.pool->add_action_to_task(5, make_action("x", {0, 0})).ok());
  CHECK(f.pool->tasks().empty());
  CHECK(f.pool->actions().empty());
}

TEST_CASE("query API: tasks, actions with status and λ terms, running Action, policy") {
  PoolFixture f;
  const auto a = f.add(make_action("A", {3, 4}, 2.0), 1.0);
  const auto b = f.add(make_action("B", {0, 1}, 2.0), 0.0);
  f.loop.run_until(6.0);
  const auto run = f.pool->running();
  REQUIRE(run);
  CHECK(run->id == a);
  CHECK(run->status == ActionStatus::Running);
  const auto all = f.pool->actions();
  REQUIRE(all.size() == 2);
  CHECK(all[1].id == b);
  REQUIRE(all[1].last_terms);
  CHECK(all[1].last_terms->lambda > 0);
  CHECK(f.pool->tasks().size() == 2);
  CHECK(f.pool->policy() == engine::SelectionPolicy::Greedy);
  CHECK(engine::parse_selection_policy("Roulette") == engine::SelectionPolicy::Roulette);
  CHECK(!engine::parse_selection_policy("random"));
}
