// The aPlan interpreter: the thesis' Appendix B plan, IF exits, loops, typed variable passing
// and return values.
#include "interpreter_fixture.hpp"

#include <filesystem>

#include "actionpool/proto/xml.hpp"

using namespace aptest;

namespace {

// The aPlan of the thesis' Appendix B Action, as shipped in tasks/actions/Template.xml.
Plan appendix_b() {
  auto loaded = proto::load_action(std::filesystem::path(ACTIONPOOL_SOURCE_DIR) / "tasks/actions/Template.xml");
  INFO(loaded.diagnostics.str());
  REQUIRE(loaded);
  return loaded.value->plan;
}

PlanNode& node(Plan& p, int id) {
  for (auto& n : p.nodes)
    if (n.id == id) return n;
  FAIL("no node " << id);
  throw 0;
}

// Appendix B with a counted loop: Sleep -> Counter(var_i + 1) -> Compare(var_i >= var_Name2) ->
// IF, whose false exit goes back to Sleep; Template now reads var_Name2 instead of the literal 12.
Plan counted_loop() {
  Plan p = appendix_b();
  node(p, 1).parameters[1].value = "var_Name2";
  p.return_values.push_back(P("var_i", ValueType::Integer, "0"));  // a plan variable, returned
  p.nodes.push_back(N(6, "PS_uTaskCounter", "PS", {P("value", ValueType::Integer, "var_i")},
                      {P("result", ValueType::Integer, "var_i")}));
  p.nodes.push_back(N(7, "PS_uTaskCompare", "PS",
                      {P("a", ValueType::Integer, "var_i"), P("op", ValueType::String, "ge"),
                       P("b", ValueType::Integer, "var_Name2")},
                      {P("result", ValueType::Integer, "var_done")}));
  node(p, 4).parameters[0].value = "var_done";
  p.connections = {C(0, 1), C(1, 2), C(2, 6), C(6, 7), C(7, 4), C(4, 5, 2), C(4, 2, 3)};
  return p;
}

}  // namespace

TEST_CASE("the Appendix B aPlan runs end to end: Template, one Sleep, IF true, FINALSTATE") {
  Fixture f;
  f.start(appendix_b());
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK_FALSE(f.result->error);
  CHECK(f.done_at == doctest::Approx(5.0));
  CHECK(f.order() == std::vector<std::string>{"STARTSTATE", "PS_uTaskTemplate", "PS_uTaskSleep", "IF", "FINALSTATE"});
  // RETURNVALUE0 is declared Unknown with no value and nothing writes it.
  CHECK(f.ret("RETURNVALUE0").is_unknown());
  CHECK(f.loop.pending() == 0);
}

TEST_CASE("Appendix B: Template's literal varName2 = 12 overwrites var_Name2, so an override of 0 still ends") {
  Fixture f;
  f.start(appendix_b(), {{"var_Name2", 0}});
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK(f.entered("PS_uTaskSleep") == 1);
  CHECK(f.done_at == doctest::Approx(5.0));
}

TEST_CASE("Appendix B: when var_Name2 is 0 the IF false exit loops Sleep -> IF until aborted") {
  Fixture f;
  Plan p = appendix_b();
  node(p, 1).parameters[1].value = "var_Name2";  // Template passes the plan variable through
  f.start(p, {{"var_Name2", 0}});
  f.loop.run_until(52.5);
  CHECK(f.done_calls == 0);
  CHECK(f.entered("PS_uTaskSleep") == 11);  // entered at t = 0, 5, ..., 50
  CHECK(f.entered("IF") == 10);
  f.run->abort();
  CHECK(f.loop.run_until_idle());
  CHECK(f.done_calls == 0);
  CHECK(f.loop.pending() == 0);

  // The same plan with a non-zero var_Name2 leaves by the true exit after one Sleep.
  Fixture g;
  g.start(p, {{"var_Name2", 3}});
  g.loop.run_until_idle();
  CHECK(g.entered("PS_uTaskSleep") == 1);
  CHECK(g.done_at == doctest::Approx(5.0));
}

TEST_CASE("a counted loop runs its body var_Name2 times and returns the count") {
  for (int n : {1, 3, 7}) {
    CAPTURE(n);
    Fixture f;
    f.start(counted_loop(), {{"var_Name2", n}});
    f.loop.run_until_idle();
    REQUIRE(f.done_calls == 1);
    CHECK_FALSE(f.result->error);
    CHECK(f.entered("PS_uTaskSleep") == n);
    CHECK(f.entered("IF") == n);
    CHECK(f.done_at == doctest::Approx(5.0 * n));
    CHECK(f.ret("var_i") == Value(n));
  }
}

