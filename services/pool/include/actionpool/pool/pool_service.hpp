#pragma once
// The pool service (SPEC §3; node "pool.<resource>"): one engine::ActionPool on a runtime::Loop
// with the aPlan interpreter, behind proto/wire/pool.hpp. Its Resource is a proxy of hal's:
// reservations go to hal over the wire (hal.reserve, progress on hal.exec), estimates run here
// from the robot's map and the state hal streams (hal.resource), so selection needs no round
// trip. Hardware uTasks run in hal (hal.utask.*), flow uTasks (Sleep, Compare, …, AddRemoteAction,
// WaitRemote) here. Remote Actions go to the other pools (pool.remote_add / remote_notice /
// remote_remove); a pool whose heartbeats stop is down: sends to it fail, what it ran for this
// pool is reported failed. ELs start and stop in the listener (listener.start_el / stop_el).
// Every engine event is published on stream "pool.<resource>" with its λ terms. Loop thread only.
#include <memory>
#include <string>

#include "actionpool/engine/action_pool.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/node.hpp"

namespace actionpool::pool {

struct PoolServiceOptions {
  proto::RobotConfig config;
  std::string resource = "base";      // which of the config's Resources this pool is
  std::string database_url;           // learned statistics in PostgreSQL; "" = in memory
  double heartbeat_interval = 1.0;    // wall seconds
  double hal_timeout = 1.0;           // wall seconds per attempt of a request to hal
  double peer_timeout = 0.5;          // … to another pool or the listener
  int retries = 2;
  engine::PoolConfig pool;            // name, aliases and library are filled from the config
};

class PoolService {
 public:
  static proto::Result<std::unique_ptr<PoolService>> create(runtime::Loop& loop, PoolServiceOptions options);
  ~PoolService();
  PoolService(const PoolService&) = delete;
  PoolService& operator=(const PoolService&) = delete;

  runtime::Node& node();
  engine::ActionPool& pool();
  // hal's Resource state as last streamed, and whether the stream has delivered one.
  bool has_resource_state() const;

  struct Impl;

 private:
  explicit PoolService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::pool
