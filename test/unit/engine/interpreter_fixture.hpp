#pragma once
// Shared by the test_interpreter_*.cpp files: plan building helpers, a Probe uTask that records
// every hook call, and a fixture that runs plans on a VirtualLoop.
#include <doctest/doctest.h>

#include <memory>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/engine/interpreter.hpp"
#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/utask.hpp"
#include "actionpool/proto/model.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "test_robot.hpp"

namespace doctest {
template <>
struct StringMaker<std::vector<std::string>> {
  static String convert(const std::vector<std::string>& v) {
    std::string out = "{";
    for (const auto& s : v) out += (out.size() > 1 ? ", \"" : "\"") + s + "\"";
    return (out + "}").c_str();
  }
};
}  // namespace doctest

namespace aptest {

using namespace actionpool;
using proto::Parameter;
using proto::Plan;
using proto::PlanNode;
using proto::Value;
using proto::ValueType;

inline Parameter P(std::string name, ValueType type, std::string value) {
  Parameter p;
  p.name = std::move(name);
  p.type = type;
  p.value = std::move(value);
  return p;
}

inline PlanNode N(int id, std::string name, std::string category = "PS", std::vector<Parameter> params = {},
                  std::vector<Parameter> returns = {}) {
  PlanNode n;
  n.id = id;
  n.name = std::move(name);
  n.category = std::move(category);
  n.parameters = std::move(params);
  n.return_values = std::move(returns);
  return n;
}
inline PlanNode Start(int id = 0) { return N(id, "STARTSTATE", "FlowControl"); }
inline PlanNode Final(int id) { return N(id, "FINALSTATE", "FlowControl"); }
inline PlanNode If(int id, ValueType type, std::string input) {
  return N(id, "IF", "FlowControl", {P("IFINPUT", type, std::move(input))});
}

inline proto::Connection C(int from, int to, int from_pos = 3) {
  proto::Connection c;
  c.from = from;
  c.from_pos = from_pos;
  c.to = to;
  return c;
}

// What a Probe saw; shared between the test and the uTask instances it creates.
struct ProbeLog {
  int created = 0, starts = 0, steps = 0, pauses = 0, resumes = 0, aborts = 0;
  proto::ValueMap inputs;  // of the latest start
  std::string resource;
  std::vector<double> step_times;
};

// PS_uTaskProbe: runs `duration` seconds (0: done in start), returns out = echo, fails with
// `fail` (severity `severity`: "fatal"/"recoverable") or throws `throw`. With async=1 it asks to
// be stepped only far in the future and finishes through ctx.wake() from a loop timer instead.
class Probe final : public hal::UTask {
 public:
  explicit Probe(std::shared_ptr<ProbeLog> log) : log_(std::move(log)) { ++log_->created; }
  ~Probe() override {
    if (loop_) loop_->cancel(timer_);
  }
  hal::Step start(hal::UTaskContext& ctx) override {
    ++log_->starts;
    log_->inputs = ctx.inputs;
    log_->resource = ctx.resource;
    if (auto it = ctx.inputs.find("throw"); it != ctx.inputs.end()) throw std::runtime_error(it->second.as_string());
    if (auto it = ctx.inputs.find("fail"); it != ctx.inputs.end()) {
      auto sev = ctx.inputs.count("severity") && ctx.inputs.at("severity").as_string() == "recoverable"
                     ? proto::Severity::Recoverable
                     : proto::Severity::Fatal;
      return hal::Step::fail(it->second.as_string(), sev);
    }
    if (auto it = ctx.inputs.find("echo"); it != ctx.inputs.end()) ctx.outputs["out"] = it->second;
    const double duration = ctx.inputs.count("duration") ? *ctx.inputs.at("duration").as_double() : 0.0;
    end_ = ctx.loop.now() + duration;
    if (ctx.inputs.count("async") && ctx.inputs.at("async").truthy()) {
      async_ = true;
      loop_ = &ctx.loop;
      timer_ = ctx.loop.call_at(end_, [this, &ctx] {
        finished_ = true;
        ctx.wake();
      });
      return hal::Step::running(ctx.loop.now() + 1000);
    }
    if (duration <= 0) return hal::Step::done();
    return hal::Step::running(end_);
  }
  hal::Step step(hal::UTaskContext& ctx) override {
    ++log_->steps;
    log_->step_times.push_back(ctx.loop.now());
    if (async_) return finished_ ? hal::Step::done() : hal::Step::running(ctx.loop.now() + 1000);
    return ctx.loop.now() >= end_ ? hal::Step::done() : hal::Step::running(end_);
  }
  void pause(hal::UTaskContext&) override { ++log_->pauses; }
  void resume(hal::UTaskContext&) override { ++log_->resumes; }
  void abort(hal::UTaskContext&) override { ++log_->aborts; }

 private:
  std::shared_ptr<ProbeLog> log_;
  double end_ = 0;
  bool async_ = false, finished_ = false;
  hal::EventLoop* loop_ = nullptr;
  hal::EventLoop::TimerId timer_ = 0;
};

struct Fixture {
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry utasks;
  engine::MapWorkTaskSource worktasks;
  std::shared_ptr<ProbeLog> probe = std::make_shared<ProbeLog>();
  std::vector<engine::NodeEvent> events;
  std::function<void(const engine::NodeEvent&)> on_node;  // a test's reaction to a node entry
  std::optional<engine::PlanResult> result;
  int done_calls = 0;
  double done_at = -1;
  std::unique_ptr<engine::PlanRun> run;
  std::unique_ptr<engine::Interpreter> interpreter;

  explicit Fixture(engine::InterpreterOptions options = {}) {
    utasks::register_basic_utasks(utasks);
    auto log = probe;
    utasks.add({"Probe",
                "",
                "test probe",
                {{"duration", ValueType::Double, false, ""},
                 {"echo", ValueType::Unknown, false, ""},
                 {"fail", ValueType::String, false, ""},
                 {"severity", ValueType::String, false, ""},
                 {"throw", ValueType::String, false, ""},
                 {"async", ValueType::Integer, false, ""}},
                {{"out", ValueType::Unknown, false, ""}}},
               [log] { return std::make_unique<Probe>(log); });
    options.observer = [this](const engine::NodeEvent& e) {
      events.push_back(e);
      if (on_node) on_node(e);
    };
    interpreter = std::make_unique<engine::Interpreter>(loop, robot, utasks, &worktasks, options);
  }

  engine::PlanRun& start(const Plan& plan, proto::ValueMap params = {}) {
    run = interpreter->start(plan, params, [this](engine::PlanResult r) {
      ++done_calls;
      done_at = loop.now();
      result = std::move(r);
    });
    return *run;
  }

  int entered(const std::string& name) const {
    int n = 0;
    for (const auto& e : events) n += e.node_name == name;
    return n;
  }
  std::vector<std::string> order() const {
    std::vector<std::string> out;
    for (const auto& e : events) out.push_back(e.node_name);
    return out;
  }
  const Value& ret(const std::string& name) const {
    REQUIRE(result);
    REQUIRE_FALSE(result->error);
    auto it = result->returns.find(name);
    REQUIRE(it != result->returns.end());
    return it->second;
  }
};

// START(0) -> node(1) -> FINAL(9)
inline Plan single(PlanNode node) {
  Plan p;
  node.id = 1;
  p.nodes = {Start(), std::move(node), Final(9)};
  p.connections = {C(0, 1), C(1, 9)};
  return p;
}

}  // namespace aptest
