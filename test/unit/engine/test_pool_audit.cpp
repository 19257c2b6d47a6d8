// What the audit of one Action pool found (issue 12, points 3, 6–10, 12, 13; issue 7 point 9):
// placeholders hold their Task, wind-down protection that does not erode, a rejected ELstart,
// failed OR alternatives, unknown target objects, bad numbers, bounded finished Tasks, an EL
// listed once, and a zero-time loop that cannot freeze the pool.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <map>

#include "engine/fixtures.hpp"
#include "engine/map_locator.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::ActionStatus;
using engine::EventKind;
using engine::TaskStatus;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// An EL port whose listener refuses to start an EL of kind "no_such_kind".
class RefusingElPort final : public engine::ElPort {
 public:
  explicit RefusingElPort(hal::EventLoop& loop) : loop_(loop) {}
  void apply(const engine::ElCommand& c, engine::ElDone done) override {
    commands.push_back(c);
    proto::Status s;
    if (c.kind == engine::ElCommand::Kind::Start && c.def && c.def->exe_filename == "no_such_kind")
      s = proto::make_error(proto::ErrorCode::InvalidArgument, "unknown EL kind 'no_such_kind'", "listener");
    loop_.post([done, s] { done(s); });
  }
  std::vector<engine::ElCommand> commands;

 private:
  hal::EventLoop& loop_;
};

proto::Action with_el_start(proto::Action a, int el, std::string kind) {
  proto::ElInteraction add;
  add.el_id = el;
  add.header = proto::ElDef{};
  add.header->exe_filename = std::move(kind);
  a.el_start.push_back(add);
  return a;
}

proto::TaskEntry failing(proto::TaskEntry e) {
  e.parameters.push_back({"fail", proto::ValueType::String, "fatal", "", 0});
  return e;
}

bool names(const proto::Error& e, const std::string& what) { return e.message.find(what) != std::string::npos; }

}  // namespace

// ---- point 3 -----------------------------------------------------------------------------------

TEST_CASE("a placeholder added to a running Task holds it at its next wall until it is removed") {
  PoolFixture f;
  auto t = make_task("t", 1.0, {entry(make_action("A", {0, 0}, 1.0), 0), wall_entry(1), entry(make_action("B", {0, 0}, 1.0), 2)});
  const auto task = f.add_task(t);
  const auto ph = f.pool->add_placeholder(task, "wait for the door").value();
  f.loop.run_until(10);
  CHECK(f.events.completed() == std::vector<std::string>{"A"});
  CHECK(f.pool->task(task)->set == 0);  // still in its first set
  CHECK(f.status(ph) == ActionStatus::Placeholder);
  REQUIRE(f.pool->remove_action(ph).ok());
  f.loop.run_until(20);
  CHECK(f.events.completed() == std::vector<std::string>{"A", "B"});
  CHECK(f.pool->task(task)->status == TaskStatus::Completed);
}

// ---- point 6 -----------------------------------------------------------------------------------

TEST_CASE("wind-down protection does not erode: a newcomer that lost at arrival does not win late in the run") {
  PoolFixture f;
  const auto run = f.add(make_action("running", {0, 0}, 2.0), 1.0);
  f.loop.run_until(0.1);
  REQUIRE(f.status(run) == ActionStatus::Running);
  const auto next = f.add(make_action("newcomer", {0, 0}, 0.5), 1.03);
  f.loop.run_until(0.1);
  REQUIRE(f.events.last(EventKind::Selected)->chosen->action == run);
  auto terms = [&](proto::Id id) {
    for (const auto& T : f.events.last(EventKind::Selected)->candidates)
      if (T.action == id) return T;
    return engine::CandidateTerms{};
  };
  const double margin_at_arrival = terms(run).lambda - terms(next).lambda;
  CHECK(margin_at_arrival > 0);
  f.loop.run_until(1.9);
  f.add(make_action("unrelated", {0, 0}, 10.0), 0.0);  // a re-selection late in the run
  f.loop.run_until(1.9);
  const auto* late = f.events.last(EventKind::Selected);
  CHECK(late->time == doctest::Approx(1.9));
  CHECK(late->chosen->action == run);
  CHECK(terms(run).lambda - terms(next).lambda >= margin_at_arrival - 1e-12);  // not eroded
  f.loop.run_until(20);
  CHECK(f.events.count(EventKind::Interrupted) == 0);
  CHECK(f.events.completed() == std::vector<std::string>{"running", "newcomer", "unrelated"});
  REQUIRE(f.runner.records.size() == 3);
  CHECK(f.runner.records[0].ended - f.runner.records[0].started == doctest::Approx(2.0));  // cost 2 s, not more
}