TEST_CASE("IF leaves by FromPos 2 when IFINPUT is truthy and by 3 otherwise") {
  struct Case {
    ValueType type;
    const char* input;
    const char* branch;
  };
  const Case cases[] = {{ValueType::Integer, "1", "T"},        {ValueType::Integer, "0", "F"},
                        {ValueType::Integer, "-4", "T"},       {ValueType::Double, "0.0", "F"},
                        {ValueType::Double, "0.25", "T"},      {ValueType::String, "false", "F"},
                        {ValueType::String, "yes", "T"},       {ValueType::String, "", "F"},
                        {ValueType::Integer, "var_flag", "T"}, {ValueType::String, "var_word", "F"}};
  for (const auto& c : cases) {
    CAPTURE(c.input);
    Fixture f;
    Plan p;
    p.parameters = {P("var_flag", ValueType::Integer, "2"), P("var_word", ValueType::String, "0")};
    p.return_values = {P("var_branch", ValueType::String, "")};
    p.nodes = {Start(), If(1, c.type, c.input),
               N(2, "PS_uTaskSetVariable", "PS", {P("value", ValueType::String, "T")},
                 {P("result", ValueType::String, "var_branch")}),
               N(3, "PS_uTaskSetVariable", "PS", {P("value", ValueType::String, "F")},
                 {P("result", ValueType::String, "var_branch")}),
               Final(9)};
    p.connections = {C(0, 1), C(1, 2, 2), C(1, 3, 3), C(2, 9), C(3, 9)};
    f.start(p);
    f.loop.run_until_idle();
    CHECK(f.ret("var_branch") == Value(c.branch));
  }
}

TEST_CASE("parameters read plan variables by name, else are literals of their declared type") {
  Fixture f;
  Plan p = single(N(0, "PS_uTaskProbe", "PS",
                    {P("echo", ValueType::Integer, "var_text"),         // String "42" read as Integer
                     P("duration", ValueType::Integer, "var_half")}));  // Integer 2 -> the uTask's Double
  p.parameters = {P("var_text", ValueType::String, "42"), P("var_half", ValueType::Integer, "2")};
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK_FALSE(f.result->error);
  CHECK(f.probe->inputs.at("echo") == Value(42));
  CHECK(f.probe->inputs.at("echo").type() == ValueType::Integer);
  CHECK(f.probe->inputs.at("duration").type() == ValueType::Double);  // converted to what Probe declares
  CHECK(f.done_at == doctest::Approx(2.0));
  CHECK(f.probe->resource == "PS");

  // A String parameter whose text is not a variable is a literal ...
  Fixture g;
  g.start(single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::String, "nothing")})));
  g.loop.run_until_idle();
  CHECK(g.probe->inputs.at("echo") == Value("nothing"));
  // ... unless it looks like one (var_<Name>): then it is a misspelt variable, refused before it runs.
  Fixture h;
  h.start(single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::String, "var_nothing")})));
  h.loop.run_until_idle();
  REQUIRE(h.result);
  CHECK(h.result->error);
  CHECK(h.probe->starts == 0);
}

TEST_CASE("start() overrides are converted to the Parameter's declared type; a bad one is a recoverable error") {
  Plan p = single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::Unknown, "var_n")}));
  p.parameters = {P("var_n", ValueType::Integer, "1")};
  {
    Fixture f;
    f.start(p, {{"var_n", "7"}});
    f.loop.run_until_idle();
    CHECK(f.probe->inputs.at("echo") == Value(7));
  }
  {
    Fixture f;
    f.start(p, {{"var_n", "seven"}});
    f.loop.run_until_idle();
    REQUIRE(f.done_calls == 1);
    REQUIRE(f.result->error);
    CHECK(f.result->error->severity == proto::Severity::Recoverable);
    CHECK(f.result->error->message == "parameter var_n: 'seven' is not an Integer");
    CHECK(f.probe->starts == 0);
  }
  {
    // Names the plan does not declare (Task parameters, targets) become variables as given.
    Fixture f;
    f.start(single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::Unknown, "TargetObject")})),
            {{"TargetObject", 17}});
    f.loop.run_until_idle();
    CHECK(f.probe->inputs.at("echo") == Value(17));
  }
}

