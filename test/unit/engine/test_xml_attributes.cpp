// Every thesis XML attribute the engine uses reaches it (Tables 6.2, 6.3; SPEC §2): files are
// parsed by the real loader (proto/xml.hpp) and run in a pool.
#include <doctest/doctest.h>

#include <cmath>
#include <map>

#include "actionpool/proto/xml.hpp"
#include "engine/fixtures.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::EventKind;
using engine::TaskStatus;

namespace {

const char* kPlan = R"(
  <Plan>
    <Parameter type="Double" value="1.0" name="duration" description=""/>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0" priority="" description=""/>
    <SingleTask name="PS_uTaskSleep" category="PS" id="1" priority="" description="">
      <Parameter type="Double" value="duration" name="sleepTime" description=""/>
    </SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="2" priority="" description=""/>
    <Connections>
      <Connect From="0" FromPos="3" To="1" ToPos="1"/>
      <Connect From="1" FromPos="3" To="2" ToPos="1"/>
    </Connections>
  </Plan>)";

proto::Action action_xml(const std::string& attrs, const std::string& inner = "") {
  const std::string xml = "<Action " + attrs + " version=\"1\" description=\"\">" + inner + kPlan + "</Action>";
  auto r = proto::parse_action(xml, "test.xml");
  INFO(r.diagnostics.str());
  REQUIRE(r);
  return *r.value;
}

// Parse a Task and attach Action definitions to its entries by file name.
proto::Task task_xml(const std::string& xml, const std::map<std::string, proto::Action>& actions) {
  auto r = proto::parse_task(xml, "task.xml");
  INFO(r.diagnostics.str());
  REQUIRE(r);
  for (auto& e : r.value->entries)
    if (!e.filename.empty()) e.action = actions.at(e.filename);
  return *r.value;
}

}  // namespace

TEST_CASE("Task priority, Action location, sigma, time and lambda") {
  PoolFixture f;
  auto a = action_xml(R"(name="Go" objectID="" location="3, 4, 0" sigma="0.2, 0.3, 0.4" lambda="0.5" time="10, 4")");
  auto t = task_xml(R"(<Task name="t" id="" priority="0.7" permanent="0" replay="0" description="">
      <Action filename="Go.xml" order="0" wall="0" last="0">
        <Parameter type="Double" value="2" name="duration" description=""/>
      </Action></Task>)",
                    {{"Go.xml", a}});
  f.add_task(t);
  f.loop.run_until(0.0);
  const auto* sel = f.events.last(EventKind::Selected);
  CHECK(sel->chosen->p == doctest::Approx(0.7));     // priority
  CHECK(sel->chosen->t_p == doctest::Approx(10.0));  // time="mean, var" is the prior
  CHECK(sel->chosen->v_p == doctest::Approx(4.0));
  CHECK(sel->chosen->t_r == doctest::Approx(5.0));   // location (3, 4)
  f.loop.run_until(100);
  REQUIRE(f.resource.calls.reserves.size() == 1);
  CHECK(f.resource.calls.reserves[0] == std::vector<double>{3, 4, 0});
  CHECK(f.resource.calls.reserve_sigmas[0] == std::vector<double>{0.2, 0.3, 0.4});  // sigma
  // lambda="0.5": one observation of 2 s moves the mean halfway from the prior 10
  const auto st = f.pool->plan_stats(engine::ActionPool::definition_key(a));
  REQUIRE(st);
  CHECK(st->mean == doctest::Approx(6.0));
}

TEST_CASE("objectID: a world-model object is the target; objectID=1 needs no reservation") {
  struct Loc final : hal::ObjectLocator {
    std::optional<hal::ObjectPose> locate(proto::Id id) const override {
      if (id == 12) return hal::ObjectPose{0, 2, 0, 0};
      return std::nullopt;
    }
  } loc;
  hal::VirtualLoop loop;
  TestResource res(loop, {0, 0}, &loc);
  ScriptedPlanRunner runner(loop);
  engine::InMemoryStatsStore stats;
  engine::ActionPool pool(PoolFixture::default_config(), loop, res, runner, stats);
  REQUIRE(pool.add_action(action_xml(R"(name="Obj" objectID="12" lambda="0.1" time="1, 0")"), 1.0).ok());
  REQUIRE(pool.add_action(action_xml(R"(name="Self" objectID="1" lambda="0.1" time="1, 0")"), 0.5).ok());
  loop.run_until(100);
  REQUIRE(res.calls.reserve_objects.size() == 1);
  CHECK(res.calls.reserve_objects[0] == std::optional<proto::Id>(12));
  CHECK(pool.size() == 0);  // both ran
}

