#include "actionpool/engine/interpreter.hpp"

#include <algorithm>
#include <exception>
#include <optional>
#include <set>
#include <utility>

#include "plan_graph.hpp"

namespace actionpool::engine {

namespace {

using detail::CompiledNode;
using detail::CompiledPlan;
using proto::Severity;
using proto::Value;
using Kind = CompiledNode::Kind;

// One level of the running plan: the Action's aPlan, or a workTask it (transitively) runs.
struct Frame {
  std::shared_ptr<const CompiledPlan> plan;
  proto::ValueMap vars;
  int node = -1;  // the current node; for every frame but the innermost, the workTask node
};

// The uTask of the innermost frame's current node, between its start and its Done/Failed.
struct ActiveUTask {
  std::unique_ptr<hal::UTask> task;
  std::unique_ptr<hal::UTaskContext> ctx;
  std::uint64_t serial = 0;     // tells a stale wake() from a live one
  bool pause_hooked = false;    // its pause hook was called and resume has not been
};

std::string describe(const Value& v) { return v.is_unknown() ? "no value" : "'" + v.as_string() + "'"; }
using detail::a_type;
using detail::type_name;

// The state machine of one run. Owned by the PlanRun handle; loop callbacks hold it only weakly
// (and strongly while they run), so destroying the handle from inside done is safe.
class Execution final : public std::enable_shared_from_this<Execution> {
 public:
  Execution(hal::EventLoop& loop, hal::Robot& robot, const hal::UTaskRegistry& utasks, const InterpreterOptions& options,
            NodeObserver observer, std::function<void(PlanResult)> done)
      : loop_(loop),
        robot_(robot),
        utasks_(utasks),
        max_transitions_(std::max(1, options.max_transitions_per_turn)),
        yield_delay_(std::max(0.0, options.yield_delay)),
        observer_(std::move(observer)),
        done_(std::move(done)) {}

  void begin(std::shared_ptr<const CompiledPlan> plan, const proto::ValueMap& params) {
    Frame top;
    top.plan = std::move(plan);
    top.node = top.plan->start;
    for (const auto& v : top.plan->variables) top.vars[v.name] = v.initial;
    for (const auto& [name, value] : params) {
      const auto* decl = top.plan->variable(name);
      const auto type = decl ? decl->type : proto::ValueType::Unknown;
      auto v = detail::convert(value, type);
      if (!v) {
        end_later({proto::Error{"parameter " + name + ": " + describe(value) + " is not " + a_type(type),
                                Severity::Recoverable, "aPlan"},
                   {}});
        return;
      }
      top.vars[name] = *v;
    }
    frames_.push_back(std::move(top));
    continue_at(loop_.now());
  }

  // Ends the run with this result on a later loop turn (never inside start/pause/resume).
  void end_later(PlanResult result) {
    cancel_timers();
    state_ = State::Ending;
    pending_ = std::move(result);
    continuation_ = loop_.post([w = weak_from_this()] {
      if (auto self = w.lock()) {
        self->continuation_.reset();
        if (self->state_ == State::Ending) self->finish(std::move(*self->pending_));
      }
    });
  }

  void pause() {
    if (state_ != State::Running) return;
    state_ = State::Paused;
    cancel(continuation_);
    if (!utask_) return;
    cancel(utask_timer_);
    if (in_call_) return;  // hooked when the current hook returns (settle_after_call)
    hook_pause();
  }

  void resume() {
    if (state_ != State::Paused) return;
    state_ = State::Running;
    if (!utask_) {
      continue_at(loop_.now());
      return;
    }
    if (utask_->pause_hooked) {
      utask_->pause_hooked = false;
      const bool threw = guarded([&] { utask_->task->resume(*utask_->ctx); });
      if (threw) return;
      if (state_ != State::Running) return;
    }
    // The uTask is stepped at once: its step tells where it is after the pause.
    arm_utask_timer(loop_.now());
  }

