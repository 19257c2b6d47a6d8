#pragma once
// The gateway's live event stream (SPEC §5): every event the services publish, relayed to
// Server-Sent-Events clients. Each event gets the gateway's own id (1, 2, 3 …, unique for this
// gateway's run, with the run's incarnation), and the last `capacity` events are kept, so a
// client that reconnects with `Last-Event-ID` receives exactly the ones it missed. A client that
// asks for an id older than the history (or from another run of the gateway) is told to reload
// its state (`event: reset`) and then follows the live stream. Thread-safe: the loop thread
// pushes, HTTP threads read.
#include <condition_variable>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace actionpool::gateway {

struct HubEvent {
  std::uint64_t id = 0;
  std::string name;  // the SSE event name: the wire event's type (pool.selected, wm.object.updated …)
  std::string data;  // one line of JSON: {topic, type, from, stream, seq, time, body}
};

class EventHub {
 public:
  EventHub(std::size_t capacity, std::string incarnation);

  void push(std::string name, std::string data);

  // Where a client resumes: parsed from `Last-Event-ID` (`<incarnation>-<id>` or a bare number).
  struct Resume {
    std::uint64_t after = 0;  // send events with a larger id
    bool reset = false;       // the id is unknown or too old: the client must reload its state
  };
  Resume resume_point(const std::string& last_event_id) const;

  // Events after `after`, at most `max`, waiting up to `wait` for the first one. Empty when
  // none came (or the hub is closing).
  std::vector<HubEvent> next(std::uint64_t after, std::size_t max, std::chrono::milliseconds wait);

  std::uint64_t last_id() const;
  std::uint64_t pushed() const;
  const std::string& incarnation() const { return incarnation_; }
  std::string sse_id(std::uint64_t id) const { return incarnation_ + "-" + std::to_string(id); }
  void close();
  bool closed() const;

 private:
  const std::size_t capacity_;
  const std::string incarnation_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<HubEvent> events_;
  std::uint64_t next_id_ = 1;
  bool closed_ = false;
};

}  // namespace actionpool::gateway
