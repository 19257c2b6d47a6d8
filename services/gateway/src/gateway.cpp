#include "actionpool/gateway/gateway.hpp"

#include <chrono>
#include <fstream>
#include <mutex>
#include <random>
#include <regex>
#include <unordered_map>

#include "actionpool/proto/wire/envelope.hpp"
#include "backend.hpp"
#include "event_hub.hpp"
#include "gateway_impl.hpp"
#include "http.hpp"
#include "metrics.hpp"

namespace actionpool::gateway {

namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string random_hex(std::size_t bytes) {
  std::string out;
  std::ifstream urandom("/dev/urandom", std::ios::binary);
  static constexpr char kHex[] = "0123456789abcdef";
  for (std::size_t i = 0; i < bytes; ++i) {
    unsigned char c = 0;
    if (urandom) urandom.read(reinterpret_cast<char*>(&c), 1);
    if (!urandom) c = static_cast<unsigned char>(std::random_device{}());
    out.push_back(kHex[c >> 4]);
    out.push_back(kHex[c & 15]);
  }
  return out;
}

// Constant time in the token's length, so the comparison does not leak a prefix.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

std::string generate_token() { return random_hex(32); }

bool RateLimiter::admit(const std::string& client) {
  const double now = wall_now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (buckets_.size() > 10000) buckets_.clear();  // a flood of addresses cannot grow it forever
  Bucket& b = buckets_.try_emplace(client, Bucket{burst_, now}).first->second;
  b.tokens = std::min(burst_, b.tokens + (now - b.last) * rate_);
  b.last = now;
  if (b.tokens < 1) return false;
  b.tokens -= 1;
  return true;
}

void Gateway::Impl::on(const std::string& method, const std::string& pattern, bool mutation, Handler handler) {
  routes.push_back(RouteInfo{method, pattern, mutation});
  // {name} → one path segment
  const std::string regex = std::regex_replace(pattern, std::regex(R"(\{[a-z_]+\})"), "([^/]+)");
  auto wrapped = [this, pattern, method, handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
    const double start = wall_now();
    std::vector<std::string> params;
    for (std::size_t i = 1; i < req.matches.size(); ++i) params.push_back(req.matches[i].str());
    handler(req, res, params);
    metrics.request(pattern, method, res.status, wall_now() - start);
  };
  if (method == "GET") server.Get(regex, wrapped);
  else if (method == "POST") server.Post(regex, wrapped);
  else if (method == "PUT") server.Put(regex, wrapped);
  else if (method == "DELETE") server.Delete(regex, wrapped);
}

// Shared by every route that asks a node: the node's error becomes the problem response.
bool Gateway::Impl::forward(httplib::Response& res, const std::string& node, const std::string& type, Json body,
                            Json* out) {
  auto r = backend->call(node, type, std::move(body));
  if (!r.ok()) {
    problem(res, r.error());
    return false;
  }
  if (out) *out = std::move(r.value().body);
  return true;
}

std::string Gateway::Impl::pool_node(const std::string& pool) const {
  const auto* r = options.robot.resource(pool);
  return r ? "pool." + r->name : "pool." + pool;
}

void Gateway::Impl::install_middleware() {
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!options.cors_origin.empty()) {
      res.set_header("Access-Control-Allow-Origin", options.cors_origin);
      res.set_header("Vary", "Origin");
      if (req.method == "OPTIONS") {
        res.set_header("Access-Control-Allow-Methods", "GET, POST, PUT, DELETE, OPTIONS");
        res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, Last-Event-ID");
        res.status = 204;
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (!limiter.admit(req.remote_addr)) {
      metrics.count("rate_limited");
      res.set_header("Retry-After", "1");
      problem(res, 429, "rate_limited", "Too Many Requests",
              "more than " + std::to_string(static_cast<int>(options.rate_per_s)) +
                  " requests per second from " + req.remote_addr + "; slow down and retry",
              {{"code", "rate_limited"}});
      return httplib::Server::HandlerResponse::Handled;
    }
    const bool mutation = req.method == "POST" || req.method == "PUT" || req.method == "DELETE" || req.method == "PATCH";
    const bool exempt = req.path == "/api/v1/library/validate";  // checks a file, changes nothing
    if (mutation && !exempt && options.token) {
      const std::string auth = req.get_header_value("Authorization");
      const std::string prefix = "Bearer ";
      const bool ok = auth.compare(0, prefix.size(), prefix) == 0 && same_secret(auth.substr(prefix.size()), *options.token);
      if (!ok) {
        metrics.count("unauthorized");
        res.set_header("WWW-Authenticate", "Bearer realm=\"actionpool\"");
        problem(res, 401, "unauthorized", "Unauthorized",
                auth.empty() ? "this gateway requires a bearer token for changes: send 'Authorization: Bearer <token>' "
                               "(the token is in the file `actionpool up` printed)"
                             : "the bearer token is wrong",
                {{"code", "unauthorized"}});
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 404)
      problem(res, 404, "no_route", "Not Found", "no route " + req.method + " " + req.path + " (see /api/v1/openapi.yaml)",
              {{"code", "not_found"}});
    else if (res.status == 413)
      problem(res, 413, "too_large", "Content Too Large", "the request body is larger than the gateway's limit",
              {{"code", "too_large"}});
    else
      problem(res, res.status, "http", status_title(res.status), "the request could not be served");
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    problem(res, 500, "internal", "Internal Server Error", "the gateway failed on this request: " + what,
            {{"code", "internal"}});
  });
}

Gateway::Gateway(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Gateway::~Gateway() {
  stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->backend.reset();
}

proto::Result<std::unique_ptr<Gateway>> Gateway::start(GatewayOptions options) {
  auto impl = std::make_unique<Impl>(std::move(options));
  Impl* g = impl.get();
  g->hub = std::make_unique<EventHub>(g->options.event_history, random_hex(4));
  g->backend = std::make_unique<Backend>(g->options.robot, g->options.request_timeout, g->options.request_retries,
                                         g->options.sockets, [g](const runtime::ReceivedEvent& e) { g->relay(e); });
  const int threads = std::max(2, g->options.http_threads) + std::max(0, g->options.max_sse_clients);
  g->server.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  g->server.set_payload_max_length(g->options.max_body_bytes);
  g->server.set_read_timeout(5, 0);
  g->server.set_write_timeout(5, 0);
  g->server.set_keep_alive_max_count(1000);
  // The listen backlog is fixed at 5 in this httplib; a second listen() on the socket raises it.
  g->server.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const char*>(&yes), sizeof(yes));
  });
  g->install_middleware();
  g->install_routes();
  if (!g->options.web_dir.empty() && !g->server.set_mount_point("/", g->options.web_dir.string()))
    return proto::make_error(proto::ErrorCode::NotFound, "no dashboard files at " + g->options.web_dir.string(), "gateway");
  if (g->options.port == 0) g->port = g->server.bind_to_any_port(g->options.host);
  else g->port = g->server.bind_to_port(g->options.host, g->options.port) ? g->options.port : -1;
  if (g->port <= 0)
    return proto::make_error(proto::ErrorCode::Unavailable,
                             "cannot listen on " + g->options.host + ":" + std::to_string(g->options.port) +
                                 " (is another gateway running? pick another with --listen)",
                             "gateway");
  g->thread = std::thread([g] { g->server.listen_after_bind(); });
  while (!g->server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return std::unique_ptr<Gateway>(new Gateway(std::move(impl)));
}

int Gateway::port() const { return impl_->port; }
std::string Gateway::url() const { return "http://" + impl_->options.host + ":" + std::to_string(impl_->port); }

void Gateway::wait() {
  if (impl_->thread.joinable()) impl_->thread.join();
}

void Gateway::stop() {
  impl_->hub->close();
  impl_->server.stop();
}

std::vector<RouteInfo> Gateway::routes() const { return impl_->routes; }

}  // namespace actionpool::gateway