TEST_CASE("ELstart / ELfinal: ADD and RM with ids filled in from the Action; 0 = independent") {
  PoolFixture f;
  auto a = action_xml(R"(name="Guarded" objectID="1" lambda="0.1" time="1, 0")", R"(
    <ELstart>
      <ADD taskID="" actionID="" EL_ID="1">
        <ELheader threshold="0.9" objectID="" exeFilename="human_too_close.py" description="">
          <RESPONSE command="addAction" filename="Sleep.xml" pool="base" actionID="999"/>
        </ELheader>
      </ADD>
    </ELstart>
    <ELfinal>
      <ADD taskID="0" actionID="0" EL_ID="2">
        <ELheader threshold="1" objectID="" exeFilename="human_too_far.py" description=""/>
      </ADD>
      <RM taskID="" actionID="" EL_ID="1"/>
    </ELfinal>)");
  const auto id = f.add(a, 1.0);
  const auto task = f.pool->action(id)->task;
  f.loop.run_until(100);
  REQUIRE(f.els.commands.size() == 3);
  const auto& c0 = f.els.commands[0];
  CHECK(c0.kind == engine::ElCommand::Kind::Start);
  CHECK(c0.el == 1);
  CHECK(c0.task == task);   // empty taskID: the Action's Task
  CHECK(c0.action == id);   // empty actionID: the Action
  REQUIRE(c0.def);
  CHECK(c0.def->threshold == doctest::Approx(0.9));
  CHECK(c0.def->responses.at(0).command == "addAction");
  const auto& c1 = f.els.commands[1];
  CHECK(c1.kind == engine::ElCommand::Kind::Start);
  CHECK(c1.el == 2);
  CHECK(c1.task == 0);  // independent
  CHECK(c1.action == 0);
  const auto& c2 = f.els.commands[2];
  CHECK(c2.kind == engine::ElCommand::Kind::Stop);
  CHECK(c2.el == 1);
  CHECK(c2.task == task);
  // ELstart ran after the reservation and before the aPlan, ELfinal after it
  CHECK(f.runner.records.size() == 1);
  CHECK(f.els.running.count({0, 2}) == 1);  // the independent EL outlives the Task
}

TEST_CASE("permanent, replay, order / wall / last and Parameter overrides from a Task file") {
  std::map<std::string, proto::Action> lib{
      {"A.xml", action_xml(R"(name="A" objectID="1" lambda="0.1" time="1, 0")")},
      {"B.xml", action_xml(R"(name="B" objectID="" location="5, 0" lambda="0.1" time="1, 0")")},
      {"C.xml", action_xml(R"(name="C" objectID="" location="1, 0" lambda="0.1" time="1, 0")")},
      {"D.xml", action_xml(R"(name="D" objectID="1" lambda="0.1" time="1, 0")")}};
  const std::string body = R"(
      <Target id="33" name="person" description="who to look at"/>
      <Parameter type="Double" value="3" name="duration" description=""/>
      <Action filename="A.xml" order="0" wall="0" last="0"/>
      <Action filename="" wall="1" order="1" last="0"/>
      <Action filename="B.xml" order="2" wall="0" last="0"/>
      <Action filename="C.xml" order="2" wall="0" last="0"/>
      <Action filename="" wall="1" order="3" last="1"/>
      <Action filename="D.xml" order="4" wall="0" last="0"/>
    </Task>)";
  SUBCASE("episodic") {
    PoolFixture f;
    const auto id = f.add_task(task_xml(R"(<Task name="e" id="" priority="1" permanent="0" replay="0" description="">)" + body, lib));
    f.loop.run_until(100);
    CHECK(f.events.completed() == std::vector<std::string>{"A", "C"});  // OR: C is nearer; last: no D
    CHECK(f.pool->task(id)->status == TaskStatus::Completed);
    REQUIRE(f.runner.records.size() == 2);
    CHECK(f.runner.records[0].params.at("duration") == proto::Value(3.0));  // Task Parameter overrides
    CHECK(f.runner.records[0].params.at("person") == proto::Value(std::int64_t{33}));  // Target
  }
  SUBCASE("permanent") {
    PoolFixture f;
    const auto id = f.add_task(task_xml(R"(<Task name="p" id="" priority="1" permanent="1" replay="0" description="">)" + body, lib));
    f.loop.run_until(100);
    CHECK(f.pool->task(id)->status == TaskStatus::Idle);
  }
  SUBCASE("replay") {
    PoolFixture f;
    const auto id = f.add_task(task_xml(R"(<Task name="r" id="" priority="1" permanent="0" replay="1" description="">)" + body, lib));
    f.loop.run_until(60);
    CHECK(f.pool->task(id)->cycles >= 2);
    CHECK(f.pool->task(id)->status == TaskStatus::Active);
  }
}

