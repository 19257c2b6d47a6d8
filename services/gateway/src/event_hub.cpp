#include "event_hub.hpp"

#include <charconv>

namespace actionpool::gateway {

EventHub::EventHub(std::size_t capacity, std::string incarnation)
    : capacity_(capacity == 0 ? 1 : capacity), incarnation_(std::move(incarnation)) {}

void EventHub::push(std::string name, std::string data) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_back(HubEvent{next_id_++, std::move(name), std::move(data)});
    while (events_.size() > capacity_) events_.pop_front();
  }
  cv_.notify_all();
}

EventHub::Resume EventHub::resume_point(const std::string& last_event_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t newest = next_id_ - 1;
  if (last_event_id.empty()) return {newest, false};  // a new client: from now on
  std::string_view number = last_event_id;
  if (const auto dash = last_event_id.rfind('-'); dash != std::string::npos) {
    if (std::string_view(last_event_id).substr(0, dash) != incarnation_) return {newest, true};
    number = std::string_view(last_event_id).substr(dash + 1);
  }
  std::uint64_t id = 0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), id);
  if (ec != std::errc() || end != number.data() + number.size() || id > newest) return {newest, true};
  const std::uint64_t oldest = events_.empty() ? next_id_ : events_.front().id;
  if (id + 1 < oldest) return {newest, true};  // the events after it are gone from the history
  return {id, false};
}

std::vector<HubEvent> EventHub::next(std::uint64_t after, std::size_t max, std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, wait, [&] { return closed_ || next_id_ - 1 > after; });
  std::vector<HubEvent> out;
  if (events_.empty()) return out;
  const std::uint64_t oldest = events_.front().id;
  std::size_t i = after + 1 > oldest ? static_cast<std::size_t>(after + 1 - oldest) : 0;
  for (; i < events_.size() && out.size() < max; ++i) out.push_back(events_[i]);
  return out;
}

std::uint64_t EventHub::last_id() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_id_ - 1;
}

std::uint64_t EventHub::pushed() const { return last_id(); }

void EventHub::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

}  // namespace actionpool::gateway

namespace actionpool::gateway {
bool EventHub::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}
}  // namespace actionpool::gateway
