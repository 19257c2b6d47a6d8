#include "actionpool/runtime/client.hpp"

#include <atomic>
#include <map>

#include "actionpool/runtime/log.hpp"
#include "sockets.hpp"

namespace actionpool::runtime {

namespace wire = proto::wire;
using proto::ErrorCode;
using proto::make_error;

namespace {

std::string ms_text(double seconds) { return std::to_string(static_cast<long long>(seconds * 1000.0 + 0.5)); }

}  // namespace

struct Client::Impl : std::enable_shared_from_this<Client::Impl> {
  Loop& loop;
  ClientOptions options;
  Log log;
  std::string id_prefix;
  std::atomic<std::uint64_t> counter{0};
  std::optional<zmq::socket_t> socket;
  Loop::WatchId watch = 0;
  std::optional<proto::Error> broken;  // the endpoint cannot be connected at all
  std::uint64_t reconnects = 0;
  double last_reconnect = 0;

  struct Pending {
    std::string type;
    std::string json;
    Frames frames;
    RawDone done;
    int attempt = 1;
    int attempts = 1;
    double timeout = 1;
    hal::EventLoop::TimerId timer = 0;
  };
  std::map<std::string, Pending> pending;

  Impl(Loop& l, ClientOptions o)
      : loop(l), options(std::move(o)), log(options.name), id_prefix(options.name + "-" + random_hex(8) + "-") {}

  void open() {
    socket.emplace(make_socket(SocketRole::Dealer, options.sockets));
    try {
      socket->connect(options.endpoint);
    } catch (const zmq::error_t& e) {
      broken = make_error(ErrorCode::Unavailable, "cannot connect to '" + options.endpoint + "': " + e.what(), options.name);
      close_socket(*socket);
      socket.reset();
      return;
    }
    watch = detail::LoopAccess::watch_socket(loop, *socket, [weak = weak_from_this()] {
      if (auto self = weak.lock()) self->on_readable();
    });
  }

  void close() {
    if (watch) loop.unwatch(watch);
    watch = 0;
    if (socket) close_socket(*socket);
    socket.reset();
  }

  void send(const Pending& p) {
    if (!socket) return;
    zmq::multipart_t out;
    out.addstr(p.json);
    for (const Frame& f : p.frames) out.addmem(f.data(), f.size());
    try {
      (void)out.send(*socket, static_cast<int>(zmq::send_flags::dontwait));  // at the HWM: the retry resends
    } catch (const zmq::error_t& e) {
      log.warn("client.send_failed", {{"endpoint", options.endpoint}, {"what", e.what()}});
    }
  }

  // Lazy Pirate: a fresh socket (no stale queue, a new connection) and everything resent.
  void reconnect() {
    const double now = Clock::wall_now();
    if (now - last_reconnect < options.timeout / 2) return;  // several timeouts at once: one reconnect
    last_reconnect = now;
    ++reconnects;
    close();
    open();
    for (const auto& [id, p] : pending) send(p);
  }

  void arm(const std::string& id, Pending& p) {
    p.timer = loop.call_after(p.timeout * loop.clock().time_scale(), [weak = weak_from_this(), id] {
      if (auto self = weak.lock()) self->on_timeout(id);
    });
  }

  void on_timeout(const std::string& id) {
    auto it = pending.find(id);
    if (it == pending.end()) return;
    Pending& p = it->second;
    if (p.attempt < p.attempts) {
      ++p.attempt;
      log.debug("request.retry", {{"id", id}, {"type", p.type}, {"attempt", p.attempt}, {"endpoint", options.endpoint}});
      const double before = last_reconnect;
      reconnect();
      if (last_reconnect == before) send(p);  // reconnected moments ago for another request
      arm(id, p);
      return;
    }
    RawDone done = std::move(p.done);
    const std::string message = "no reply from " + options.endpoint + " to " + p.type + " (request " + id + ") after " +
                                std::to_string(p.attempts) + " attempt(s) of " + ms_text(p.timeout) + " ms";
    pending.erase(it);
    log.warn("request.timeout", {{"id", id}, {"message", message}});
    done(make_error(ErrorCode::Timeout, message, options.name));
  }