  void abort() {
    if (state_ == State::Ended) return;
    cancel_timers();
    state_ = State::Ended;
    done_ = nullptr;
    pending_.reset();
    if (utask_ && !in_call_) interrupt_utask();
    if (!in_call_) frames_.clear();
  }

 private:
  enum class State { Running, Paused, Ending, Ended };

  hal::EventLoop& loop_;
  hal::Robot& robot_;
  const hal::UTaskRegistry& utasks_;
  const int max_transitions_;
  const double yield_delay_;
  NodeObserver observer_;
  std::function<void(PlanResult)> done_;

  State state_ = State::Running;
  std::vector<Frame> frames_;
  std::optional<ActiveUTask> utask_;
  std::uint64_t next_serial_ = 1;
  bool announced_ = false;  // the observer has been told about the current node
  bool in_call_ = false;    // inside a uTask hook
  bool woken_ = false;      // wake() was called from inside the current hook
  // Work done without robot time moving: node entries and "next turn" steps, counted across
  // uTask starts and pump calls since the clock last moved. Past max_transitions_ the run yields
  // for yield_delay_, so a zero-time loop (a Sleep(0) body, a uTask done on the next turn) cannot
  // freeze a VirtualLoop's clock.
  int spin_ = 0;
  double spin_time_ = 0;
  std::optional<hal::EventLoop::TimerId> continuation_;
  std::optional<hal::EventLoop::TimerId> utask_timer_;
  std::optional<PlanResult> pending_;

  // ---- timers ----

  void cancel(std::optional<hal::EventLoop::TimerId>& timer) {
    if (timer) loop_.cancel(*timer);
    timer.reset();
  }
  void cancel_timers() {
    cancel(continuation_);
    cancel(utask_timer_);
  }
  void continue_at(double t) {
    cancel(continuation_);
    continuation_ = loop_.call_at(t, [w = weak_from_this()] {
      if (auto self = w.lock()) {
        self->continuation_.reset();
        self->pump();
      }
    });
  }
  void arm_utask_timer(double t) {
    cancel(utask_timer_);
    const auto serial = utask_->serial;
    utask_timer_ = loop_.call_at(std::max(t, loop_.now()), [w = weak_from_this(), serial] {
      if (auto self = w.lock()) {
        self->utask_timer_.reset();
        self->step_utask(serial);
      }
    });
  }

  // ---- ending ----

  void finish(PlanResult result) {
    cancel_timers();
    state_ = State::Ended;
    utask_.reset();
    frames_.clear();
    auto done = std::move(done_);
    done_ = nullptr;
    if (done) done(std::move(result));  // may destroy the handle; we are kept alive by the caller
  }

  void fail(std::string message, Severity severity, std::string source) {
    finish({proto::Error{std::move(message), severity, std::move(source)}, {}});
  }

  // "workTask LookAround (node 3) > uTask PS_uTaskSleep (node 2)"
  std::string path() const {
    std::string out;
    for (const auto& f : frames_) {
      if (f.node < 0) continue;
      out += (out.empty() ? "" : " > ") + f.plan->nodes[static_cast<std::size_t>(f.node)].label;
    }
    return out.empty() ? "aPlan" : out;
  }

  // ---- uTask hooks ----

  // Runs a uTask hook; an exception from it is a fatal error of the plan, not of the pool.
  template <class F>
  bool guarded(F&& f) {
    std::optional<std::string> what;
    in_call_ = true;
    try {
      f();
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
      what = "unknown exception";
    }
    in_call_ = false;
    if (what && state_ != State::Ended) {
      utask_.reset();
      end_later({proto::Error{"uTask threw: " + *what, Severity::Fatal, path()}, {}});
    }
    if (settle_abort()) return true;
    return what.has_value();
  }

  // abort() arrived while a hook ran: finish the interruption now that the hook has returned.
  bool settle_abort() {
    if (state_ != State::Ended) return false;
    if (utask_) interrupt_utask();
    frames_.clear();
    return true;
  }

