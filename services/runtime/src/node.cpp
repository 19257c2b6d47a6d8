#include "actionpool/runtime/node.hpp"

#include <deque>
#include <unistd.h>
#include <unordered_map>

#include "sockets.hpp"

namespace actionpool::runtime {

namespace wire = proto::wire;
using proto::ErrorCode;
using proto::make_error;

namespace {

constexpr int kBatch = 256;  // messages handled per wake-up before timers get their turn

}  // namespace

struct Responder::State {
  std::string id;
  bool replied = false;
  std::function<void(proto::Result<wire::Json>, Frames)> send;
};

void Responder::reply(proto::Result<wire::Json> body, Frames frames) const {
  if (!state_ || state_->replied) return;
  state_->replied = true;
  auto send = std::move(state_->send);
  send(std::move(body), std::move(frames));
}

bool Responder::replied() const { return !state_ || state_->replied; }

const std::string& Responder::id() const {
  static const std::string none;
  return state_ ? state_->id : none;
}

struct Node::Impl : std::enable_shared_from_this<Node::Impl> {
  Loop& loop;
  NodeOptions options;
  Log log;
  std::string incarnation = random_hex(16);
  double started = Clock::wall_now();
  std::optional<zmq::socket_t> router, pub;
  std::string request_endpoint, event_endpoint;
  Loop::WatchId router_watch = 0;
  hal::EventLoop::TimerId heartbeat_timer = 0;
  NodeStats stats;

  struct Handler {
    int frames;
    RawHandler fn;
  };
  std::map<std::string, Handler, std::less<>> handlers;
  std::map<std::string, std::uint64_t, std::less<>> sequences;
  std::uint64_t heartbeat_seq = 0;

  // Replies by request id, for retries. A pending entry collects the routing ids of every
  // attempt that arrives before the handler answers.
  struct Cached {
    bool done = false;
    bool kept = true;
    std::vector<std::string> waiters;
    std::string reply;
    Frames frames;
  };
  std::unordered_map<std::string, Cached> cache;
  std::deque<std::pair<std::string, double>> cache_order;

  Impl(Loop& l, NodeOptions o) : loop(l), options(std::move(o)), log(options.name) {}
  ~Impl() {
    if (router) close_socket(*router);
    if (pub) close_socket(*pub);
  }

  void send_to(const std::string& identity, const std::string& json, const Frames& frames) {
    zmq::multipart_t out;
    out.addstr(identity);
    out.addstr(json);
    for (const Frame& f : frames) out.addmem(f.data(), f.size());
    try {
      if (!out.send(*router, static_cast<int>(zmq::send_flags::dontwait))) ++stats.undeliverable;
    } catch (const zmq::error_t& e) {  // EHOSTUNREACH: the client went away (router_mandatory)
      ++stats.undeliverable;
      log.debug("reply.undeliverable", {{"what", e.what()}});
    }
  }

  void send_error(const std::string& identity, const std::string& id, const proto::Error& error) {
    ++stats.errors;
    send_to(identity, wire::encode(wire::Reply{id, error, {}}), {});
  }

  void evict() {
    const double now = Clock::wall_now();
    while (!cache_order.empty()) {
      auto& [id, at] = cache_order.front();
      auto it = cache.find(id);
      const bool over = cache.size() > options.reply_cache || now - at > options.reply_cache_seconds;
      if (it != cache.end() && !over) break;
      if (it != cache.end() && !it->second.done && now - at < 10 * options.reply_cache_seconds) break;
      if (it != cache.end()) cache.erase(it);
      cache_order.pop_front();
    }
  }

  void finish(const std::string& id, const std::string& type, double t0, proto::Result<wire::Json> result, Frames frames) {
    auto it = cache.find(id);
    if (it == cache.end()) return;
    Cached& c = it->second;
    wire::Reply reply{id, std::nullopt, wire::Json::object()};
    if (result.ok()) reply.body = std::move(result.value());
    else reply.error = result.error();
    const std::string json = wire::encode(reply);
    for (const std::string& w : c.waiters) send_to(w, json, frames);
    c.waiters.clear();
    c.done = true;
    std::size_t bytes = json.size();
    for (const Frame& f : frames) bytes += f.size();
    c.kept = bytes <= options.reply_cache_max_bytes;
    if (c.kept) {
      c.reply = json;
      c.frames = std::move(frames);
    }
    const double ms = (Clock::wall_now() - t0) * 1000.0;
    if (reply.error) {
      ++stats.errors;
      log.info("request.failed", {{"id", id}, {"type", type}, {"code", proto::to_string(reply.error->code)},
                                  {"message", reply.error->message}, {"ms", ms}});
    } else {
      ++stats.requests;
      if (log.enabled(LogLevel::Debug)) log.debug("request", {{"id", id}, {"type", type}, {"ms", ms}});
    }
  }

