// What the independent audit of the aPlan interpreter found (issue 12, points 14-19): each case
// here failed before its fix.
#include "interpreter_fixture.hpp"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>

#include "actionpool/engine/check.hpp"
#include "actionpool/proto/xml.hpp"
#include "actionpool/utasks/hal_utasks.hpp"

using namespace aptest;

namespace {

std::vector<std::string> messages(const std::vector<proto::Error>& errors) {
  std::vector<std::string> out;
  for (const auto& e : errors) out.push_back(e.message);
  return out;
}

// START -> IF(IFINPUT) -> true: FINAL 8 / false: FINAL 9
Plan if_plan(ValueType type, std::string input) {
  Plan p;
  p.nodes = {Start(), If(1, type, std::move(input)), Final(8), Final(9)};
  p.connections = {C(0, 1), C(1, 8, 2), C(1, 9, 3)};
  return p;
}

// START -> Compare(a, op, b) -> var_r -> FINAL; returns var_r.
Plan compare_plan(ValueType type, std::string a, std::string op, std::string b) {
  Plan p = single(N(0, "PS_uTaskCompare", "PS",
                    {P("a", type, std::move(a)), P("op", ValueType::String, std::move(op)), P("b", type, std::move(b))},
                    {P("result", ValueType::Integer, "var_r")}));
  p.return_values = {P("var_r", ValueType::Integer, "")};
  return p;
}

}  // namespace

// ---- point 14: IF on an unset or misspelt variable ----

TEST_CASE("IF on a declared variable that has no value yet ends the plan with a recoverable error") {
  Fixture f;
  Plan p = if_plan(ValueType::Unknown, "var_done");
  p.parameters = {P("var_done", ValueType::Unknown, "")};
  REQUIRE(f.interpreter->validate(p).empty());
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.result);
  REQUIRE(f.result->error);
  CHECK(f.result->error->severity == proto::Severity::Recoverable);
  CHECK(f.result->error->message == "node 1 (IF) parameter IFINPUT: plan variable var_done has no value yet");
  CHECK(f.entered("FINALSTATE") == 0);
}

TEST_CASE("a misspelt var_ name is refused at validation, whatever the Parameter's type") {
  Fixture f;
  for (auto type : {ValueType::Unknown, ValueType::String}) {
    CAPTURE(type);
    Plan p = if_plan(type, "var_dnoe");
    p.return_values = {P("var_done", ValueType::Integer, "1")};
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"node 1 (IF): parameter IFINPUT: 'var_dnoe' names no plan variable (variables: var_done)"});
    f.start(p);
    f.loop.run_until_idle();
    REQUIRE(f.result);
    CHECK(f.result->error);
    CHECK(f.entered("FINALSTATE") == 0);
    f.result.reset();
  }
  // A uTask's String parameter too.
  Plan p = single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::String, "var_txet")}));
  p.parameters = {P("var_text", ValueType::String, "hello")};
  CHECK(messages(f.interpreter->validate(p)) ==
        std::vector<std::string>{"node 1 (PS_uTaskProbe): parameter echo: 'var_txet' names no plan variable (variables: var_text)"});
  // A name the caller passes is a variable.
  CHECK(f.interpreter->validate(p, {"var_txet"}).empty());
}

// ---- point 15: integers compare exactly ----

TEST_CASE("Compare compares integers exactly, beyond a double's 53 bits") {
  Fixture f;
  struct Case {
    std::string a, op, b;
    int expected;
  };
  for (const auto& c : {Case{"9007199254740993", "==", "9007199254740992", 0},
                        Case{"9007199254740993", ">", "9007199254740992", 1},
                        Case{"9223372036854775807", ">", "9223372036854775806", 1},
                        Case{"9223372036854775807", "!=", "9223372036854775806", 1},
                        Case{"-9223372036854775808", "<", "-9223372036854775807", 1}}) {
    for (auto type : {ValueType::Integer, ValueType::String, ValueType::Unknown}) {
      CAPTURE(c.a);
      CAPTURE(c.op);
      CAPTURE(type);
      f.result.reset();
      f.start(compare_plan(type, c.a, c.op, c.b));
      f.loop.run_until_idle();
      CHECK(f.ret("var_r") == Value(c.expected));
    }
  }
  // An Integer against a Double is exact too.
  Plan p = compare_plan(ValueType::Integer, "9007199254740993", "==", "0");
  p.nodes[1].parameters[2] = P("b", ValueType::Double, "9007199254740992");
  f.result.reset();
  f.start(p);
  f.loop.run_until_idle();
  CHECK(f.ret("var_r") == Value(0));
  p.nodes[1].parameters[2] = P("b", ValueType::Double, "2.5");
  p.nodes[1].parameters[0] = P("a", ValueType::Integer, "2");
  p.nodes[1].parameters[1] = P("op", ValueType::String, "<");
  f.result.reset();
  f.start(p);
  f.loop.run_until_idle();
  CHECK(f.ret("var_r") == Value(1));
}