  void interrupt_utask() {
    auto active = std::move(*utask_);
    utask_.reset();
    try {
      active.task->abort(*active.ctx);
    } catch (...) {
      // The plan is already aborted; nobody is left to report to.
    }
  }

  void hook_pause() {
    utask_->pause_hooked = true;
    guarded([&] { utask_->task->pause(*utask_->ctx); });
  }

  void on_wake(std::uint64_t serial) {
    if (!utask_ || utask_->serial != serial) return;  // a stale callback of a finished uTask
    if (in_call_) {
      woken_ = true;
      return;
    }
    if (state_ == State::Running) arm_utask_timer(loop_.now());
    // Paused: resume steps the uTask anyway.
  }

  // Handles what a start/step hook returned; true if the plan moves on to the next node.
  bool handle_step(hal::Step step) {
    const bool woken = std::exchange(woken_, false);
    switch (step.kind) {
      case hal::Step::Kind::Running:
        if (state_ == State::Paused) {
          if (!utask_->pause_hooked) hook_pause();
          return false;
        }
        if (state_ != State::Running) return false;
        if (step.wake_at > loop_.now() && !woken)
          arm_utask_timer(step.wake_at);
        else if (spend())
          arm_utask_timer(loop_.now());  // "next turn", or at once after a wake()
        else
          arm_utask_timer(loop_.now() + yield_delay_);  // polling without letting time pass
        return false;
      case hal::Step::Kind::Failed: {
        std::string source = path();
        if (!step.error.source.empty()) source += ": " + step.error.source;
        utask_.reset();
        fail(std::move(step.error.message), step.error.severity, std::move(source));
        return false;
      }
      case hal::Step::Kind::Done: break;
    }
    auto active = std::move(*utask_);
    utask_.reset();
    Frame& f = frames_.back();
    const auto& node = f.plan->nodes[static_cast<std::size_t>(f.node)];
    for (const auto& out : node.outputs) {
      auto it = active.ctx->outputs.find(out.name);
      if (it == active.ctx->outputs.end()) continue;  // the uTask did not produce it this time
      if (!write_output(f, node, out, it->second)) return false;
    }
    advance(f, node.next);
    return state_ == State::Running;
  }

  void step_utask(std::uint64_t serial) {
    if (!utask_ || utask_->serial != serial || state_ != State::Running) return;
    hal::Step step;
    if (guarded([&] { step = utask_->task->step(*utask_->ctx); })) return;
    if (handle_step(std::move(step))) pump();
  }

  // ---- values ----

  std::optional<Value> resolve(const Frame& f, const CompiledNode& node, const detail::Argument& arg) {
    Value v = arg.literal;
    if (arg.variable) {
      auto it = f.vars.find(*arg.variable);
      v = it == f.vars.end() ? Value() : it->second;
      if (v.is_unknown()) {  // whatever the type: IF must not take "no value" as false
        fail("node " + std::to_string(node.id) + " (" + node.name + ") parameter " + arg.name + ": plan variable " +
                 *arg.variable + " has no value yet",
             Severity::Recoverable, path());
        return std::nullopt;
      }
      auto typed = detail::convert(v, arg.type);
      if (!typed) {
        fail("node " + std::to_string(node.id) + " (" + node.name + ") parameter " + arg.name + ": plan variable " +
                 *arg.variable + " holds " + describe(v) + ", not " + a_type(arg.type),
             Severity::Recoverable, path());
        return std::nullopt;
      }
      v = *typed;
    }
    auto expected = detail::convert(v, arg.expected);
    if (!expected) {
      fail("node " + std::to_string(node.id) + " (" + node.name + ") parameter " + arg.name + ": " + describe(v) +
               " cannot be read as the " + type_name(arg.expected) + " it needs",
           Severity::Recoverable, path());
      return std::nullopt;
    }
    return expected;
  }

