#pragma once
// The REST gateway (SPEC §5): one more service, a client of the others, holding no robot state
// of its own. It serves the REST/JSON API under /api/v1 (proto/openapi.yaml), a live event stream
// as Server-Sent Events, /healthz and /metrics, and the dashboard's files (web/). Every request
// that needs robot state becomes a wire request to the node that owns it; the node's error
// becomes an RFC 9457 problem response with the HTTP status of its code (proto::http_status).
//
// Limits at the door: a bearer token for every mutation when one is configured (401 otherwise,
// nothing changed), a request body cap (413), a per-client token-bucket rate (429), CORS only for
// a configured origin. The HTTP server's task queue is sized for the SSE clients, so long-lived
// streams never starve ordinary requests.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/runtime/socket_options.hpp"

namespace actionpool::gateway {

struct GatewayOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                        // 0: an ephemeral port (port() tells which)
  std::optional<std::string> token;       // bearer token required by every mutation
  std::size_t max_body_bytes = std::size_t{1} << 20;
  double rate_per_s = 500;                // per client address: sustained requests per second
  double rate_burst = 1000;               // and the bucket's size
  std::string cors_origin;                // "" = no CORS headers at all
  int http_threads = 16;                  // for ordinary requests
  int max_sse_clients = 100;              // each holds a thread of its own while connected
  std::size_t event_history = 20000;      // events kept for Last-Event-ID resumption
  double sse_keepalive_s = 15;            // a comment line on an idle stream (and a dead client noticed)
  double request_timeout = 2.0;           // wall seconds per attempt to a node
  int request_retries = 1;
  std::filesystem::path web_dir;          // the dashboard's built files; empty = none
  proto::RobotConfig robot;               // endpoints, resources, the task library
  runtime::SocketOptions sockets;         // CURVE keys for the gateway's clients
};

// One route of the API, as proto/openapi.yaml names it (path templates such as /api/v1/tasks/{id}).
struct RouteInfo {
  std::string method;  // GET, POST, PUT, DELETE
  std::string path;
  bool mutation = false;  // needs the bearer token when one is configured
};

class Gateway {
 public:
  // Binds and starts serving; an error (the port is taken, a bad endpoint) names what.
  static proto::Result<std::unique_ptr<Gateway>> start(GatewayOptions options);
  ~Gateway();
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;

  int port() const;
  std::string url() const;  // http://host:port
  // Blocks until stop() (from a signal handler thread or another thread) or a fatal error.
  void wait();
  void stop();

  // Every route it serves (the OpenAPI document is checked against this list).
  std::vector<RouteInfo> routes() const;

  struct Impl;

 private:
  explicit Gateway(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A fresh random bearer token (32 bytes of /dev/urandom, hex).
std::string generate_token();

}  // namespace actionpool::gateway
