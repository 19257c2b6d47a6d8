#pragma once
// Recording implementations of the engine's outside interfaces for tests: an observer that keeps
// every event, and an EL port that keeps every command and the set of running ELs. The EL port
// acknowledges after `ack_delay` seconds of robot time (0 = next loop turn), or holds every
// acknowledgement until release() when `hold` is set.
#include <algorithm>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "actionpool/engine/el_port.hpp"
#include "actionpool/engine/pool_event.hpp"
#include "actionpool/hal/event_loop.hpp"

namespace actionpool::test {

struct RecordedEvent {
  engine::EventKind kind;
  double time;
  proto::Id task, action;
  std::string name, detail;
  std::optional<proto::Error> error;
  std::vector<engine::CandidateTerms> candidates;  // Selected
  std::optional<engine::CandidateTerms> chosen;
};

class RecordingObserver final : public engine::PoolObserver {
 public:
  void on_event(const engine::PoolEvent& e) override {
    RecordedEvent r{e.kind, e.time, e.task, e.action, e.name, e.detail, e.error, {}, {}};
    if (e.kind == engine::EventKind::Selected) {
      r.candidates.assign(e.candidates.begin(), e.candidates.end());
      if (e.chosen) r.chosen = *e.chosen;
    }
    events.push_back(std::move(r));
  }
  int count(engine::EventKind k, proto::Id action = 0) const {
    return static_cast<int>(std::count_if(events.begin(), events.end(), [&](const RecordedEvent& e) {
      return e.kind == k && (action == 0 || e.action == action);
    }));
  }
  // The latest event of that kind; throws (the test fails) if there is none.
  const RecordedEvent* last(engine::EventKind k) const {
    for (auto it = events.rbegin(); it != events.rend(); ++it)
      if (it->kind == k) return &*it;
    throw std::runtime_error("no event of kind " + std::string(engine::to_string(k)));
  }
  // Names of the Actions in the order they were completed.
  std::vector<std::string> completed() const {
    std::vector<std::string> out;
    for (const auto& e : events)
      if (e.kind == engine::EventKind::Completed) out.push_back(e.name);
    return out;
  }
  std::vector<RecordedEvent> events;
};

class RecordingElPort final : public engine::ElPort {
 public:
  explicit RecordingElPort(hal::EventLoop& loop, double ack_delay = 0) : loop_(loop), ack_delay_(ack_delay) {}
  void apply(const engine::ElCommand& c, engine::ElDone done) override {
    commands.push_back(c);
    if (c.kind == engine::ElCommand::Kind::Start) running.insert({c.task, c.el});
    else running.erase({c.task, c.el});
    if (hold) {
      held.push_back(std::move(done));
      return;
    }
    loop_.call_after(ack_delay_, [done] { done(proto::Status{}); });
  }
  void release() {
    auto h = std::move(held);
    held.clear();
    for (auto& d : h) d(proto::Status{});
  }
  int starts(int el) const { return count(engine::ElCommand::Kind::Start, el); }
  int stops(int el) const { return count(engine::ElCommand::Kind::Stop, el); }
  int count(engine::ElCommand::Kind k, int el) const {
    return static_cast<int>(std::count_if(commands.begin(), commands.end(),
                                          [&](const engine::ElCommand& c) { return c.kind == k && c.el == el; }));
  }

  std::vector<engine::ElCommand> commands;
  std::set<std::pair<proto::Id, int>> running;  // (task, EL_ID)
  bool hold = false;
  std::vector<engine::ElDone> held;

 private:
  hal::EventLoop& loop_;
  double ack_delay_;
};

}  // namespace actionpool::test
