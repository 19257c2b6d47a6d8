#include "actionpool/hal/event_loop.hpp"

#include <algorithm>
#include <chrono>

namespace actionpool::hal {

EventLoop::TimerId VirtualLoop::call_at(double t, Fn fn) {
  const TimerId id = next_id_++;
  const double at = std::max(t, now_);
  queue_.emplace(std::make_pair(at, id), std::move(fn));
  when_.emplace(id, at);
  return id;
}

void VirtualLoop::cancel(TimerId id) {
  auto it = when_.find(id);
  if (it == when_.end()) return;
  queue_.erase({it->second, id});
  when_.erase(it);
}

bool VirtualLoop::run_one() {
  if (queue_.empty()) return false;
  auto it = queue_.begin();
  now_ = std::max(now_, it->first.first);
  Fn fn = std::move(it->second);
  when_.erase(it->first.second);
  queue_.erase(it);
  fn();
  return true;
}

void VirtualLoop::run_until(double t) {
  while (!queue_.empty() && queue_.begin()->first.first <= t) run_one();
  now_ = std::max(now_, t);
}

bool VirtualLoop::run_until_idle(double limit) {
  while (!queue_.empty()) {
    if (queue_.begin()->first.first > limit) {
      now_ = std::max(now_, limit);
      return false;
    }
    run_one();
  }
  return true;
}

bool VirtualLoop::run_until_true(const std::function<bool()>& pred, double limit) {
  while (!pred()) {
    if (queue_.empty() || queue_.begin()->first.first > limit) return pred();
    run_one();
  }
  return true;
}

namespace {
double wall_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

RealLoop::RealLoop(double time_scale) : scale_(time_scale > 0 ? time_scale : 1.0), wall_start_(wall_seconds()) {}

double RealLoop::now() const { return (wall_seconds() - wall_start_) * scale_; }

EventLoop::TimerId RealLoop::call_at(double t, Fn fn) {
  std::lock_guard lock(mu_);
  const TimerId id = next_id_++;
  queue_.emplace(std::make_pair(t, id), std::move(fn));
  when_.emplace(id, t);
  cv_.notify_one();
  return id;
}

void RealLoop::cancel(TimerId id) {
  std::lock_guard lock(mu_);
  auto it = when_.find(id);
  if (it == when_.end()) return;
  queue_.erase({it->second, id});
  when_.erase(it);
}

void RealLoop::run() {
  std::unique_lock lock(mu_);
  stop_ = false;
  while (!stop_) {
    if (queue_.empty()) {
      cv_.wait(lock);
      continue;
    }
    const double due = queue_.begin()->first.first;
    const double t = now();
    if (due > t) {
      cv_.wait_for(lock, std::chrono::duration<double>((due - t) / scale_));
      continue;
    }
    auto it = queue_.begin();
    Fn fn = std::move(it->second);
    when_.erase(it->first.second);
    queue_.erase(it);
    lock.unlock();
    fn();
    lock.lock();
  }
}

void RealLoop::stop() {
  std::lock_guard lock(mu_);
  stop_ = true;
  cv_.notify_all();
}

}  // namespace actionpool::hal
