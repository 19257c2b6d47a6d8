#pragma once
// The listener service (node "listener", thesis §5.3, §6.2.4, SPEC §1.5): the Event Listener
// runtime. ELs are started and stopped by pools (listener.start_el / stop_el: an Action's ELstart /
// ELfinal and Task removal through the engine's ElPort) and added, removed and re-thresholded by
// users (task 0: independent of any Task). Each EL is one ElKind. World-driven kinds evaluate on
// every change of the world model the listener follows (a Clone-pattern Subscription to
// wm.object), at most rate_hz times a second (a change inside the gap is evaluated once, at the
// end of the gap: the rate bounds evaluations, it is not a polling delay); time-driven kinds
// evaluate every 1/rate_hz (their default period without one).
//
// Trigger and re-arm rule: an EL starts armed. An evaluation whose value is at or beyond the
// threshold (>= for type above, <= for below) while armed triggers it: el.triggered, each
// RESPONSE command sent to its pool (pool.apply_response; an empty pool attribute means the EL's
// own pool), and the EL disarms. It re-arms at the first evaluation strictly on the other side
// of the threshold. set_threshold keeps the value and re-arms only if the value is on the quiet
// side of the new threshold, so changing a threshold alone never fires an EL.
//
// Every evaluation is published (el.value) with the threshold; el.started / stopped / error carry
// the EL as it is. The listener demands the perception agents an EL's kind needs
// (perception.demand, who = "EL <pool>/<task>/<el>") and releases them when it stops. A kind's
// error (its object is not in the world model) is published once per new message and reported
// to the EL's pool (pool.el_error, recoverable) when the EL belongs to a Task. Loop thread only.
#include <memory>
#include <vector>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/runtime/node.hpp"

namespace actionpool::listener {

struct ListenerOptions {
  proto::RobotConfig robot;       // the pools (Resources), worldmodel and perception endpoints; the EL library
  double call_timeout = 1.0;      // wall seconds per attempt of a call to a pool or perception
  int call_retries = 2;
  std::uint64_t seed = 0;         // test_EL's random numbers; 0 = from the system
};

class ListenerService {
 public:
  static proto::Result<std::unique_ptr<ListenerService>> create(runtime::Node& node, ListenerOptions options);
  ~ListenerService();
  ListenerService(const ListenerService&) = delete;
  ListenerService& operator=(const ListenerService&) = delete;

  std::vector<proto::wire::listener::ElInfo> list() const;
  bool world_synced() const;  // the world-model replica is loaded

 private:
  struct Impl;
  explicit ListenerService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::listener