// ---- point 16: a zero-time uTask loop must not freeze the clock ----

TEST_CASE("a loop whose body is Sleep(0) lets robot time move: a timer due at t=0.01 fires") {
  Fixture f;
  Plan p;
  p.parameters = {P("var_i", ValueType::Integer, "0")};
  p.nodes = {Start(), N(1, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "0")}),
             N(2, "PS_uTaskCounter", "PS", {P("value", ValueType::Integer, "var_i")}, {P("result", ValueType::Integer, "var_i")}),
             If(3, ValueType::Integer, "0"), Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 3), C(3, 9, 2), C(3, 1, 3)};
  f.start(p);
  bool fired = false;
  f.loop.call_at(0.01, [&] { fired = true; });
  int events = 0;
  while (!fired && events < 300000 && f.loop.run_one()) ++events;
  CHECK(fired);
  CHECK(f.loop.now() >= 0.01);
  f.run->abort();
}

TEST_CASE("the Appendix B loop with sleepTime 0 and retName1 0 lets robot time move") {
  Fixture f;
  Plan p;
  p.parameters = {P("var_Name2", ValueType::Integer, "1")};
  p.nodes = {Start(),
             N(1, "PS_uTaskTemplate", "PS", {P("varName2", ValueType::Integer, "0")}, {P("retName1", ValueType::Integer, "var_Name2")}),
             N(2, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "0")}), If(4, ValueType::Integer, "var_Name2"),
             Final(5)};
  p.connections = {C(0, 1), C(1, 2), C(2, 4), C(4, 5, 2), C(4, 2, 3)};
  f.start(p);
  bool fired = false;
  f.loop.call_at(0.01, [&] { fired = true; });
  int events = 0;
  while (!fired && events < 300000 && f.loop.run_one()) ++events;
  CHECK(fired);
  f.run->abort();
}

TEST_CASE("a uTask that finishes on the next turn, in a loop, lets robot time move") {
  Fixture f;
  // Probe with async=1 and duration 0 finishes through wake() on the next turn.
  Plan p;
  p.nodes = {Start(), N(1, "PS_uTaskProbe", "PS", {P("async", ValueType::Integer, "1")}), If(2, ValueType::Integer, "0"),
             Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 9, 2), C(2, 1, 3)};
  f.start(p);
  bool fired = false;
  f.loop.call_at(0.01, [&] { fired = true; });
  int events = 0;
  while (!fired && events < 300000 && f.loop.run_one()) ++events;
  CHECK(fired);
  f.run->abort();
}

// ---- point 17: out-of-range numbers are refused, not wrapped ----

TEST_CASE("Value::as_int refuses doubles that are out of range, not finite or not whole") {
  CHECK_FALSE(Value("9223372036854775808").as_int());
  CHECK_FALSE(Value("1e30").as_int());
  CHECK_FALSE(Value("-1e19").as_int());
  CHECK_FALSE(Value(1e30).as_int());
  CHECK_FALSE(Value(9223372036854775808.0).as_int());
  CHECK_FALSE(Value(std::numeric_limits<double>::infinity()).as_int());
  CHECK_FALSE(Value(std::nan("")).as_int());
  CHECK_FALSE(Value(2.5).as_int());
  CHECK_FALSE(Value("2.5").as_int());
  CHECK(Value(-9223372036854775808.0).as_int() == std::numeric_limits<std::int64_t>::min());
  CHECK(Value("9223372036854775807").as_int() == std::numeric_limits<std::int64_t>::max());
  CHECK(Value(2.0).as_int() == 2);
  CHECK(Value("-3.0").as_int() == -3);
}

