// The whole aPlan is checked before anything runs (fail fast): every problem names the node.
#include "interpreter_fixture.hpp"

using namespace aptest;

namespace {

std::vector<std::string> messages(const std::vector<proto::Error>& errors) {
  std::vector<std::string> out;
  for (const auto& e : errors) out.push_back(e.message);
  return out;
}

// START -> Sleep(1) -> node 7 -> FINAL
Plan with_node_7(PlanNode n) {
  Plan p;
  n.id = 7;
  p.nodes = {Start(), N(1, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "1")}), std::move(n), Final(9)};
  p.connections = {C(0, 1), C(1, 7), C(7, 9)};
  return p;
}

}  // namespace

TEST_CASE("an unknown uTask fails fast: nothing runs and the error names the node id and name") {
  Fixture f;
  f.start(with_node_7(N(0, "PS_uTaskNoSuch")));
  CHECK(f.done_calls == 0);  // never inside start()
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  REQUIRE(f.result->error);
  CHECK(f.result->error->message ==
        "node 7 (PS_uTaskNoSuch): unknown uTask: no uTask 'NoSuch' is registered for category 'PS' or for any category");
  CHECK(f.result->error->source == "uTask PS_uTaskNoSuch (node 7)");
  CHECK(f.result->error->severity == proto::Severity::Fatal);
  CHECK(f.events.empty());  // the Sleep before it never started
  CHECK(f.done_at == doctest::Approx(0.0));
}

TEST_CASE("a name that is no uTask, workTask or flow-control node is refused") {
  Fixture f;
  auto errors = f.interpreter->validate(with_node_7(N(0, "Sleep", "PS")));
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].message ==
        "node 7 (Sleep): unknown uTask: the name is not <CATEGORY>_uTask<Name>, a workTask (category WorkTask), "
        "STARTSTATE, FINALSTATE or IF");
}

TEST_CASE("every problem is reported at once, and start() summarises them") {
  Fixture f;
  Plan p = with_node_7(N(0, "PS_uTaskNoSuch"));
  p.nodes[1].parameters[0].value = "soon";  // neither a variable nor a Double
  const auto errors = f.interpreter->validate(p);
  CHECK(messages(errors) ==
        std::vector<std::string>{
            "node 1 (PS_uTaskSleep): parameter sleepTime: 'soon' is neither a plan variable nor a Double",
            "node 7 (PS_uTaskNoSuch): unknown uTask: no uTask 'NoSuch' is registered for category 'PS' or for any category"});
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.result);
  REQUIRE(f.result->error);
  CHECK(f.result->error->message.find("the aPlan does not validate: node 1 (PS_uTaskSleep)") == 0);
  CHECK(f.result->error->message.find("; uTask PS_uTaskNoSuch (node 7): node 7 (PS_uTaskNoSuch)") != std::string::npos);
}