  bool write_var(Frame& f, const std::string& name, const Value& value, const CompiledNode& node,
                 const std::string& what) {
    const auto* decl = f.plan->variable(name);
    const auto type = decl ? decl->type : proto::ValueType::Unknown;
    auto v = detail::convert(value, type);
    if (!v) {
      fail("node " + std::to_string(node.id) + " (" + node.name + ") " + what + ": " + describe(value) +
               " cannot be stored in plan variable " + name + " (" + type_name(type) + ")",
           Severity::Fatal, path());
      return false;
    }
    f.vars[name] = *v;
    return true;
  }

  bool write_output(Frame& f, const CompiledNode& node, const detail::Output& out, const Value& value) {
    auto v = detail::convert(value, out.type);
    if (!v) {
      fail("node " + std::to_string(node.id) + " (" + node.name + ") ReturnValue " + out.name + ": " +
               describe(value) + " is not " + a_type(out.type),
           Severity::Fatal, path());
      return false;
    }
    return write_var(f, out.variable, *v, node, "ReturnValue " + out.name);
  }

  std::optional<proto::ValueMap> plan_returns(const Frame& f) {
    proto::ValueMap out;
    for (const auto& r : f.plan->returns) {
      auto it = f.vars.find(r.name);
      const Value v = it == f.vars.end() ? Value() : it->second;
      auto typed = v.is_unknown() ? std::optional<Value>(v) : detail::convert(v, r.type);
      if (!typed) {
        fail("ReturnValue " + r.name + ": " + describe(v) + " is not " + a_type(r.type), Severity::Fatal, path());
        return std::nullopt;
      }
      out[r.name] = *typed;
    }
    return out;
  }

  // ---- the graph walk ----

  void advance(Frame& f, int next) {
    f.node = next;
    announced_ = false;
  }

  // One more piece of work at the current robot time; false when the run must yield.
  bool spend() {
    if (loop_.now() != spin_time_) {
      spin_time_ = loop_.now();
      spin_ = 0;
    }
    return ++spin_ < max_transitions_;
  }

  void pump() {
    int budget = max_transitions_;  // on a RealLoop the clock always moves: still yield per turn
    while (state_ == State::Running && !utask_) {
      if (budget-- <= 0 || !spend()) {
        // A chain of zero-time nodes: let the loop run other work, and let robot time move.
        continue_at(loop_.now() + yield_delay_);
        return;
      }
      enter_node();
    }
  }

  void enter_node() {
    {
      const Frame& f = frames_.back();
      const auto& node = f.plan->nodes[static_cast<std::size_t>(f.node)];
      if (!announced_) {
        announced_ = true;
        if (observer_) {
          observer_(NodeEvent{static_cast<int>(frames_.size()) - 1, node.id, node.name, path(), loop_.now()});
          if (state_ != State::Running) return;  // paused or aborted at this node, before it ran
        }
      }
    }
    Frame& f = frames_.back();
    const auto& node = f.plan->nodes[static_cast<std::size_t>(f.node)];
    switch (node.kind) {
      case Kind::Start: advance(f, node.next); return;
      case Kind::If: {
        auto v = resolve(f, node, node.arguments.front());
        if (!v) return;
        advance(f, v->truthy() ? node.next : node.next_false);
        return;
      }
      case Kind::Final: {
        auto returns = plan_returns(f);
        if (!returns) return;
        if (frames_.size() == 1) {
          finish({std::nullopt, std::move(*returns)});
          return;
        }
        frames_.pop_back();
        Frame& parent = frames_.back();
        const auto& call = parent.plan->nodes[static_cast<std::size_t>(parent.node)];
        for (const auto& out : call.outputs) {
          auto it = returns->find(out.name);
          if (it == returns->end() || it->second.is_unknown()) continue;
          if (!write_output(parent, call, out, it->second)) return;
        }
        advance(parent, call.next);
        return;
      }
      case Kind::WorkTask: {
        Frame child;
        child.plan = node.worktask;
        child.node = child.plan->start;
        for (const auto& v : child.plan->variables) child.vars[v.name] = v.initial;
        for (const auto& arg : node.arguments) {
          auto v = resolve(f, node, arg);
          if (!v) return;
          child.vars[arg.name] = *v;
        }
        frames_.push_back(std::move(child));
        announced_ = false;
        return;
      }
      case Kind::UTask: start_utask(f, node); return;
    }
  }

