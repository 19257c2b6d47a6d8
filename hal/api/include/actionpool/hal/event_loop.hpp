#pragma once
// The one place time comes from. Each pool's state is owned by one EventLoop; reservations and
// uTasks are asynchronous steps scheduled on it. VirtualLoop jumps from event to event (tests and
// faster-than-real-time simulation); RealLoop follows the wall clock scaled by `time_scale`.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <utility>

namespace actionpool::hal {

class EventLoop {
 public:
  using TimerId = std::uint64_t;
  using Fn = std::function<void()>;
  virtual ~EventLoop() = default;

  virtual double now() const = 0;                 // robot time in seconds
  virtual TimerId call_at(double t, Fn fn) = 0;   // run fn at time t (or at once if t <= now)
  virtual void cancel(TimerId id) = 0;            // no-op for unknown or already-run timers
  TimerId post(Fn fn) { return call_at(now(), std::move(fn)); }
  TimerId call_after(double dt, Fn fn) { return call_at(now() + dt, std::move(fn)); }
};

// Deterministic: events run in (time, insertion) order; time only moves when run_* is called.
// Single-threaded: call everything from one thread.
class VirtualLoop final : public EventLoop {
 public:
  explicit VirtualLoop(double start_time = 0.0) : now_(start_time) {}
  double now() const override { return now_; }
  TimerId call_at(double t, Fn fn) override;
  void cancel(TimerId id) override;

  bool run_one();                         // run the next event; false if none
  void run_until(double t);               // run every event due by t, then now = t
  void run_for(double dt) { run_until(now_ + dt); }
  // Run until no event is left or time would pass `limit`; returns false if it stopped at the limit.
  bool run_until_idle(double limit = 1e12);
  // Run until pred() holds (checked after each event) or time would pass limit; returns pred().
  bool run_until_true(const std::function<bool()>& pred, double limit = 1e12);
  std::size_t pending() const { return queue_.size(); }

 private:
  double now_;
  std::uint64_t next_id_ = 1;
  std::map<std::pair<double, TimerId>, Fn> queue_;
  std::map<TimerId, double> when_;
};

// Wall-clock loop: robot time = start + time_scale * elapsed. Thread-safe call_at/cancel, so other
// threads (sockets, HAL drivers) hand work to the loop with post(). run() blocks until stop().
class RealLoop final : public EventLoop {
 public:
  explicit RealLoop(double time_scale = 1.0);
  double now() const override;
  TimerId call_at(double t, Fn fn) override;
  void cancel(TimerId id) override;
  void run();
  void stop();
  double time_scale() const { return scale_; }

 private:
  double scale_;
  double wall_start_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::uint64_t next_id_ = 1;
  std::map<std::pair<double, TimerId>, Fn> queue_;
  std::map<TimerId, double> when_;
};

}  // namespace actionpool::hal
