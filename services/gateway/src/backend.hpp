#pragma once
// The gateway's side of the wire: one runtime loop on a thread of its own, a Lazy Pirate client
// per node of the robot, the liveness table over their heartbeats, and a subscription per event
// stream that feeds the EventHub. HTTP threads call in with call(), which blocks for at most the
// client's bound (attempts × timeout), never longer.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/liveness.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "event_hub.hpp"

namespace actionpool::gateway {

struct NodeEndpoints {
  std::string node;      // "pool.base", "worldmodel", …
  std::string requests;  // ROUTER
  std::string events;    // PUB ("" if it has none)
  std::vector<std::string> streams;  // the event streams it publishes
};

// The nodes of a robot config, with their streams. Endpoints with port 0 (not resolved by a
// launcher) are left out: the gateway cannot reach them, /healthz says so.
std::vector<NodeEndpoints> nodes_of(const proto::RobotConfig& robot, std::vector<std::string>* unresolved = nullptr);

class Backend {
 public:
  using EventSink = std::function<void(const runtime::ReceivedEvent&)>;
  Backend(const proto::RobotConfig& robot, double timeout, int retries, runtime::SocketOptions sockets,
          EventSink on_event);
  ~Backend();
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  bool knows(const std::string& node) const { return clients_.count(node) > 0; }
  const std::vector<NodeEndpoints>& nodes() const { return nodes_; }
  const std::vector<std::string>& unresolved() const { return unresolved_; }
  std::vector<std::string> pools() const;  // resource names

  // One request; blocks until the reply or the bound. An unknown node is not_found.
  proto::Result<runtime::RawReply> call(const std::string& node, const std::string& type, proto::wire::Json body,
                                        runtime::Frames frames = {}, std::optional<double> timeout = {});
  std::vector<runtime::PeerStatus> liveness();

 private:
  std::vector<NodeEndpoints> nodes_;
  std::vector<std::string> unresolved_;
  const proto::RobotConfig& robot_;
  runtime::Loop loop_;
  std::map<std::string, std::unique_ptr<runtime::Client>> clients_;
  std::unique_ptr<runtime::Liveness> liveness_;
  struct Relay;
  std::vector<std::unique_ptr<Relay>> relays_;
  std::vector<std::unique_ptr<runtime::Subscription>> subscriptions_;
  std::thread thread_;
};

}  // namespace actionpool::gateway
