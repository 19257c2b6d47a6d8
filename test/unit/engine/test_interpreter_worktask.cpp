// workTasks (thesis §6.2.2): reusable groups of uTasks, run from a node of category WorkTask with
// their Parameters bound from the node and their ReturnValues returned to it; nested, and
// paused / resumed / aborted through.
#include "interpreter_fixture.hpp"

#include <filesystem>
#include <fstream>
#include <random>

#include "actionpool/engine/interpreter_plan_runner.hpp"
#include "actionpool/proto/xml.hpp"

using namespace aptest;

namespace {

// workTask Wait(secs = 1.0) -> slept: Sleep(secs), then slept = secs.
Plan wait_worktask() {
  Plan p;
  p.parameters = {P("secs", ValueType::Double, "1.0")};
  p.return_values = {P("slept", ValueType::Double, "")};
  p.nodes = {Start(), N(1, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "secs")}),
             N(2, "PS_uTaskSetVariable", "PS", {P("value", ValueType::Double, "secs")},
               {P("result", ValueType::Double, "slept")}),
             Final(3)};
  p.connections = {C(0, 1), C(1, 2), C(2, 3)};
  return p;
}

// workTask Twice(secs) -> total: Wait(secs) then Wait(2 * secs as given by the caller in secs2).
Plan twice_worktask() {
  Plan p;
  p.parameters = {P("secs", ValueType::Double, "0"), P("secs2", ValueType::Double, "0")};
  p.return_values = {P("first", ValueType::Double, ""), P("second", ValueType::Double, "")};
  p.nodes = {Start(),
             N(1, "Wait", "WorkTask", {P("secs", ValueType::Double, "secs")}, {P("slept", ValueType::Double, "first")}),
             N(2, "Wait", "WorkTask", {P("secs", ValueType::Double, "secs2")}, {P("slept", ValueType::Double, "second")}),
             Final(3)};
  p.connections = {C(0, 1), C(1, 2), C(2, 3)};
  return p;
}

// workTask Guarded: Probe(duration) -- for abort and pause through a workTask.
Plan probe_worktask() {
  Plan p;
  p.parameters = {P("d", ValueType::Double, "10")};
  p.nodes = {Start(), N(1, "PS_uTaskProbe", "PS", {P("duration", ValueType::Double, "d")}), Final(2)};
  p.connections = {C(0, 1), C(1, 2)};
  return p;
}

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("actionpool-worktasks-" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

}  // namespace

TEST_CASE("a workTask node binds its Parameters to the sub-plan's and receives its ReturnValues") {
  Fixture f;
  f.worktasks.add("Wait", wait_worktask());
  Plan p = single(N(0, "Wait", "WorkTask", {P("secs", ValueType::Integer, "var_t")},
                    {P("slept", ValueType::Double, "var_total")}));
  p.parameters = {P("var_t", ValueType::Integer, "3")};
  p.return_values = {P("var_total", ValueType::Double, "")};
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK_FALSE(f.result->error);
  CHECK(f.done_at == doctest::Approx(3.0));
  CHECK(f.ret("var_total") == Value(3.0));
  CHECK(f.order() == std::vector<std::string>{"STARTSTATE", "Wait", "STARTSTATE", "PS_uTaskSleep",
                                              "PS_uTaskSetVariable", "FINALSTATE", "FINALSTATE"});
}

TEST_CASE("an unbound workTask Parameter keeps the sub-plan's own value") {
  Fixture f;
  f.worktasks.add("Wait", wait_worktask());
  f.start(single(N(0, "Wait", "WorkTask")));
  f.loop.run_until_idle();
  CHECK(f.done_at == doctest::Approx(1.0));
}

TEST_CASE("workTasks nest; node events carry the depth and the path through the workTask nodes") {
  Fixture f;
  f.worktasks.add("Wait", wait_worktask());
  f.worktasks.add("Twice", twice_worktask());
  Plan p = single(N(0, "Twice", "WorkTask", {P("secs", ValueType::Double, "0.5"), P("secs2", ValueType::Double, "2")},
                    {P("first", ValueType::Double, "var_a"), P("second", ValueType::Double, "var_b")}));
  p.return_values = {P("var_a", ValueType::Double, ""), P("var_b", ValueType::Double, "")};
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK_FALSE(f.result->error);
  CHECK(f.done_at == doctest::Approx(2.5));
  CHECK(f.ret("var_a") == Value(0.5));
  CHECK(f.ret("var_b") == Value(2.0));
  std::vector<std::string> sleeps;
  for (const auto& e : f.events)
    if (e.node_name == "PS_uTaskSleep") {
      CHECK(e.depth == 2);
      sleeps.push_back(e.path);
    }
  CHECK(sleeps == std::vector<std::string>{
                      "workTask Twice (node 1) > workTask Wait (node 1) > uTask PS_uTaskSleep (node 1)",
                      "workTask Twice (node 1) > workTask Wait (node 2) > uTask PS_uTaskSleep (node 1)"});
}