  void on_readable() {
    std::vector<zmq::message_t> parts;
    for (int i = 0; i < 256 && socket && receive(*socket, parts, log); ++i) {
      if (parts.empty()) continue;
      const std::string_view text(static_cast<const char*>(parts[0].data()), parts[0].size());
      auto reply = wire::parse_reply(text, total_size(parts));
      if (!reply.ok()) {
        // A reply we cannot read still ends its call, if its id can be found.
        auto id = wire::peek_id(text);
        log.warn("reply.malformed", {{"endpoint", options.endpoint}, {"message", reply.error().message}});
        if (id) complete(*id, reply.error());
        continue;
      }
      Frames frames;
      for (std::size_t k = 1; k < parts.size(); ++k) frames.push_back(to_frame(parts[k]));
      if (reply->ok()) complete(reply->id, RawReply{std::move(reply->body), std::move(frames)});
      else complete(reply->id, *reply->error);
    }
  }

  void complete(const std::string& id, proto::Result<RawReply> result) {
    auto it = pending.find(id);
    if (it == pending.end()) return;  // a late answer to an attempt already answered or given up
    loop.cancel(it->second.timer);
    RawDone done = std::move(it->second.done);
    pending.erase(it);
    done(std::move(result));
  }

  void start(std::string id, std::string type, wire::Json body, RawDone done, CallOptions options_) {
    if (broken) return done(*broken);
    if (pending.count(id)) return done(make_error(ErrorCode::Conflict, "request id '" + id + "' is already in flight", options.name));
    Pending p;
    p.type = type;
    p.json = wire::encode(wire::Request{id, std::move(type), options.name, std::move(body)});
    p.frames = std::move(options_.frames);
    p.done = std::move(done);
    p.timeout = options_.timeout.value_or(options.timeout);
    p.attempts = 1 + std::max(0, options_.retries.value_or(options.retries));
    auto [it, inserted] = pending.emplace(id, std::move(p));
    send(it->second);
    arm(id, it->second);
  }
};

Client::Client(Loop& loop, ClientOptions options) : impl_(std::make_shared<Impl>(loop, std::move(options))) {
  impl_->open();
}

Client::~Client() {
  impl_->close();
  auto pending = std::move(impl_->pending);
  impl_->pending.clear();
  for (auto& [id, p] : pending) {
    impl_->loop.cancel(p.timer);
    p.done(make_error(ErrorCode::Unavailable, "client closed before a reply to " + p.type + " (request " + id + ")",
                      impl_->options.name));
  }
}

std::string Client::call_raw(std::string type, wire::Json body, RawDone done, CallOptions options) {
  std::string id = options.id ? *options.id : impl_->id_prefix + std::to_string(++impl_->counter);
  if (impl_->loop.on_loop_thread()) {
    impl_->start(id, std::move(type), std::move(body), std::move(done), std::move(options));
  } else {
    impl_->loop.post([weak = std::weak_ptr<Impl>(impl_), id, type = std::move(type), body = std::move(body),
                      done = std::move(done), options = std::move(options)]() mutable {
      if (auto self = weak.lock()) self->start(id, std::move(type), std::move(body), std::move(done), std::move(options));
      else done(make_error(ErrorCode::Unavailable, "client closed before the request was sent", "client"));
    });
  }
  return id;
}

const std::string& Client::endpoint() const { return impl_->options.endpoint; }
std::size_t Client::outstanding() const { return impl_->pending.size(); }
std::uint64_t Client::reconnects() const { return impl_->reconnects; }

SyncClient::SyncClient(ClientOptions options, Clock clock) : loop_(clock) {
  client_ = std::make_unique<Client>(loop_, std::move(options));
  thread_ = std::thread([this] { loop_.run(); });
}

SyncClient::~SyncClient() {
  call_on_loop(loop_, [this] { client_.reset(); }).wait();
  loop_.stop();
  thread_.join();
}

proto::Result<RawReply> SyncClient::call_raw(std::string type, wire::Json body, CallOptions options) {
  auto promise = std::make_shared<std::promise<proto::Result<RawReply>>>();
  auto future = promise->get_future();
  client_->call_raw(std::move(type), std::move(body), [promise](proto::Result<RawReply> r) { promise->set_value(std::move(r)); },
                    std::move(options));
  return future.get();
}

}  // namespace actionpool::runtime