TEST_CASE("a variable that cannot be read as the parameter's type ends the plan naming node, parameter and variable") {
  Fixture f;
  Plan p = single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::Integer, "var_s")}));
  p.parameters = {P("var_s", ValueType::String, "abc")};
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.result);
  REQUIRE(f.result->error);
  CHECK(f.result->error->message == "node 1 (PS_uTaskProbe) parameter echo: plan variable var_s holds 'abc', not an Integer");
  CHECK(f.result->error->source == "uTask PS_uTaskProbe (node 1)");
  CHECK(f.probe->starts == 0);
}

TEST_CASE("ReturnValues write plan variables that later nodes read, and reach PlanResult typed") {
  Fixture f;
  Plan p;
  p.parameters = {P("var_in", ValueType::Double, "2.5")};
  p.return_values = {P("var_out", ValueType::String, ""), P("var_copy", ValueType::Double, ""),
                     P("var_default", ValueType::Integer, "5")};
  p.nodes = {Start(),
             // echo Double 2.5 -> out -> the undeclared variable var_tmp
             N(1, "PS_uTaskProbe", "PS", {P("echo", ValueType::Double, "var_in")}, {P("out", ValueType::Double, "var_tmp")}),
             // var_tmp read back and stored into the String return var_out, and the Double var_copy
             N(2, "PS_uTaskSetVariable", "PS", {P("value", ValueType::Unknown, "var_tmp")},
               {P("result", ValueType::Unknown, "var_out")}),
             N(3, "PS_uTaskCounter", "PS", {P("value", ValueType::Integer, "3"), P("step", ValueType::Integer, "4")},
               {P("result", ValueType::Integer, "var_copy")}),
             Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 3), C(3, 9)};
  f.start(p);
  f.loop.run_until_idle();
  CHECK(f.ret("var_out") == Value("2.5"));
  CHECK(f.ret("var_copy") == Value(7.0));
  CHECK(f.ret("var_default") == Value(5));  // never written: its declared value
  CHECK(f.result->returns.count("var_tmp") == 0);  // only the plan's ReturnValues are returned
}

TEST_CASE("a uTask output that does not fit the ReturnValue's type ends the plan with an error") {
  Fixture f;
  f.start(single(N(0, "PS_uTaskProbe", "PS", {P("echo", ValueType::String, "not a number")},
                   {P("out", ValueType::Integer, "var_x")})));
  f.loop.run_until_idle();
  REQUIRE(f.result);
  REQUIRE(f.result->error);
  CHECK(f.result->error->message == "node 1 (PS_uTaskProbe) ReturnValue out: 'not a number' is not an Integer");
  CHECK(f.result->error->source == "uTask PS_uTaskProbe (node 1)");
}

TEST_CASE("Sleep takes its Float sleepTime from a String literal too (converted to the uTask's type)") {
  Fixture f;
  f.start(single(N(0, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::String, "1.75")})));
  f.loop.run_until_idle();
  CHECK(f.done_at == doctest::Approx(1.75));
}

TEST_CASE("a uTask that completes through ctx.wake() is stepped on the next turn, not at its requested time") {
  Fixture f;
  f.start(single(N(0, "PS_uTaskProbe", "PS", {P("duration", ValueType::Double, "1.5"), P("async", ValueType::Integer, "1")})));
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK(f.done_at == doctest::Approx(1.5));
  CHECK(f.probe->step_times == std::vector<double>{1.5});
}

TEST_CASE("node events name the path and the robot time of entry") {
  Fixture f;
  f.start(appendix_b());
  f.loop.run_until_idle();
  REQUIRE(f.events.size() == 5);
  CHECK(f.events[2].path == "uTask PS_uTaskSleep (node 2)");
  CHECK(f.events[2].depth == 0);
  CHECK(f.events[3].node_id == 4);
  CHECK(f.events[3].time == doctest::Approx(5.0));
}

TEST_CASE("the interpreter runs on a RealLoop too (scaled wall clock, done on the loop thread)") {
  hal::RealLoop loop(1000.0);  // 5 s of robot time in about 5 ms
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  utasks::register_basic_utasks(utasks);
  engine::Interpreter interpreter(loop, robot, utasks);
  std::optional<engine::PlanResult> result;
  double started = 0, ended = 0;
  std::unique_ptr<engine::PlanRun> run;
  loop.post([&] {
    started = loop.now();
    run = interpreter.start(appendix_b(), {}, [&](engine::PlanResult r) {
      ended = loop.now();
      result = std::move(r);
      loop.stop();
    });
  });
  loop.call_at(1000.0, [&] { loop.stop(); });  // a broken run fails the test instead of hanging it
  loop.run();
  REQUIRE(result);
  CHECK_FALSE(result->error);
  CHECK(ended - started >= 5.0);
}