TEST_CASE("the shipped demo Tasks load by name through the library") {
  auto cfg = PoolFixture::default_config();
  cfg.library = proto::Library::shipped(ACTIONPOOL_SOURCE_DIR);
  PoolFixture f(cfg);
  auto r = f.pool->add_task_file("fetchDrink");
  REQUIRE(r.ok());
  CHECK(f.pool->task(r.value())->actions.size() == 2);  // water ∨ coffee
  auto missing = f.pool->add_task_file("noSuchTask");
  REQUIRE(!missing.ok());
  CHECK(missing.error().message.find("noSuchTask.xml") != std::string::npos);
  CHECK(missing.error().code == proto::ErrorCode::NotFound);
  auto traversal = f.pool->add_task_file("../../etc/passwd");
  CHECK(!traversal.ok());
}

TEST_CASE("EL responses that name files: addAction, addTask and addEL load them from the library") {
  auto cfg = PoolFixture::default_config();
  cfg.aliases = {"PS"};  // the shipped files call the base pool PS
  cfg.library = proto::Library::shipped(ACTIONPOOL_SOURCE_DIR);
  PoolFixture f(cfg);
  const auto task = f.add_task(make_task("host", 0.2, {entry(make_action("long", {0, 0}, 50.0), 0)}));
  f.loop.run_until(1.0);
  const engine::ElContext ctx{task, f.pool->task(task)->actions.at(0), 4};

  proto::Response add_action;
  add_action.command = "addAction";
  add_action.filename = "Sleep.xml";
  add_action.pool = "PS";
  add_action.priority = 5.0;
  REQUIRE(f.pool->apply_response(add_action, ctx).ok());
  const auto info = f.pool->task(task);
  REQUIRE(info->actions.size() == 2);  // added to the EL's Task
  f.loop.run_until(1.0);
  CHECK(f.events.last(EventKind::Selected)->name == "Sleep");  // and, with priority 5, it preempts

  proto::Response add_task;
  add_task.command = "addTask";
  add_task.filename = "fetchDrink.xml";
  REQUIRE(f.pool->apply_response(add_task, ctx).ok());
  CHECK(f.pool->tasks().size() == 2);

  proto::Response add_el;
  add_el.command = "addEL";
  add_el.filename = "ELtest.xml";
  add_el.el_id = 7;
  REQUIRE(f.pool->apply_response(add_el, ctx).ok());
  CHECK(f.els.running.count({task, 7}) == 1);
  CHECK(f.pool->task(task)->els == std::vector<int>{7});

  proto::Response bad = add_action;
  bad.filename = "NoSuch.xml";
  auto s = f.pool->apply_response(bad, ctx);
  REQUIRE(!s.ok());
  CHECK(s.error().message.find("NoSuch.xml") != std::string::npos);
  CHECK(s.error().code == proto::ErrorCode::NotFound);
  REQUIRE(f.pool->remove_task(task).ok());
  CHECK(f.els.running.count({task, 7}) == 0);  // the Task's ELs go with it
}