TEST_CASE("an out-of-range Integer override is refused with a recoverable error and nothing runs") {
  for (const char* text : {"9223372036854775808", "1e30", "-1e19", "2.5"}) {
    CAPTURE(text);
    Fixture f;
    Plan p = single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::Integer, "var_n")}));
    p.parameters = {P("var_n", ValueType::Integer, "1")};
    f.start(p, {{"var_n", Value(std::string(text))}});
    f.loop.run_until_idle();
    REQUIRE(f.result);
    REQUIRE(f.result->error);
    CHECK(f.result->error->severity == proto::Severity::Recoverable);
    CHECK(f.probe->starts == 0);
  }
}

TEST_CASE("Integer and Double ReturnValues refuse values they cannot hold") {
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    ValueType type;
    Value value;
  };
  for (const auto& c : {Case{ValueType::Integer, Value(1e30)}, Case{ValueType::Integer, Value(inf)},
                        Case{ValueType::Integer, Value(std::nan(""))}, Case{ValueType::Integer, Value(2.5)},
                        Case{ValueType::Integer, Value("1e30")}, Case{ValueType::Double, Value(inf)},
                        Case{ValueType::Double, Value(-inf)}, Case{ValueType::Double, Value(std::nan(""))}}) {
    CAPTURE(c.value.as_string());
    Fixture f;
    Plan p = single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::Unknown, "var_in")}, {P("out", c.type, "var_out")}));
    p.return_values = {P("var_out", ValueType::Unknown, "")};
    f.start(p, {{"var_in", c.value}});
    f.loop.run_until_idle();
    REQUIRE(f.result);
    CHECK(f.result->error);
  }
  // What fits is kept: 2.0 as an Integer is 2.
  Fixture f;
  Plan p = single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::Unknown, "var_in")}, {P("out", ValueType::Integer, "var_out")}));
  p.return_values = {P("var_out", ValueType::Unknown, "")};
  f.start(p, {{"var_in", Value(2.0)}});
  f.loop.run_until_idle();
  CHECK(f.ret("var_out") == Value(2));
}

// ---- point 19: plans that cannot finish are refused ----

TEST_CASE("a cycle that can never reach FINALSTATE, beside a branch that can, is refused") {
  Fixture f;
  Plan p;
  p.nodes = {Start(), If(1, ValueType::Integer, "0"), N(2, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "1")}),
             N(3, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "1")}), Final(9)};
  // IF true -> FINAL; IF false -> 2 -> 3 -> 2 ... forever.
  p.connections = {C(0, 1), C(1, 9, 2), C(1, 2, 3), C(2, 3), C(3, 2)};
  CHECK(messages(f.interpreter->validate(p)) ==
        std::vector<std::string>{"node 2 (PS_uTaskSleep) cannot reach a FINALSTATE (a loop with no way out)",
                                 "node 3 (PS_uTaskSleep) cannot reach a FINALSTATE (a loop with no way out)"});
}

TEST_CASE("two FINALSTATEs are allowed: either one ends the plan") {
  Fixture f;
  Plan p = if_plan(ValueType::Integer, "0");
  CHECK(f.interpreter->validate(p).empty());
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.result);
  CHECK_FALSE(f.result->error);
  CHECK(f.events.back().node_id == 9);
}

TEST_CASE("a plan built in code with a Parameter and a ReturnValue of one name is refused, as the loader does") {
  Fixture f;
  Plan p = single(N(0, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "var_t")}));
  p.parameters = {P("var_t", ValueType::Double, "1")};
  p.return_values = {P("var_t", ValueType::Double, "")};
  CHECK(messages(f.interpreter->validate(p)) ==
        std::vector<std::string>{"plan variable 'var_t' is declared twice (a Parameter and a ReturnValue)"});
}

// ---- point 18: validation costs grow linearly ----

namespace {

// A WorkTaskSource that counts how often each workTask is asked for.
class CountingSource final : public engine::WorkTaskSource {
 public:
  void add(std::string name, Plan plan) { map_.add(std::move(name), std::move(plan)); }
  proto::Result<std::shared_ptr<const proto::Plan>> find(std::string_view name) const override {
    ++finds;
    return map_.find(name);
  }
  mutable int finds = 0;