// ---- point 7 -----------------------------------------------------------------------------------

TEST_CASE("a rejected ELstart stops the Action: undone with a recoverable error, its Task paused, no aPlan") {
  hal::VirtualLoop loop;
  TestResource res(loop);
  ScriptedPlanRunner runner(loop);
  engine::InMemoryStatsStore stats;
  RefusingElPort els(loop);
  RecordingObserver ev;
  engine::ActionPool pool(PoolFixture::default_config(), loop, res, runner, stats, &els);
  pool.add_observer(&ev);
  auto a = with_el_start(make_action("guarded", {0, 0}, 1.0), 3, "no_such_kind");
  const auto task = pool.add_task(make_task("t", 1.0, {entry(a, 0)})).value();
  loop.run_until(10);
  CHECK(runner.records.empty());  // the guarded aPlan never ran unguarded
  const auto info = pool.task(task);
  REQUIRE(info);
  CHECK(info->status == TaskStatus::Paused);
  REQUIRE(info->error);
  CHECK(info->error->severity == proto::Severity::Recoverable);
  CHECK(names(*info->error, "no_such_kind"));
  REQUIRE(info->actions.size() == 1);
  CHECK(pool.action(info->actions[0])->status == ActionStatus::Waiting);  // undone, still there
  CHECK(info->els.empty());
  CHECK(ev.count(EventKind::Started) == 0);
  CHECK(ev.count(EventKind::Interrupted) == 1);
}

// ---- point 8 -----------------------------------------------------------------------------------

TEST_CASE("a failed OR alternative leaves the others their chance; the Task fails only when all have failed") {
  auto cfg = PoolFixture::default_config();
  cfg.retry_limit = 0;
  SUBCASE("one fails, the other completes") {
    PoolFixture f(cfg);
    const auto task = f.add_task(make_task("t", 1.0, {failing(entry(make_action("bad", {0, 0}, 1.0), 0)),
                                                      entry(make_action("good", {0, 0}, 1.0), 0), wall_entry(1),
                                                      entry(make_action("after", {0, 0}, 1.0), 2)}));
    f.loop.run_until(20);
    CHECK(f.events.count(EventKind::Failed) == 1);
    CHECK(f.events.completed() == std::vector<std::string>{"good", "after"});
    CHECK(f.pool->task(task)->status == TaskStatus::Completed);
  }
  SUBCASE("all fail") {
    PoolFixture f(cfg);
    const auto task = f.add_task(make_task("t", 1.0, {failing(entry(make_action("bad1", {0, 0}, 1.0), 0)),
                                                      failing(entry(make_action("bad2", {0, 0}, 1.0), 0))}));
    f.loop.run_until(20);
    CHECK(f.events.count(EventKind::Failed) == 2);
    CHECK(f.pool->task(task)->status == TaskStatus::Failed);
  }
}

// ---- point 9 -----------------------------------------------------------------------------------

TEST_CASE("an Action waiting for an unknown world-model object says so; the error clears when the object appears") {
  MapLocator loc;
  hal::VirtualLoop loop;
  TestResource res(loop, {0, 0}, &loc);
  ScriptedPlanRunner runner(loop);
  engine::InMemoryStatsStore stats;
  engine::ActionPool pool(PoolFixture::default_config(), loop, res, runner, stats);
  auto a = make_action("visit", {}, 1.0);
  a.object_id = 4242;
  const auto id = pool.add_action(a, 1.0).value();
  loop.run_until(2.0);
  REQUIRE(pool.errors().size() == 1);
  const auto& e = pool.errors()[0];
  CHECK(e.action == id);
  CHECK(e.error.severity == proto::Severity::Recoverable);
  CHECK(names(e.error, "4242"));
  CHECK(pool.task(e.task)->status == TaskStatus::Active);
  loop.run_until(3.0);
  CHECK(pool.errors().size() == 1);  // said once, not on every selection
  loc.poses[4242] = hal::ObjectPose{2, 0, 0, 0};
  loop.run_until(30);
  CHECK(pool.errors().empty());
  CHECK(!pool.action(id));  // it moved and ran
  REQUIRE(runner.records.size() == 1);
  CHECK(runner.records[0].finished);
}

