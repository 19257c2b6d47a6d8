#pragma once
// The engine's ports over the wire (private to the pool service). WireRemotePort: remote Actions
// to the other pools of the robot (thesis §5.6.1) — pool.remote_add / remote_notice /
// remote_remove — with their heartbeats watched, so a pool that goes silent is down: a send to it
// fails at once, and the monitored and mutual Actions it had accepted are reported failed here.
// ListenerElPort: ELstart / ELfinal to the listener (listener.start_el / stop_el); no listener
// configured, or none answering, is an `unavailable` / `timeout` error for the Action. Loop thread only.
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "actionpool/engine/action_pool.hpp"
#include "actionpool/engine/el_port.hpp"
#include "actionpool/engine/remote_port.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/liveness.hpp"
#include "actionpool/runtime/log.hpp"

namespace actionpool::pool::detail {

// Clients to the robot's other pools, by canonical Resource name (aliases resolved).
class PoolDirectory {
 public:
  PoolDirectory(runtime::Loop& loop, const proto::RobotConfig& config, std::string me, double timeout, int retries,
                const runtime::Log& log);
  // Canonical name of a pool named by its Resource or an alias; nullopt if the robot has none.
  std::optional<std::string> canonical(const std::string& pool) const;
  runtime::Client* client(const std::string& canonical_pool);
  // Down: it was heard (a heartbeat, or an answer to us) and has been silent for 3 of its
  // heartbeat intervals since, or it announced a clean stop.
  bool down(const std::string& canonical_pool) const;
  void answered(const std::string& canonical_pool);  // a reply from it: it was alive just now
  ~PoolDirectory();
  void on_down(std::function<void(const std::string&)> fn) { on_down_ = std::move(fn); }
  const std::string& me() const { return me_; }

 private:
  runtime::Loop& loop_;
  const proto::RobotConfig& config_;
  std::string me_;
  const runtime::Log& log_;
  double timeout_;
  int retries_;
  std::map<std::string, std::unique_ptr<runtime::Client>> clients_;
  std::unique_ptr<runtime::Liveness> liveness_;
  std::set<std::string> down_;
  std::map<std::string, double> answered_;
  std::map<std::string, std::string> incarnations_;  // wall time of its last reply to us
  hal::EventLoop::TimerId timer_ = 0;
  void check();
  std::function<void(const std::string&)> on_down_;
};

class WireRemotePort final : public engine::RemotePort {
 public:
  WireRemotePort(PoolDirectory& pools, const runtime::Log& log);
  void attach(engine::ActionPool& pool) { pool_ = &pool; }

  void send(const engine::RemoteRequest& request, std::function<void(proto::Result<proto::Id>)> accepted) override;
  void remove(const std::string& pool, proto::Id remote_action) override;
  void notify(const engine::RemoteNotice& notice) override;

  // A notice from another pool arrived (pool.remote_notice): its Action is no longer outstanding.
  void received(const engine::RemoteNotice& notice);

 private:
  void pool_down(const std::string& pool);
  PoolDirectory& pools_;
  const runtime::Log& log_;
  engine::ActionPool* pool_ = nullptr;
  // Monitored / mutual Actions accepted by another pool: (pool, its Action id) → our Action.
  std::map<std::pair<std::string, proto::Id>, proto::Id> outstanding_;
};

class ListenerElPort final : public engine::ElPort {
 public:
  // endpoint "" : no listener in this robot's config.
  ListenerElPort(runtime::Loop& loop, std::string client_name, std::string endpoint, double timeout, int retries);
  void apply(const engine::ElCommand& command, engine::ElDone done) override;

 private:
  runtime::Loop& loop_;
  std::unique_ptr<runtime::Client> client_;
};

// A config endpoint as a bind address: a placeholder "tcp://host:0" binds an ephemeral port.
std::string bind_address(const std::string& endpoint);

engine::RemoteNotice::Kind notice_kind(std::string_view name);
std::string_view notice_name(engine::RemoteNotice::Kind kind);

}  // namespace actionpool::pool::detail
