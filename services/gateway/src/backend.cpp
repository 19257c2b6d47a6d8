#include "backend.hpp"

#include <chrono>

namespace actionpool::gateway {

namespace {
bool placeholder(const std::string& endpoint) {
  return endpoint.empty() || (endpoint.size() > 2 && endpoint.compare(endpoint.size() - 2, 2, ":0") == 0);
}
}  // namespace

std::vector<NodeEndpoints> nodes_of(const proto::RobotConfig& robot, std::vector<std::string>* unresolved) {
  std::vector<NodeEndpoints> out;
  auto add = [&](NodeEndpoints n) {
    if (placeholder(n.requests)) {
      if (unresolved) unresolved->push_back(n.node);
      return;
    }
    if (placeholder(n.events)) n.events.clear();
    out.push_back(std::move(n));
  };
  for (const auto& r : robot.resources) add({"pool." + r.name, r.endpoint, r.events, {"pool." + r.name}});
  static const std::map<std::string, std::vector<std::string>> kStreams = {
      {"worldmodel", {"wm.object"}},
      {"listener", {"el"}},
      {"perception", {"perception.agent"}},
      {"hal", {"hal.exec", "hal.resource", "hal.localization"}},
  };
  for (const auto& [name, streams] : kStreams) {
    auto it = robot.services.find(name);
    if (it == robot.services.end()) continue;
    auto ev = robot.service_events.find(name);
    add({name, it->second, ev == robot.service_events.end() ? std::string() : ev->second, streams});
  }
  return out;
}

struct Backend::Relay : runtime::Replica {
  EventSink sink;
  explicit Relay(EventSink s) : sink(std::move(s)) {}
  proto::Status load(const proto::wire::Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& event) override { sink(event); }
};

Backend::Backend(const proto::RobotConfig& robot, double timeout, int retries, runtime::SocketOptions sockets,
                 EventSink on_event)
    : nodes_(nodes_of(robot, &unresolved_)), robot_(robot) {
  for (const auto& n : nodes_) {
    runtime::ClientOptions o;
    o.name = "gateway";
    o.endpoint = n.requests;
    o.timeout = timeout;
    o.retries = retries;
    o.sockets = sockets;
    clients_[n.node] = std::make_unique<runtime::Client>(loop_, o);
  }
  thread_ = std::thread([this] { loop_.run(); });
  runtime::call_on_loop(loop_, [&, sockets] {
    runtime::LivenessOptions lo;
    lo.sockets = sockets;
    liveness_ = std::make_unique<runtime::Liveness>(loop_, lo);
    for (const auto& n : nodes_) {
      if (n.events.empty()) continue;
      liveness_->watch(n.events, n.node);
      for (const auto& stream : n.streams) {
        relays_.push_back(std::make_unique<Relay>(on_event));
        runtime::SubscriptionOptions so;
        so.name = "gateway";
        so.events = n.events;
        so.requests = n.requests;
        so.stream = stream;  // latest-value mode: relayed as they come, gaps counted
        so.sockets = sockets;
        subscriptions_.push_back(std::make_unique<runtime::Subscription>(loop_, so, *relays_.back()));
      }
    }
  }).get();
}

Backend::~Backend() {
  runtime::call_on_loop(loop_, [this] {
    subscriptions_.clear();
    liveness_.reset();
    clients_.clear();
  }).get();
  loop_.stop();
  if (thread_.joinable()) thread_.join();
}

std::vector<std::string> Backend::pools() const {
  std::vector<std::string> out;
  for (const auto& r : robot_.resources) out.push_back(r.name);
  return out;
}

proto::Result<runtime::RawReply> Backend::call(const std::string& node, const std::string& type, proto::wire::Json body,
                                               runtime::Frames frames, std::optional<double> timeout) {
  auto it = clients_.find(node);
  if (it == clients_.end())
    return proto::make_error(proto::ErrorCode::NotFound, "this robot has no service '" + node + "'", "gateway");
  auto promise = std::make_shared<std::promise<proto::Result<runtime::RawReply>>>();
  auto future = promise->get_future();
  runtime::CallOptions co;
  co.frames = std::move(frames);
  co.timeout = timeout;
  it->second->call_raw(type, std::move(body), [promise](proto::Result<runtime::RawReply> r) { promise->set_value(std::move(r)); },
                       std::move(co));
  auto r = future.get();
  if (!r.ok() && (r.error().code == proto::ErrorCode::Timeout || r.error().code == proto::ErrorCode::Unavailable)) {
    proto::Error e = r.error();
    e.message = node + " did not answer at " + it->second->endpoint() + " (" + e.message +
                "): is the service running? `actionpool up` starts it";
    return e;
  }
  return r;
}

std::vector<runtime::PeerStatus> Backend::liveness() {
  return runtime::call_on_loop(loop_, [this] { return liveness_ ? liveness_->peers() : std::vector<runtime::PeerStatus>{}; }).get();
}

}  // namespace actionpool::gateway