  void start_utask(Frame& f, const CompiledNode& node) {
    proto::ValueMap inputs;
    for (const auto& arg : node.arguments) {
      auto v = resolve(f, node, arg);
      if (!v) return;
      inputs[arg.name] = *v;
    }
    auto task = utasks_.create(node.name);
    if (!task) {  // validated at start, so the registry changed since
      fail("node " + std::to_string(node.id) + " (" + node.name + "): unknown uTask", Severity::Fatal, path());
      return;
    }
    const auto serial = next_serial_++;
    auto wake = [w = weak_from_this(), serial] {
      if (auto self = w.lock()) self->on_wake(serial);
    };
    auto ctx = std::make_unique<hal::UTaskContext>(
        hal::UTaskContext{loop_, robot_, std::move(inputs), {}, std::move(wake), node.category});
    utask_ = ActiveUTask{std::move(task), std::move(ctx), serial, false};
    hal::Step step;
    if (guarded([&] { step = utask_->task->start(*utask_->ctx); })) return;
    handle_step(std::move(step));  // pump() continues the walk if it moved on
  }
};

class Run final : public PlanRun {
 public:
  explicit Run(std::shared_ptr<Execution> x) : x_(std::move(x)) {}
  ~Run() override { x_->abort(); }
  void pause() override { x_->pause(); }
  void resume() override { x_->resume(); }
  void abort() override { x_->abort(); }

 private:
  std::shared_ptr<Execution> x_;
};

proto::Error summarize(const std::vector<proto::Error>& errors) {
  proto::Error e = errors.front();
  if (errors.size() > 1) {
    e.message = "the aPlan does not validate: " + e.message;
    for (std::size_t i = 1; i < errors.size(); ++i) {
      e.message += "; " + errors[i].source + ": " + errors[i].message;
      if (errors[i].severity == Severity::Fatal) e.severity = Severity::Fatal;
    }
  }
  return e;
}

}  // namespace

Interpreter::Interpreter(hal::EventLoop& loop, hal::Robot& robot, const hal::UTaskRegistry& utasks,
                         const WorkTaskSource* worktasks, InterpreterOptions options)
    : loop_(loop), robot_(robot), utasks_(utasks), worktasks_(worktasks), options_(std::move(options)) {}

Interpreter::~Interpreter() = default;

std::unique_ptr<PlanRun> Interpreter::start(const proto::Plan& plan, const proto::ValueMap& params,
                                            std::function<void(PlanResult)> done) {
  return start(plan, params, std::move(done), options_.observer);
}

std::unique_ptr<PlanRun> Interpreter::start(const proto::Plan& plan, const proto::ValueMap& params,
                                            std::function<void(PlanResult)> done, NodeObserver observer) {
  std::set<std::string, std::less<>> extra;
  for (const auto& [name, value] : params) extra.insert(name);
  auto compiled = detail::compile_plan(plan, extra, utasks_, worktasks_, {options_.max_worktask_depth}, &params);
  auto x = std::make_shared<Execution>(loop_, robot_, utasks_, options_, std::move(observer), std::move(done));
  if (!compiled.plan)
    x->end_later({summarize(compiled.errors), {}});
  else
    x->begin(std::move(compiled.plan), params);
  return std::make_unique<Run>(std::move(x));
}

std::vector<proto::Error> Interpreter::validate(const proto::Plan& plan, const std::vector<std::string>& variables) const {
  std::set<std::string, std::less<>> extra(variables.begin(), variables.end());
  return detail::compile_plan(plan, extra, utasks_, worktasks_, {options_.max_worktask_depth}).errors;
}

}  // namespace actionpool::engine