TEST_CASE("abort goes through nested workTasks to the running uTask, once, and done is never called") {
  Fixture f;
  f.worktasks.add("Guarded", probe_worktask());
  Plan outer;
  outer.nodes = {Start(), N(1, "Guarded", "WorkTask"), Final(2)};
  outer.connections = {C(0, 1), C(1, 2)};
  f.worktasks.add("Outer", outer);
  f.start(single(N(0, "Outer", "WorkTask")));
  f.loop.run_until(4.0);
  REQUIRE(f.probe->starts == 1);
  f.run->abort();
  CHECK(f.probe->aborts == 1);
  CHECK(f.loop.run_until_idle());
  CHECK(f.done_calls == 0);
  CHECK(f.probe->aborts == 1);
}

TEST_CASE("pause and resume go through a workTask; Sleep inside it keeps its remaining time") {
  Fixture f;
  f.worktasks.add("Wait", wait_worktask());
  f.start(single(N(0, "Wait", "WorkTask", {P("secs", ValueType::Double, "3")})));
  f.loop.run_until(1.0);
  f.run->pause();
  f.loop.run_until(4.0);
  f.run->resume();
  f.loop.run_until_idle();
  CHECK(f.done_at == doctest::Approx(6.0));
}

TEST_CASE("an error inside a workTask names the path to the failing node") {
  Fixture f;
  Plan w = probe_worktask();
  w.nodes[1].parameters.push_back(P("fail", ValueType::String, "camera unplugged"));
  f.worktasks.add("Guarded", w);
  f.start(single(N(0, "Guarded", "WorkTask")));
  f.loop.run_until_idle();
  REQUIRE(f.result);
  REQUIRE(f.result->error);
  CHECK(f.result->error->message == "camera unplugged");
  CHECK(f.result->error->source == "workTask Guarded (node 1) > uTask PS_uTaskProbe (node 1)");
}

TEST_CASE("workTask problems are found before anything runs") {
  Fixture f;
  f.worktasks.add("Wait", wait_worktask());
  SUBCASE("unknown workTask") {
    auto errors = f.interpreter->validate(single(N(0, "LookAround", "WorkTask")));
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].message == "node 1 (LookAround): unknown workTask LookAround");
    CHECK(errors[0].source == "workTask LookAround (node 1)");
  }
  SUBCASE("a Parameter the workTask does not have") {
    auto errors = f.interpreter->validate(single(N(0, "Wait", "WorkTask", {P("seconds", ValueType::Double, "1")})));
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].message == "node 1 (Wait): unknown parameter seconds; it takes secs");
  }
  SUBCASE("a ReturnValue the workTask does not have") {
    auto errors = f.interpreter->validate(
        single(N(0, "Wait", "WorkTask", {}, {P("elapsed", ValueType::Double, "var_x")})));
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].message == "node 1 (Wait): unknown ReturnValue elapsed; it returns slept");
  }
  SUBCASE("recursion") {
    Plan a = single(N(0, "B", "WorkTask"));
    Plan b = single(N(0, "A", "WorkTask"));
    f.worktasks.add("A", a);
    f.worktasks.add("B", b);
    auto errors = f.interpreter->validate(single(N(0, "A", "WorkTask")));
    REQUIRE(errors.size() == 1);
    CHECK(errors[0].message == "node 1 (A): workTask recursion A > B > A");
    CHECK(errors[0].source == "workTask A (node 1) > workTask B (node 1) > workTask A (node 1)");
  }
  SUBCASE("a broken node inside the workTask") {
    Plan w = wait_worktask();
    w.nodes[1].name = "PS_uTaskSleeep";
    f.worktasks.add("Broken", w);
    f.start(single(N(0, "Broken", "WorkTask")));
    f.loop.run_until_idle();
    REQUIRE(f.result);
    REQUIRE(f.result->error);
    CHECK(f.result->error->source == "workTask Broken (node 1) > uTask PS_uTaskSleeep (node 1)");
    CHECK(f.events.empty());
  }
}

TEST_CASE("no workTask source configured: a workTask node is an error, not a crash") {
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  engine::Interpreter interpreter(loop, robot, utasks);
  auto errors = interpreter.validate(single(N(0, "Wait", "WorkTask")));
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].message == "node 1 (Wait): no workTask library is configured, so workTask Wait cannot be found");
}