  void on_message(std::vector<zmq::message_t>& parts) {
    if (parts.size() < 2) {
      ++stats.unanswerable;
      log.warn("request.unanswerable", {{"why", "no message after the routing id"}});
      return;
    }
    const std::string identity = parts[0].to_string();
    const std::string_view text(static_cast<const char*>(parts[1].data()), parts[1].size());
    auto req = wire::parse_request(text, total_size(parts, 1));
    if (!req.ok()) {
      if (auto id = wire::peek_id(text)) {
        log.warn("request.rejected", {{"id", *id}, {"code", proto::to_string(req.error().code)},
                                      {"message", req.error().message}, {"bytes", total_size(parts, 1)}});
        send_error(identity, *id, req.error());
      } else {
        ++stats.unanswerable;
        log.warn("request.unanswerable", {{"why", req.error().message}, {"bytes", total_size(parts, 1)}});
      }
      return;
    }
    const std::string& id = req->id;
    if (auto it = cache.find(id); it != cache.end() && (!it->second.done || it->second.kept)) {
      ++stats.duplicates;
      log.debug("request.retry", {{"id", id}, {"type", req->type}, {"answered", it->second.done}});
      if (it->second.done) send_to(identity, it->second.reply, it->second.frames);
      else it->second.waiters.push_back(identity);
      return;
    }
    auto h = handlers.find(req->type);
    if (h == handlers.end()) {
      const std::string message = wire::find_type(req->type)
                                      ? "'" + req->type + "' is not served by " + options.name
                                      : "unknown message type '" + req->type + "'";
      log.warn("request.rejected", {{"id", id}, {"code", "unknown_type"}, {"message", message}});
      send_error(identity, id, make_error(ErrorCode::UnknownType, message, options.name));
      return;
    }
    const int frames = static_cast<int>(parts.size()) - 2;
    if (h->second.frames >= 0 && frames != h->second.frames) {
      const std::string message = "/: " + req->type + " takes " + std::to_string(h->second.frames) +
                                  " binary frame(s) after the JSON, got " + std::to_string(frames);
      log.warn("request.rejected", {{"id", id}, {"code", "bad_request"}, {"message", message}});
      send_error(identity, id, make_error(ErrorCode::InvalidArgument, message, "wire"));
      return;
    }
    Cached& entry = cache[id];
    entry = Cached{};
    entry.waiters.push_back(identity);
    cache_order.emplace_back(id, Clock::wall_now());
    evict();

    RequestContext ctx{id, req->type, req->from, {}, {}};
    for (std::size_t i = 2; i < parts.size(); ++i) ctx.frames.push_back(to_frame(parts[i]));
    Responder responder;
    responder.state_ = std::make_shared<Responder::State>();
    responder.state_->id = id;
    const double t0 = Clock::wall_now();
    responder.state_->send = [weak = weak_from_this(), id, type = req->type, t0](proto::Result<wire::Json> r, Frames f) {
      if (auto self = weak.lock()) self->finish(id, type, t0, std::move(r), std::move(f));
    };
    // The boundary: nothing a handler throws escapes into the loop, and the caller hears why.
    try {
      h->second.fn(*req, ctx, responder);
    } catch (const std::exception& e) {
      log.error("request.crashed", {{"id", id}, {"type", req->type}, {"what", e.what()}});
      responder.reply(make_error(ErrorCode::Internal, "internal error handling " + req->type + ": " + e.what(), options.name));
    } catch (...) {
      log.error("request.crashed", {{"id", id}, {"type", req->type}});
      responder.reply(make_error(ErrorCode::Internal, "internal error handling " + req->type, options.name));
    }
  }

  void on_readable() {
    std::vector<zmq::message_t> parts;
    for (int i = 0; i < kBatch && receive(*router, parts, log); ++i) on_message(parts);
  }

  std::uint64_t send_event(const std::string& topic, std::string_view type, std::string_view stream, std::uint64_t seq,
                           const wire::Json& body, Frames frames) {
    ++stats.events;
    if (!pub) return seq;
    zmq::multipart_t out;
    out.addstr(topic);
    out.addstr(wire::encode_event(type, options.name, stream, seq, incarnation, loop.now(), body));
    for (Frame& f : frames) out.addmem(f.data(), f.size());
    try {
      (void)out.send(*pub, static_cast<int>(zmq::send_flags::dontwait));
    } catch (const zmq::error_t& e) {
      log.warn("event.send_failed", {{"topic", topic}, {"what", e.what()}});
    }
    return seq;
  }

  void beat(bool stopping) {
    wire::Heartbeat hb;
    hb.node = options.name;
    hb.incarnation = incarnation;
    hb.pid = ::getpid();
    hb.interval = options.heartbeat_interval > 0 ? options.heartbeat_interval : 1.0;
    hb.stopping = stopping;
    for (const auto& [s, n] : sequences) hb.streams.emplace(s, n);
    const std::string stream = wire::heartbeat_topic(options.name);
    send_event(stream, wire::Heartbeat::kType, stream, ++heartbeat_seq, wire::encode(hb), {});
  }