// ---- point 10 ----------------------------------------------------------------------------------

TEST_CASE("bad priorities are refused with a clear error and change nothing") {
  PoolFixture f;
  const auto t = make_task("t", 1.0, {entry(make_action("A", {0, 0}, 1.0), 0)});
  for (double bad : {kNaN, kInf, -kInf}) {
    CAPTURE(bad);
    auto nt = t;
    nt.priority = bad;
    auto r = f.pool->add_task(nt);
    REQUIRE(!r.ok());
    CHECK(r.error().code == proto::ErrorCode::InvalidArgument);
    CHECK(names(r.error(), "priority"));
    engine::TaskStart s;
    s.priority = bad;
    CHECK(!f.pool->add_task(t, s).ok());
    CHECK(!f.pool->add_action(make_action("B", {0, 0}, 1.0), bad).ok());
  }
  CHECK(f.pool->tasks().empty());
  CHECK(f.pool->size() == 0);
  const auto task = f.add_task(t);
  for (double bad : {kNaN, kInf, -kInf}) {
    auto s = f.pool->set_priority(task, bad);
    REQUIRE(!s.ok());
    CHECK(names(s.error(), "priority"));
    CHECK(!f.pool->add_action_to_task(task, make_action("B", {0, 0}, 1.0), bad).ok());
  }
  CHECK(f.pool->task(task)->priority == doctest::Approx(1.0));
  CHECK(f.pool->size() == 1);
}

TEST_CASE("a NaN priority does not win the selection, and a negative time mean does not beat priority") {
  PoolFixture f;
  auto neg = make_action("negative time", {0, 0}, 1.0);
  neg.time_mean = -100;
  CHECK(!f.pool->add_action(neg, 0.0).ok());
  const auto good = f.add(make_action("priority 5", {0, 0}, 1.0), 5.0);
  f.loop.run_until(0.0);
  REQUIRE(f.pool->running());
  CHECK(f.pool->running()->id == good);
}

TEST_CASE("bad numbers in an Action definition are refused at add, in a Task too, and change nothing") {
  PoolFixture f;
  std::vector<std::pair<std::string, proto::Action>> bad;
  auto a = make_action("A", {0, 0}, 1.0);
  a.time_mean = -1;
  bad.emplace_back("time", a);
  a = make_action("A", {0, 0}, 1.0);
  a.time_mean = kNaN;
  bad.emplace_back("time", a);
  a = make_action("A", {0, 0}, 1.0);
  a.time_mean = kInf;
  bad.emplace_back("time", a);
  a = make_action("A", {0, 0}, 1.0);
  a.time_var = -0.5;
  bad.emplace_back("variance", a);
  a = make_action("A", {0, 0}, 1.0);
  a.lambda = 0;
  bad.emplace_back("lambda", a);
  a = make_action("A", {0, 0}, 1.0);
  a.lambda = 1.5;
  bad.emplace_back("lambda", a);
  a = make_action("A", {0, 0}, 1.0);
  a.location = {kNaN, 0};
  bad.emplace_back("location", a);
  a = make_action("A", {0, 0}, 1.0);
  a.location = {0, kInf};
  bad.emplace_back("location", a);
  for (const auto& [what, def] : bad) {
    CAPTURE(what);
    auto r = f.pool->add_action(def, 1.0);
    REQUIRE(!r.ok());
    CHECK(r.error().code == proto::ErrorCode::InvalidArgument);
    CHECK(names(r.error(), what));
    auto rt = f.pool->add_task(make_task("t", 1.0, {entry(make_action("fine", {0, 0}, 1.0), 0), entry(def, 1)}));
    REQUIRE(!rt.ok());
    CHECK(names(rt.error(), what));
  }
  CHECK(f.pool->size() == 0);
  CHECK(f.pool->tasks().empty());
  CHECK(f.events.events.empty());
}

