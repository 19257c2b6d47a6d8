// aPlan interpreter benchmark: cost per zero-time node transition, per uTask run through its
// hooks and timers, and per start() (validation + compilation) as the plan grows. Prints
//   interpreter_zero_time transitions=<n> ns_per_transition=<x>
//   interpreter_utask utasks=<n> us_per_utask=<x>
//   interpreter_start nodes=<n> us_per_start=<x>
//   interpreter_large nodes=<n> variables=<n> validate_s=<x> start_s=<x> run_s=<x> (CPU seconds; wall_*)
//   interpreter_params params=<n> start_s=<x>
//   interpreter_worktask_fanout depth=<d> call_sites=<n> validate_s=<x>
// Issue 12 point 18: a 100,000-node plan validates and starts within a second.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <optional>
#include <string>

#include "actionpool/engine/interpreter.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "test_robot.hpp"

using namespace actionpool;
using proto::ValueType;

namespace {

double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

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
  {
    // 100,000 nodes, each reading its own variable and writing another: validate, start, run.
    const int nodes = 100000;
    Env env;
    engine::Interpreter interpreter(env.loop, env.robot, env.utasks);
    proto::Plan plan;
    proto::ValueMap params;
    plan.nodes.push_back(N(0, "STARTSTATE"));
    for (int i = 1; i <= nodes; ++i) {
      const std::string v = "var_" + std::to_string(i);
      plan.parameters.push_back(P(v, ValueType::Integer, "0"));
      params[v] = i;
      plan.nodes.push_back(N(i, "PS_uTaskSetVariable", {P("value", ValueType::Integer, v)},
                             {P("result", ValueType::Integer, "var_out_" + std::to_string(i))}));
      plan.connections.push_back(C(i - 1, i));
    }
    plan.nodes.push_back(N(nodes + 1, "FINALSTATE"));
    plan.connections.push_back(C(nodes, nodes + 1));
    double c0 = cpu_now();
    auto w0 = std::chrono::steady_clock::now();
    const auto errors = interpreter.validate(plan);
    const double validate_s = cpu_now() - c0, wall_validate_s = seconds_since(w0);
    if (!errors.empty()) std::fprintf(stderr, "large plan does not validate: %s\n", errors.front().message.c_str());
    std::optional<engine::PlanResult> result;
    c0 = cpu_now();
    w0 = std::chrono::steady_clock::now();
    auto run = interpreter.start(plan, params, [&](engine::PlanResult r) { result = std::move(r); });
    const double start_s = cpu_now() - c0, wall_start_s = seconds_since(w0);
    c0 = cpu_now();
    w0 = std::chrono::steady_clock::now();
    env.loop.run_until_idle();
    const double run_s = cpu_now() - c0, wall_run_s = seconds_since(w0);
    if (!result || result->error) std::fprintf(stderr, "large plan did not finish cleanly\n");
    std::printf("interpreter_large nodes=%d variables=%d validate_s=%.3f start_s=%.3f run_s=%.3f wall_validate_s=%.3f "
                "wall_start_s=%.3f wall_run_s=%.3f\n",
                nodes, 2 * nodes, validate_s, start_s, run_s, wall_validate_s, wall_start_s, wall_run_s);
  }
  {
    // 100,000 Parameters passed to start() of a one-node plan.
    const int count = 100000;
    Env env;
    engine::Interpreter interpreter(env.loop, env.robot, env.utasks);
    proto::Plan plan;
    proto::ValueMap params;
    for (int i = 0; i < count; ++i) {
      const std::string v = "var_" + std::to_string(i);
      plan.parameters.push_back(P(v, ValueType::Integer, "0"));
      params[v] = i;
    }
    plan.nodes = {N(0, "STARTSTATE"), N(1, "FINALSTATE")};
    plan.connections = {C(0, 1)};
    const double c0 = cpu_now();
    auto run = interpreter.start(plan, params, [](engine::PlanResult) {});
    std::printf("interpreter_params params=%d start_s=%.3f\n", count, cpu_now() - c0);
    run->abort();
  }
  {
    // workTask L<k> calls L<k+1> four times; 4^10 call sites, 10 distinct workTasks.
    const int depth = 10;
    Env env;
    engine::MapWorkTaskSource worktasks;
    auto level = [&](int k) {
      proto::Plan p;
      p.nodes.push_back(N(0, "STARTSTATE"));
      if (k == depth) {
        p.nodes.push_back(N(1, "PS_uTaskTemplate"));
        p.connections.push_back(C(0, 1));
        p.nodes.push_back(N(9, "FINALSTATE"));
        p.connections.push_back(C(1, 9));
        return p;
      }
      for (int i = 1; i <= 4; ++i) {
        auto n = N(i, "L" + std::to_string(k + 1));
        n.category = "WorkTask";
        p.nodes.push_back(n);
        p.connections.push_back(C(i - 1, i));
      }
      p.nodes.push_back(N(9, "FINALSTATE"));
      p.connections.push_back(C(4, 9));
      return p;
    };
    for (int k = 1; k <= depth; ++k) worktasks.add("L" + std::to_string(k), level(k));
    engine::Interpreter interpreter(env.loop, env.robot, env.utasks, &worktasks);
    const auto top = level(0);
    const double c0 = cpu_now();
    const auto errors = interpreter.validate(top);
    if (!errors.empty()) std::fprintf(stderr, "fan-out plan does not validate: %s\n", errors.front().message.c_str());
    double sites = 0, per = 1;
    for (int k = 0; k < depth; ++k) sites += (per *= 4);
    std::printf("interpreter_worktask_fanout depth=%d call_sites=%.0f validate_s=%.3f\n", depth, sites, cpu_now() - c0);
  }
  return 0;
}
