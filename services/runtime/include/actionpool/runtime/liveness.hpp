#pragma once
// The liveness table (SPEC §4 heartbeats): subscribes to the heartbeats of the nodes it is told
// about and says, per node, when it was last heard, whether it is alive, and whether it stopped
// cleanly (its last heartbeat said so) or went silent. A node is dead after `dead_after`
// heartbeat intervals (its own, as it announces them) without one. The launcher and the gateway
// show it. Loop thread only.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/socket_options.hpp"

namespace actionpool::runtime {

struct PeerStatus {
  std::string node;
  std::string endpoint;       // the PUB it was heard on
  std::string incarnation;
  std::int64_t pid = 0;
  double last_seen = 0;       // wall seconds since 1970; 0 = never heard
  double interval = 0;        // its announced heartbeat interval
  bool alive = false;
  bool stopped = false;       // its last heartbeat announced a clean shutdown
  std::uint64_t beats = 0;
  std::uint64_t restarts = 0; // incarnations seen after the first
};

struct LivenessOptions {
  double dead_after = 3;      // heartbeat intervals of silence
  double check_interval = 0.05;  // wall seconds between checks
  SocketOptions sockets;
};

class Liveness {
 public:
  explicit Liveness(Loop& loop, LivenessOptions options = {});
  ~Liveness();
  Liveness(const Liveness&) = delete;
  Liveness& operator=(const Liveness&) = delete;

  // Listen to the heartbeats on a node's PUB endpoint. `node`, if given, is listed (as never
  // heard) before its first heartbeat arrives. A malformed endpoint: std::invalid_argument.
  void watch(const std::string& events_endpoint, const std::string& node = {});
  std::vector<PeerStatus> peers() const;
  std::optional<PeerStatus> peer(std::string_view node) const;
  // Called on the loop when a node becomes alive or dead, restarts, or stops.
  void on_change(std::function<void(const PeerStatus&)> callback);

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace actionpool::runtime
