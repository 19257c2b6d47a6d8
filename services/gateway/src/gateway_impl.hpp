#pragma once
// Private: the gateway's parts, shared by gateway.cpp (server, door checks) and the route files.
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "actionpool/gateway/gateway.hpp"
#include "backend.hpp"
#include "event_hub.hpp"
#include "http.hpp"
#include "metrics.hpp"

namespace actionpool::gateway {

// A token bucket per client address.
class RateLimiter {
 public:
  RateLimiter(double rate, double burst) : rate_(rate), burst_(std::max(1.0, burst)) {}
  bool admit(const std::string& client);

 private:
  struct Bucket {
    double tokens;
    double last;
  };
  double rate_, burst_;
  std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
};

struct Gateway::Impl {
  using Handler = std::function<void(const httplib::Request&, httplib::Response&, const std::vector<std::string>&)>;

  explicit Impl(GatewayOptions o) : options(std::move(o)), limiter(options.rate_per_s, options.rate_burst) {}

  GatewayOptions options;
  httplib::Server server;
  std::unique_ptr<EventHub> hub;
  std::unique_ptr<Backend> backend;
  Metrics metrics;
  RateLimiter limiter;
  std::vector<RouteInfo> routes;
  std::thread thread;
  int port = -1;
  std::atomic<int> sse_clients{0};
  double last_pose_time = -1;

  void on(const std::string& method, const std::string& pattern, bool mutation, Handler handler);
  void install_middleware();
  void install_routes();          // routes.cpp
  void install_library_routes();  // routes_library.cpp
  void install_event_routes();    // routes_events.cpp
  void relay(const runtime::ReceivedEvent& event);  // routes_events.cpp: wire event → hub

  // Asks a node; on an error writes the problem response and returns false.
  bool forward(httplib::Response& res, const std::string& node, const std::string& type, Json body, Json* out = nullptr);
  std::string pool_node(const std::string& pool) const;  // "base" or an alias → "pool.base"
};

}  // namespace actionpool::gateway