  void schedule_heartbeat() {
    if (options.heartbeat_interval <= 0) return;
    heartbeat_timer = loop.call_after(options.heartbeat_interval * loop.clock().time_scale(), [weak = weak_from_this()] {
      if (auto self = weak.lock()) {
        self->beat(false);
        self->schedule_heartbeat();
      }
    });
  }
};

proto::Result<std::unique_ptr<Node>> Node::create(Loop& loop, NodeOptions options) {
  if (options.name.empty() || options.name.size() > wire::kMaxNameLength)
    return make_error(ErrorCode::InvalidArgument, "a node needs a name of 1 to 128 characters", "runtime");
  auto impl = std::make_shared<Impl>(loop, std::move(options));
  auto& o = impl->options;
  if (!o.requests.empty()) {
    impl->router.emplace(make_socket(SocketRole::Router, o.sockets));
    auto ep = bind_socket(*impl->router, o.requests);
    if (!ep.ok()) return ep.error();
    impl->request_endpoint = ep.value();
  }
  if (!o.events.empty()) {
    impl->pub.emplace(make_socket(SocketRole::Publisher, o.sockets));
    auto ep = bind_socket(*impl->pub, o.events);
    if (!ep.ok()) return ep.error();
    impl->event_endpoint = ep.value();
  }
  std::unique_ptr<Node> node(new Node(std::move(impl)));
  Impl& i = *node->impl_;
  if (i.router)
    i.router_watch = detail::LoopAccess::watch_socket(loop, *i.router, [weak = std::weak_ptr<Impl>(node->impl_)] {
      if (auto self = weak.lock()) self->on_readable();
    });
  node->handle<wire::Ping>([&i](const wire::Ping&, RequestContext&) -> proto::Result<wire::NodeInfo> {
    wire::NodeInfo info;
    info.node = i.options.name;
    info.incarnation = i.incarnation;
    info.pid = ::getpid();
    info.time = i.loop.now();
    info.uptime = Clock::wall_now() - i.started;
    info.time_scale = i.loop.clock().time_scale();
    info.requests = i.request_endpoint;
    info.events = i.event_endpoint;
    for (const auto& [t, h] : i.handlers) info.serves.push_back(t);
    for (const auto& [s, n] : i.sequences) info.streams.emplace(s, n);
    return info;
  });
  i.log.info("node.start", {{"requests", i.request_endpoint}, {"events", i.event_endpoint},
                            {"incarnation", i.incarnation}, {"pid", ::getpid()},
                            {"time_scale", loop.clock().time_scale()}, {"epoch", loop.clock().epoch()}});
  if (i.pub) {
    i.beat(false);
    i.schedule_heartbeat();
  }
  return node;
}

Node::Node(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

Node::~Node() {
  Impl& i = *impl_;
  i.loop.cancel(i.heartbeat_timer);
  if (i.router_watch) i.loop.unwatch(i.router_watch);
  if (i.pub) {
    i.beat(true);
    i.pub->set(zmq::sockopt::linger, 200);  // let the stopping heartbeat leave; then close
    close_socket(*i.pub);
  }
  if (i.router) close_socket(*i.router);
  i.log.info("node.stop", {{"requests", i.stats.requests}, {"errors", i.stats.errors},
                           {"duplicates", i.stats.duplicates}, {"events", i.stats.events}});
}

const std::string& Node::name() const { return impl_->options.name; }
const std::string& Node::incarnation() const { return impl_->incarnation; }
std::string Node::request_endpoint() const { return impl_->request_endpoint; }
std::string Node::event_endpoint() const { return impl_->event_endpoint; }
Loop& Node::loop() const { return impl_->loop; }
const Log& Node::log() const { return impl_->log; }
Log& Node::log() { return impl_->log; }
const NodeStats& Node::stats() const { return impl_->stats; }

void Node::serve(std::string type, int frames, RawHandler handler) {
  impl_->handlers[std::move(type)] = Impl::Handler{frames, std::move(handler)};
}

std::uint64_t Node::publish(std::string_view stream, std::string_view type, std::string_view event,
                            const wire::Json& body, Frames frames) {
  ACTIONPOOL_ASSERT_ON_LOOP(impl_->loop);
  auto it = impl_->sequences.find(stream);
  if (it == impl_->sequences.end()) it = impl_->sequences.emplace(std::string(stream), 0).first;
  return impl_->send_event(wire::topic(stream, event), type, stream, ++it->second, body, std::move(frames));
}

std::uint64_t Node::sequence(std::string_view stream) const {
  auto it = impl_->sequences.find(stream);
  return it == impl_->sequences.end() ? 0 : it->second;
}

void Node::set_sequence(std::string_view stream, std::uint64_t last) {
  auto it = impl_->sequences.find(stream);
  if (it == impl_->sequences.end()) impl_->sequences.emplace(std::string(stream), last);
  else it->second = last;
}

void Node::heartbeat() { impl_->beat(false); }

}  // namespace actionpool::runtime