 private:
  engine::MapWorkTaskSource map_;
};

// workTask L<level>: four calls of L<level+1>; the deepest level runs one Template.
Plan fan_out(int level, int depth) {
  Plan p;
  p.nodes.push_back(Start());
  if (level == depth) {
    p.nodes.push_back(N(1, "PS_uTaskTemplate"));
    p.nodes.push_back(Final(9));
    p.connections = {C(0, 1), C(1, 9)};
    return p;
  }
  for (int i = 1; i <= 4; ++i) {
    p.nodes.push_back(N(i, "L" + std::to_string(level + 1), "WorkTask"));
    p.connections.push_back(C(i - 1, i));
  }
  p.nodes.push_back(Final(9));
  p.connections.push_back(C(4, 9));
  return p;
}

// CPU seconds of this process: the machine is shared, so wall time says little.
double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

TEST_CASE("each workTask is compiled once, however many nodes call it") {
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  utasks::register_basic_utasks(utasks);
  CountingSource source;
  const int depth = 10;  // 4^10 = 1,048,576 call sites when every call is compiled again
  for (int level = 1; level <= depth; ++level) source.add("L" + std::to_string(level), fan_out(level, depth));
  engine::Interpreter interpreter(loop, robot, utasks, &source);
  const double t0 = cpu_now();
  CHECK(interpreter.validate(fan_out(0, depth)).empty());
  CHECK(source.finds == depth);
  CHECK(cpu_now() - t0 < 1.0);
  // And it runs: 4^10 Templates at zero time.
  std::optional<engine::PlanResult> result;
  auto run = interpreter.start(fan_out(depth - 3, depth), {}, [&](engine::PlanResult r) { result = std::move(r); });
  loop.run_until_idle();
  REQUIRE(result);
  CHECK_FALSE(result->error);
}

TEST_CASE("the depth limit counts the deepest path below a workTask compiled earlier") {
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  utasks::register_basic_utasks(utasks);
  CountingSource source;
  // Deep: D1 -> D2 -> ... -> D5 (5 levels). The plan calls D1 directly, and through S1 -> S2 -> S3.
  for (int level = 1; level <= 5; ++level) {
    Plan p = level == 5 ? single(N(0, "PS_uTaskTemplate")) : single(N(0, "D" + std::to_string(level + 1), "WorkTask"));
    source.add("D" + std::to_string(level), p);
  }
  source.add("S1", single(N(0, "S2", "WorkTask")));
  source.add("S2", single(N(0, "S3", "WorkTask")));
  source.add("S3", single(N(0, "D1", "WorkTask")));
  engine::InterpreterOptions options;
  options.max_worktask_depth = 6;
  engine::Interpreter interpreter(loop, robot, utasks, &source, options);
  Plan p;
  p.nodes = {Start(), N(1, "D1", "WorkTask"), N(2, "S1", "WorkTask"), Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 9)};
  auto errors = interpreter.validate(p);
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].message == "node 1 (D1): workTasks nested deeper than 6");
  CHECK(errors[0].source == "workTask S1 (node 2) > workTask S2 (node 1) > workTask S3 (node 1) > workTask D1 (node 1)");
}