TEST_CASE("LibraryWorkTaskSource loads <name>.xml from the worktask folders once, and reports bad files") {
  TempDir dir;
  proto::Library library;
  library.worktask_dirs = {dir.path};
  dir.write("Nap.xml", proto::save_plan(wait_worktask()));
  dir.write("Bad.xml", "<Plan>\n  <SingleTask name=\"STARTSTATE\" id=\"zero\"/>\n</Plan>\n");
  engine::LibraryWorkTaskSource source(library);

  auto nap = source.find("Nap");
  const std::string nap_error = nap.ok() ? "" : nap.error().message;
  INFO(nap_error);
  REQUIRE(nap.ok());
  const auto first = nap.value();
  std::filesystem::remove(dir.path / "Nap.xml");
  auto again = source.find("Nap");
  REQUIRE(again.ok());
  CHECK(again.value() == first);  // cached

  auto missing = source.find("LookAround");
  REQUIRE(!missing.ok());
  CHECK(missing.error().message.find("no LookAround.xml in the worktask folders") != std::string::npos);
  CHECK(missing.error().code == proto::ErrorCode::NotFound);

  auto bad = source.find("Bad");
  REQUIRE(!bad.ok());
  const auto& why = bad.error().message;
  CHECK(why.find("workTask Bad does not load: ") == 0);
  CHECK(why.find("Bad.xml:2") != std::string::npos);  // the loader's file:line

  auto escape = source.find("../Nap");
  REQUIRE(!escape.ok());
  CHECK(escape.error().message.find("refused") != std::string::npos);

  // And the interpreter runs a workTask loaded from a file.
  dir.write("Nap2.xml", proto::save_plan(wait_worktask()));
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  utasks::register_basic_utasks(utasks);
  engine::Interpreter interpreter(loop, robot, utasks, &source);
  std::optional<engine::PlanResult> result;
  auto run = interpreter.start(single(N(0, "Nap2", "WorkTask", {P("secs", ValueType::Double, "2")},
                                        {P("slept", ValueType::Double, "var_s")})),
                               {}, [&](engine::PlanResult r) { result = std::move(r); });
  loop.run_until_idle();
  REQUIRE(result);
  CHECK_FALSE(result->error);
  CHECK(loop.now() == doctest::Approx(2.0));
}

TEST_CASE("the shipped workTask SleepRepeat loads without warnings and runs from the library") {
  const auto library = proto::Library::shipped(ACTIONPOOL_SOURCE_DIR);
  auto loaded = proto::load_plan(std::filesystem::path(ACTIONPOOL_SOURCE_DIR) / "tasks/worktasks/SleepRepeat.xml");
  INFO(loaded.diagnostics.str());
  REQUIRE(loaded);
  CHECK(loaded.diagnostics.items.empty());

  engine::LibraryWorkTaskSource source(library);
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  utasks::register_basic_utasks(utasks);
  engine::Interpreter interpreter(loop, robot, utasks, &source);
  Plan p = single(N(0, "SleepRepeat", "WorkTask",
                    {P("times", ValueType::Integer, "var_times"), P("sleepTime", ValueType::Double, "2")},
                    {P("done", ValueType::Integer, "var_done")}));
  p.parameters = {P("var_times", ValueType::Integer, "1")};
  p.return_values = {P("var_done", ValueType::Integer, "")};
  std::optional<engine::PlanResult> result;
  auto run = interpreter.start(p, {{"var_times", 3}}, [&](engine::PlanResult r) { result = std::move(r); });
  loop.run_until_idle();
  REQUIRE(result);
  REQUIRE_FALSE(result->error);
  CHECK(result->returns.at("var_done") == Value(3));
  CHECK(loop.now() == doctest::Approx(6.0));
}

TEST_CASE("InterpreterPlanRunner: the pool's runner over the library's workTasks and the caller's uTasks") {
  Plan p = single(N(0, "SleepRepeat", "WorkTask",
                    {P("times", ValueType::Integer, "2"), P("sleepTime", ValueType::Double, "1.5")},
                    {P("done", ValueType::Integer, "var_done")}));
  p.return_values = {P("var_done", ValueType::Integer, "")};
  hal::VirtualLoop loop;
  test::TestRobot robot;
  engine::InterpreterPlanRunner runner(loop, robot, proto::Library::shipped(ACTIONPOOL_SOURCE_DIR),
                                       utasks::register_basic_utasks);
  CHECK(runner.utasks().create("PS_uTaskSleep") != nullptr);
  std::optional<engine::PlanResult> result;
  auto run = runner.start(p, {}, [&](engine::PlanResult r) { result = std::move(r); });
  loop.run_until_idle();
  REQUIRE(result);
  REQUIRE_FALSE(result->error);
  CHECK(result->returns.at("var_done") == Value(2));
  CHECK(loop.now() == doctest::Approx(3.0));

  // Without the caller's uTasks the workTask's Sleep nodes are unknown: the plan is refused.
  engine::InterpreterPlanRunner bare(loop, robot, proto::Library::shipped(ACTIONPOOL_SOURCE_DIR), {});
  std::optional<engine::PlanResult> refused;
  auto none = bare.start(p, {}, [&](engine::PlanResult r) { refused = std::move(r); });
  loop.run_until_idle();
  REQUIRE(refused);
  REQUIRE(refused->error);
  CHECK(refused->error->message.find("Sleep") != std::string::npos);
}
