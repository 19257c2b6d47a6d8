#pragma once
// Drives one uTask through its hooks on a VirtualLoop the way the aPlan interpreter does: start,
// step when due or when woken, pause (no stepping) / resume (step at once), abort. For uTask
// unit tests that must not depend on the engine.
#include <memory>
#include <optional>
#include <string>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/hal/utask.hpp"

namespace actionpool::test {

class UTaskRunner {
 public:
  UTaskRunner(hal::VirtualLoop& loop, hal::Robot& robot, std::unique_ptr<hal::UTask> task, proto::ValueMap inputs,
              std::string resource = "PS")
      : loop_(loop), task_(std::move(task)), alive_(std::make_shared<bool>(true)) {
    ctx_ = std::make_unique<hal::UTaskContext>(hal::UTaskContext{loop, robot, std::move(inputs), {}, {}, std::move(resource)});
    ctx_->wake = [this, alive = std::weak_ptr<bool>(alive_)] {
      if (alive.lock()) woken();
    };
  }
  ~UTaskRunner() {
    *alive_ = false;
    loop_.cancel(timer_);
  }

  void start() { handle(hook([&] { return task_->start(*ctx_); })); }
  void pause() {
    if (!running_ || paused_) return;
    paused_ = true;
    loop_.cancel(timer_);
    task_->pause(*ctx_);
  }
  void resume() {
    if (!paused_) return;
    paused_ = false;
    task_->resume(*ctx_);
    arm(loop_.now());
  }
  void abort() {
    if (!running_) return;
    running_ = false;
    loop_.cancel(timer_);
    task_->abort(*ctx_);
    aborted_ = true;
  }

  bool running() const { return running_; }
  bool paused() const { return paused_; }
  bool aborted() const { return aborted_; }
  bool done() const { return result_ && result_->kind == hal::Step::Kind::Done; }
  bool failed() const { return result_ && result_->kind == hal::Step::Kind::Failed; }
  const proto::Error& error() const { return result_->error; }
  const proto::ValueMap& outputs() const { return ctx_->outputs; }
  int steps() const { return steps_; }
  // Run the loop until the uTask ends or `limit` (absolute robot time).
  bool run_to_end(double limit) {
    return loop_.run_until_true([&] { return !running_; }, limit);
  }

 private:
  hal::VirtualLoop& loop_;
  std::unique_ptr<hal::UTask> task_;
  std::unique_ptr<hal::UTaskContext> ctx_;
  std::shared_ptr<bool> alive_;
  hal::EventLoop::TimerId timer_ = 0;
  bool running_ = true, paused_ = false, aborted_ = false, in_hook_ = false;
  std::optional<hal::Step> result_;
  int steps_ = 0;

  bool woken_in_hook_ = false;
  template <class F>
  hal::Step hook(F&& f) {
    in_hook_ = true;
    woken_in_hook_ = false;
    hal::Step s = f();
    in_hook_ = false;
    return s;
  }
  void handle(hal::Step s) {
    if (!running_) return;
    if (s.kind == hal::Step::Kind::Running) {
      if (!paused_) arm(woken_in_hook_ ? loop_.now() : s.wake_at);
      return;
    }
    running_ = false;
    result_ = std::move(s);
  }
  void arm(double at) {
    loop_.cancel(timer_);
    timer_ = loop_.call_at(at, [this] {
      timer_ = 0;
      if (!running_ || paused_) return;
      ++steps_;
      handle(hook([&] { return task_->step(*ctx_); }));
    });
  }
  void woken() {
    if (in_hook_) woken_in_hook_ = true;
    else if (running_ && !paused_) arm(loop_.now());
  }
};

}  // namespace actionpool::test