TEST_CASE("a plan of 100,000 nodes with distinct variables validates, starts and runs in linear time") {
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  utasks::register_basic_utasks(utasks);
  engine::Interpreter interpreter(loop, robot, utasks);
  const int nodes = 100000;
  Plan p;
  p.nodes.push_back(Start());
  proto::ValueMap params;
  for (int i = 1; i <= nodes; ++i) {
    const std::string v = "var_" + std::to_string(i);
    p.parameters.push_back(P(v, ValueType::Integer, "0"));
    params[v] = i;
    p.nodes.push_back(N(i, "PS_uTaskSetVariable", "PS", {P("value", ValueType::Integer, v)},
                        {P("result", ValueType::Integer, "var_out_" + std::to_string(i))}));
    p.connections.push_back(C(i - 1, i));
  }
  p.nodes.push_back(Final(nodes + 1));
  p.connections.push_back(C(nodes, nodes + 1));
  double t0 = cpu_now();
  CHECK(interpreter.validate(p).empty());
  const double validate_s = cpu_now() - t0;
  t0 = cpu_now();
  std::optional<engine::PlanResult> result;
  auto run = interpreter.start(p, params, [&](engine::PlanResult r) { result = std::move(r); });
  const double start_s = cpu_now() - t0;
  t0 = cpu_now();
  loop.run_until_idle();
  const double run_s = cpu_now() - t0;
  MESSAGE("CPU: validate " << validate_s << " s, start " << start_s << " s, run " << run_s << " s");
  REQUIRE(result);
  CHECK_FALSE(result->error);
  // Generous bounds for a shared machine; the quadratic code took 14 s, 15 s and 25 s.
  CHECK(validate_s < 3.0);
  CHECK(start_s < 3.0);
  CHECK(run_s < 3.0);
}

// ---- issue 7 point 10: what validate reports is what start() refuses ----

TEST_CASE("start() refuses a negative sleepTime and a mistyped override before anything runs") {
  Plan p = single(N(0, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "var_t")}));
  p.parameters = {P("var_t", ValueType::Double, "1")};
  {
    Fixture f;
    f.start(p, {{"var_t", -3.0}});
    f.loop.run_until_idle();
    REQUIRE(f.result);
    REQUIRE(f.result->error);
    CHECK(f.result->error->message ==
          "node 1 (PS_uTaskSleep): parameter sleepTime: plan variable var_t is '-3', below the least value 0 it takes");
    CHECK(f.events.empty());
  }
  {
    Fixture f;
    p.parameters[0].value = "-1";
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{
              "node 1 (PS_uTaskSleep): parameter sleepTime: plan variable var_t is '-1', below the least value 0 it takes"});
    // An override that fixes it makes the plan run.
    f.start(p, {{"var_t", 0.5}});
    f.loop.run_until_idle();
    REQUIRE(f.result);
    CHECK_FALSE(f.result->error);
    CHECK(f.done_at == doctest::Approx(0.5));
  }
  {
    Fixture f;
    p.parameters[0].value = "1";
    f.start(p, {{"var_t", Value("soon")}});
    f.loop.run_until_idle();
    REQUIRE(f.result);
    REQUIRE(f.result->error);
    CHECK(f.result->error->message == "parameter var_t: 'soon' is not a Double");
    CHECK(f.events.empty());
  }
}

TEST_CASE("every shipped Task passes the engine's checks, and each of its aPlans starts with what the pool passes") {
  const auto library = proto::Library::shipped(ACTIONPOOL_SOURCE_DIR);
  engine::LibraryWorkTaskSource worktasks(library);
  Fixture f;
  utasks::register_hal_utasks(f.utasks);
  engine::Interpreter interpreter(f.loop, f.robot, f.utasks, &worktasks);
  int started = 0;
  for (const auto& file : std::filesystem::directory_iterator(std::filesystem::path(ACTIONPOOL_SOURCE_DIR) / "tasks/tasks")) {
    CAPTURE(file.path().string());
    auto loaded = proto::load_task(file.path());
    REQUIRE(loaded);
    proto::Diagnostics diagnostics;
    proto::resolve(*loaded.value, library, diagnostics);
    REQUIRE_FALSE(diagnostics.has_errors());
    const auto problems = engine::check_task(*loaded.value, {f.utasks, &worktasks});
    CHECK(problems.empty());
    for (const auto& entry : loaded.value->entries) {
      if (!entry.action) continue;
      CAPTURE(entry.filename);
      int nodes = 0;
      std::optional<engine::PlanResult> result;
      auto run = interpreter.start(entry.action->plan, engine::plan_values(*loaded.value, entry),
                                   [&](engine::PlanResult r) { result = std::move(r); },
                                   [&](const engine::NodeEvent&) { ++nodes; });
      f.loop.run_for(0.01);
      // A plan refused at start ends before its first node; one that starts has entered STARTSTATE.
      CHECK(nodes > 0);
      if (result && result->error) CHECK(result->error->message.find("does not validate") == std::string::npos);
      run->abort();
      ++started;
    }
  }
  CHECK(started >= 3);
}
