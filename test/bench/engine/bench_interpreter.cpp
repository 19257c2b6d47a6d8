// aPlan interpreter benchmark: cost per zero-time node transition, per uTask run through its
// hooks and timers, and per start() (validation + compilation) as the plan grows. Prints
//   interpreter_zero_time transitions=<n> ns_per_transition=<x>
//   interpreter_utask utasks=<n> us_per_utask=<x>
//   interpreter_start nodes=<n> us_per_start=<x>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "actionpool/engine/interpreter.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "test_robot.hpp"

using namespace actionpool;
using proto::ValueType;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

proto::Parameter P(std::string name, ValueType type, std::string value) {
  proto::Parameter p;
  p.name = std::move(name);
  p.type = type;
  p.value = std::move(value);
  return p;
}
proto::PlanNode N(int id, std::string name, std::vector<proto::Parameter> params = {},
                  std::vector<proto::Parameter> returns = {}) {
  proto::PlanNode n;
  n.id = id;
  n.name = std::move(name);
  n.category = n.name.find("_uTask") != std::string::npos ? "PS" : "FlowControl";
  n.parameters = std::move(params);
  n.return_values = std::move(returns);
  return n;
}
proto::Connection C(int from, int to, int pos = 3) {
  proto::Connection c;
  c.from = from;
  c.to = to;
  c.from_pos = pos;
  return c;
}

// body(node 1) -> Counter(var_i) -> Compare(var_i >= var_n) -> IF, false exit back to the body.
proto::Plan loop_plan(proto::PlanNode body) {
  proto::Plan p;
  p.parameters = {P("var_i", ValueType::Integer, "0"), P("var_n", ValueType::Integer, "1")};
  body.id = 1;
  p.nodes = {N(0, "STARTSTATE"), body,
             N(2, "PS_uTaskCounter", {P("value", ValueType::Integer, "var_i")}, {P("result", ValueType::Integer, "var_i")}),
             N(3, "PS_uTaskCompare",
               {P("a", ValueType::Integer, "var_i"), P("op", ValueType::String, "ge"), P("b", ValueType::Integer, "var_n")},
               {P("result", ValueType::Integer, "var_done")}),
             N(4, "IF", {P("IFINPUT", ValueType::Integer, "var_done")}), N(5, "FINALSTATE")};
  p.connections = {C(0, 1), C(1, 2), C(2, 3), C(3, 4), C(4, 5, 2), C(4, 1, 3)};
  return p;
}

struct Env {
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  Env() { utasks::register_basic_utasks(utasks); }
};

double run_to_end(Env& env, engine::Interpreter& interpreter, const proto::Plan& plan, const proto::ValueMap& params) {
  std::optional<engine::PlanResult> result;
  const auto t0 = std::chrono::steady_clock::now();
  auto run = interpreter.start(plan, params, [&](engine::PlanResult r) { result = std::move(r); });
  env.loop.run_until_idle();
  const double dt = seconds_since(t0);
  if (!result || result->error) std::fprintf(stderr, "plan did not finish cleanly\n");
  return dt;
}

}  // namespace

int main() {
  {
    const int turns = 200000;
    Env env;
    engine::Interpreter interpreter(env.loop, env.robot, env.utasks);
    auto plan = loop_plan(N(1, "PS_uTaskSetVariable", {P("value", ValueType::Integer, "var_i")},
                            {P("result", ValueType::Integer, "var_copy")}));
    const double dt = run_to_end(env, interpreter, plan, {{"var_n", turns}});
    const double transitions = 4.0 * turns + 2;
    std::printf("interpreter_zero_time transitions=%.0f ns_per_transition=%.1f\n", transitions, dt / transitions * 1e9);
  }
  {
    const int turns = 100000;
    Env env;
    engine::Interpreter interpreter(env.loop, env.robot, env.utasks);
    auto plan = loop_plan(N(1, "PS_uTaskSleep", {P("sleepTime", ValueType::Double, "0.01")}));
    const double dt = run_to_end(env, interpreter, plan, {{"var_n", turns}});
    std::printf("interpreter_utask utasks=%d us_per_utask=%.2f\n", turns, dt / turns * 1e6);
  }
  for (int nodes : {10, 100, 1000}) {
    Env env;
    engine::Interpreter interpreter(env.loop, env.robot, env.utasks);
    proto::Plan plan;
    plan.parameters = {P("var_x", ValueType::Integer, "1")};
    plan.nodes.push_back(N(0, "STARTSTATE"));
    for (int i = 1; i <= nodes; ++i) {
      plan.nodes.push_back(N(i, "PS_uTaskSetVariable", {P("value", ValueType::Integer, "var_x")},
                             {P("result", ValueType::Integer, "var_x")}));
      plan.connections.push_back(C(i - 1, i));
    }
    plan.nodes.push_back(N(nodes + 1, "FINALSTATE"));
    plan.connections.push_back(C(nodes, nodes + 1));
    const int reps = 20000 / nodes + 5;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) {
      auto run = interpreter.start(plan, {}, [](engine::PlanResult) {});
      run->abort();  // measure start() alone: validation and compilation
    }
    std::printf("interpreter_start nodes=%d us_per_start=%.1f\n", nodes, seconds_since(t0) / reps * 1e6);
  }
  return 0;
}