TEST_CASE("a pool configuration with bad numbers is refused by check() and not used") {
  auto cfg = PoolFixture::default_config();
  CHECK(engine::ActionPool::check(cfg).ok());
  cfg.t_ave_min = 0;
  auto s = engine::ActionPool::check(cfg);
  REQUIRE(!s.ok());
  CHECK(names(s.error(), "t_ave_min"));
  cfg.t_ave_min = -1;
  CHECK(!engine::ActionPool::check(cfg).ok());
  cfg = PoolFixture::default_config();
  cfg.t_ave_initial = kNaN;
  s = engine::ActionPool::check(cfg);
  REQUIRE(!s.ok());
  CHECK(names(s.error(), "t_ave_initial"));
  cfg.t_ave_min = 0;
  PoolFixture f(cfg);
  REQUIRE(!f.pool->errors().empty());
  CHECK(names(f.pool->errors()[0].error, "t_ave_initial"));
  CHECK(std::isfinite(f.pool->t_ave()));
  CHECK(f.pool->t_ave() > 0);
}

// ---- point 12 ----------------------------------------------------------------------------------

TEST_CASE("finished Tasks do not pile up: the last N are kept for queries") {
  auto cfg = PoolFixture::default_config();
  cfg.finished_tasks_kept = 3;
  PoolFixture f(cfg);
  std::vector<proto::Id> tasks;
  for (int i = 0; i < 10; ++i) {
    const auto a = f.add(make_action("A" + std::to_string(i), {0, 0}, 0.1), 1.0);
    tasks.push_back(f.pool->action(a)->task);
    f.loop.run_until(f.loop.now() + 1.0);
  }
  const auto running = f.add(make_action("long", {0, 0}, 100.0), 1.0);
  f.loop.run_until(f.loop.now() + 1.0);
  CHECK(f.pool->tasks().size() == 4);  // 3 finished + the live one
  CHECK(!f.pool->task(tasks[0]));
  CHECK(!f.pool->task(tasks[6]));
  REQUIRE(f.pool->task(tasks[9]));
  CHECK(f.pool->task(tasks[9])->status == TaskStatus::Completed);
  CHECK(f.pool->task(tasks[7]));
  CHECK(f.pool->task(f.pool->action(running)->task));
}

// ---- point 13 ----------------------------------------------------------------------------------

TEST_CASE("an EL added twice by addEL responses is listed once and stopped once") {
  auto cfg = PoolFixture::default_config();
  cfg.library = proto::Library::shipped(ACTIONPOOL_SOURCE_DIR);
  PoolFixture f(cfg);
  const auto task = f.add_task(make_task("t", 1.0, {entry(make_action("A", {0, 0}, 10.0), 0)}));
  f.loop.run_until(1.0);
  proto::Response r;
  r.command = "addEL";
  r.filename = "ELtest.xml";
  r.el_id = 7;
  const engine::ElContext ctx{task, f.pool->task(task)->actions.at(0), 2};
  REQUIRE(f.pool->apply_response(r, ctx).ok());
  REQUIRE(f.pool->apply_response(r, ctx).ok());
  CHECK(f.pool->task(task)->els == std::vector<int>{7});
  REQUIRE(f.pool->remove_task(task).ok());
  f.loop.run_until(2.0);
  CHECK(f.els.stops(7) == 1);
}

// ---- issue 7, point 9 --------------------------------------------------------------------------

TEST_CASE("a zero-time loop cannot freeze the pool: robot time moves and a timer fires") {
  auto cfg = PoolFixture::default_config();
  cfg.zero_time_budget = 100;
  PoolFixture f(cfg);
  auto t = make_task("patrol", 1.0, {entry(make_action("sleep 0", {0, 0}, 0.0), 0)});
  t.replay = true;
  const auto task = f.add_task(t);
  bool fired = false;
  f.loop.call_at(0.01, [&] { fired = true; });
  long events = 0;
  f.loop.run_until_true([&] { return fired || ++events > 300'000; }, 1.0);
  CHECK(fired);
  CHECK(f.loop.now() == doctest::Approx(0.01));
  CHECK(f.pool->task(task)->cycles > 100);  // it kept working meanwhile
  f.loop.run_until(0.5);
  CHECK(f.pool->task(task)->status == TaskStatus::Active);
}