TEST_CASE("graph problems: start, exits, dangling connections, unreachable FINALSTATE, duplicate ids") {
  Fixture f;
  const auto sleep = N(1, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "1")});
  SUBCASE("no STARTSTATE") {
    Plan p;
    p.nodes = {sleep, Final(9)};
    p.connections = {C(1, 9)};
    CHECK(messages(f.interpreter->validate(p)) == std::vector<std::string>{"the plan has no STARTSTATE node"});
  }
  SUBCASE("a connection to a node that does not exist") {
    Plan p = single(sleep);
    p.connections.push_back(C(1, 42));
    p.connections.back().line = 17;
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"connection 1 -> 42 names no node 42 at line 17"});
  }
  SUBCASE("an ordinary node with two exits") {
    Plan p = single(sleep);
    p.nodes.push_back(Final(8));
    p.connections.push_back(C(1, 8));
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"node 1 (PS_uTaskSleep) has 2 outgoing connections; only IF may branch"});
  }
  SUBCASE("a node with no exit") {
    Plan p = single(sleep);
    p.connections.pop_back();
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"node 1 (PS_uTaskSleep) has no outgoing connection"});
  }
  SUBCASE("IF without a false exit, and with a FromPos that is neither 2 nor 3") {
    Plan p;
    p.nodes = {Start(), If(1, ValueType::Integer, "1"), Final(9)};
    p.connections = {C(0, 1), C(1, 9, 2), C(1, 9, 4)};
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"node 1 (IF): IF leaves by FromPos 2 (true) or 3 (false), not 4",
                                   "node 1 (IF): IF has no false exit (FromPos 3)"});
  }
  SUBCASE("IF without IFINPUT") {
    Plan p;
    p.nodes = {Start(), N(1, "IF", "FlowControl"), Final(9)};
    p.connections = {C(0, 1), C(1, 9, 2), C(1, 9, 3)};
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"node 1 (IF): IF needs a Parameter IFINPUT (its condition)"});
  }
  SUBCASE("a loop with no way out") {
    Plan p;
    p.nodes = {Start(), sleep, Final(9)};
    p.connections = {C(0, 1), C(1, 1)};
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"no FINALSTATE can be reached from STARTSTATE"});
  }
  SUBCASE("two nodes with one id") {
    Plan p = single(sleep);
    p.nodes.push_back(N(1, "PS_uTaskTemplate"));
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"node id 1 is used by more than one node (PS_uTaskSleep and PS_uTaskTemplate)"});
  }
}

TEST_CASE("parameter problems: unknown names, missing required ones (recoverable), bad literals") {
  Fixture f;
  SUBCASE("a misspelt parameter") {
    auto errors = f.interpreter->validate(single(N(0, "PS_uTaskSleep", "PS", {P("sleeptime", ValueType::Double, "1")})));
    CHECK(messages(errors) == std::vector<std::string>{
                                  "node 1 (PS_uTaskSleep): unknown parameter sleeptime; it takes sleepTime",
                                  "node 1 (PS_uTaskSleep): missing parameter sleepTime (Double)"});
    REQUIRE(errors.size() == 2);
    CHECK(errors[1].severity == proto::Severity::Recoverable);
  }
  SUBCASE("a ReturnValue the uTask does not give") {
    auto errors = f.interpreter->validate(single(N(0, "PS_uTaskTemplate", "PS", {}, {P("retName2", ValueType::Integer, "x")})));
    CHECK(messages(errors) ==
          std::vector<std::string>{"node 1 (PS_uTaskTemplate): unknown ReturnValue retName2; it returns retName1"});
  }
  SUBCASE("a literal that is not of the type the uTask takes") {
    auto errors =
        f.interpreter->validate(single(N(0, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::String, "five")})));
    CHECK(messages(errors) == std::vector<std::string>{
                                  "node 1 (PS_uTaskSleep): parameter sleepTime: 'five' (String) cannot be read as the "
                                  "Double it needs"});
  }
  SUBCASE("a plan Parameter whose value is not of its type") {
    Plan p = single(N(0, "PS_uTaskTemplate"));
    p.parameters = {P("var_n", ValueType::Integer, "1.5.3")};
    CHECK(messages(f.interpreter->validate(p)) ==
          std::vector<std::string>{"aPlan Parameter var_n: '1.5.3' is not an Integer"});
  }
  SUBCASE("names the caller will pass count as variables") {
    Plan p = single(N(0, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "var_wait")}));
    CHECK(f.interpreter->validate(p).size() == 1);
    CHECK(f.interpreter->validate(p, {"var_wait"}).empty());
  }
}

TEST_CASE("the shipped basic uTasks resolve under any category") {
  Fixture f;
  for (const char* name : {"PS_uTaskSleep", "base_uTaskSleep", "ptu_uTaskTemplate", "PS_uTaskSetVariable",
                           "PS_uTaskCompare", "PS_uTaskCounter"}) {
    CAPTURE(name);
    CHECK(f.utasks.info(name) != nullptr);
  }
}
