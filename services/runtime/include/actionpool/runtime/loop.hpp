#pragma once
// The event loop a service's state lives on (issue 13 §2): a hal::EventLoop in robot time whose
// run() polls the service's ZeroMQ sockets and file descriptors on the same thread, with the next
// timer as the poll timeout. call_at / cancel / stop are thread-safe (another thread wakes the
// poll through an eventfd), so the libraries the loop drives need no locks: everything they own
// is touched on the loop's thread only. call_on_loop() runs a function there from any thread and
// returns a std::future; ACTIONPOOL_ASSERT_ON_LOOP (debug builds) catches a touch from elsewhere.
#include <functional>
#include <future>
#include <memory>
#include <type_traits>
#include <utility>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/runtime/clock.hpp"

namespace actionpool::runtime {

namespace detail {
struct LoopAccess;
}

class Loop final : public hal::EventLoop {
 public:
  explicit Loop(Clock clock = Clock());
  ~Loop() override;
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  double now() const override;
  TimerId call_at(double t, Fn fn) override;  // thread-safe
  void cancel(TimerId id) override;           // thread-safe
  const Clock& clock() const;

  // Runs timers and socket callbacks until stop(). The calling thread becomes the loop's thread
  // (before run(), the constructing thread is). A callback that throws is logged to stderr and
  // the loop goes on: one bad event does not take the service down.
  void run();
  // Returns from run() after the current callback; thread-safe, also before run() (then run()
  // returns at once). Once run() has returned, it may be called again.
  void stop();
  bool stopping() const;
  bool on_loop_thread() const;

  // Calls on_readable (on the loop thread) whenever fd is readable. Loop thread only.
  using WatchId = std::uint64_t;
  WatchId watch_fd(int fd, std::function<void()> on_readable);
  void unwatch(WatchId id);

  // SIGINT and SIGTERM stop the loop (clean shutdown); on_signal, if given, runs first on the
  // loop thread with the signal number. One loop per process should do this (the main one).
  void stop_on_signals(std::function<void(int)> on_signal = {});

 private:
  friend struct detail::LoopAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace detail {
[[noreturn]] void off_loop_thread(const char* file, int line);
}

// Runs fn on loop's thread and returns its result as a future (exceptions travel in it). Called
// on that thread already, fn runs at once, so waiting on the future cannot deadlock.
template <class F>
auto call_on_loop(Loop& loop, F&& fn) -> std::future<std::invoke_result_t<std::decay_t<F>&>> {
  using R = std::invoke_result_t<std::decay_t<F>&>;
  auto task = std::make_shared<std::packaged_task<R()>>(std::forward<F>(fn));
  auto future = task->get_future();
  if (loop.on_loop_thread()) (*task)();
  else loop.post([task] { (*task)(); });
  return future;
}

}  // namespace actionpool::runtime

// Loop-owned state is touched only on its loop's thread: checked in debug builds (or when the
// including file defines ACTIONPOOL_LOOP_CHECKS to 1), free otherwise.
#ifndef ACTIONPOOL_LOOP_CHECKS
#ifdef NDEBUG
#define ACTIONPOOL_LOOP_CHECKS 0
#else
#define ACTIONPOOL_LOOP_CHECKS 1
#endif
#endif
#if ACTIONPOOL_LOOP_CHECKS
#define ACTIONPOOL_ASSERT_ON_LOOP(loop) \
  ((loop).on_loop_thread() ? (void)0 : ::actionpool::runtime::detail::off_loop_thread(__FILE__, __LINE__))
#else
#define ACTIONPOOL_ASSERT_ON_LOOP(loop) ((void)0)
#endif

namespace actionpool::runtime {

// A value owned by a loop (e.g. a service's engine::ActionPool): -> and * assert the loop's
// thread; call() runs a function on it from any thread and returns a future.
template <class T>
class LoopOwned {
 public:
  template <class... Args>
  explicit LoopOwned(Loop& loop, Args&&... args) : loop_(loop), value_(std::forward<Args>(args)...) {}
  T& operator*() {
    ACTIONPOOL_ASSERT_ON_LOOP(loop_);
    return value_;
  }
  T* operator->() {
    ACTIONPOOL_ASSERT_ON_LOOP(loop_);
    return &value_;
  }
  template <class F>
  auto call(F fn) {
    return call_on_loop(loop_, [this, fn = std::move(fn)]() mutable { return fn(value_); });
  }
  Loop& loop() const { return loop_; }

 private:
  Loop& loop_;
  T value_;
};

}  // namespace actionpool::runtime
