#pragma once
// A service's node (SPEC §4): a ROUTER for requests and a PUB for events on configured endpoints,
// served by its Loop. One small handler per request type, registered by type name; decoding,
// errors and the reply envelope are the node's, so a handler sees a typed request and returns a
// typed reply or an error. The node's boundary catches everything: a malformed message, an
// unknown type, another version, a message over the size limit, a handler that throws — each
// gets an error reply (when its id can be read) and nothing else happens. Replies are kept by
// request id for a while, so a client's retry of the same id (Lazy Pirate) gets the same reply
// instead of doing the work twice. Events carry a sequence number per stream; a heartbeat on
// "hb.<node>" every interval names the last one of each stream. Loop thread only.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/wire/catalog.hpp"
#include "actionpool/proto/wire/common.hpp"
#include "actionpool/proto/wire/envelope.hpp"
#include "actionpool/runtime/frames.hpp"
#include "actionpool/runtime/log.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/socket_options.hpp"

namespace actionpool::runtime {

struct NodeOptions {
  std::string name;               // "pool.base", "worldmodel", …: `from` of its messages
  std::string requests;           // ROUTER bind endpoint, e.g. "tcp://127.0.0.1:*", "inproc://pool.base"; "" = none
  std::string events;             // PUB bind endpoint; "" = none
  double heartbeat_interval = 1;  // wall seconds; 0 = no heartbeats
  std::size_t reply_cache = 4096;          // replies kept for retries …
  double reply_cache_seconds = 60;         // … at most this long (wall)
  std::size_t reply_cache_max_bytes = 64 << 10;  // bigger replies (snapshots) are recomputed on a retry
  SocketOptions sockets;
};

// What a handler knows about the request besides its body.
struct RequestContext {
  std::string id;
  std::string type;
  std::string from;
  Frames frames;        // binary frames after the request's JSON
  Frames reply_frames;  // a synchronous handler's binary frames for its reply
};

// Answers one request, once, on the loop thread (a copy may be kept to answer later).
class Responder {
 public:
  void reply(proto::Result<proto::wire::Json> body, Frames frames = {}) const;
  template <class R>
  void reply_typed(const proto::Result<R>& result, Frames frames = {}) const {
    if (result.ok()) reply(proto::wire::encode(result.value()), std::move(frames));
    else reply(result.error());
  }
  bool replied() const;
  const std::string& id() const;

 private:
  friend class Node;
  struct State;
  std::shared_ptr<State> state_;
};

struct NodeStats {
  std::uint64_t requests = 0;       // answered by a handler
  std::uint64_t errors = 0;         // error replies, boundary ones included
  std::uint64_t duplicates = 0;     // retries answered from the reply cache (or joined to a pending one)
  std::uint64_t unanswerable = 0;   // messages without a readable id (dropped, logged)
  std::uint64_t undeliverable = 0;  // replies whose client had gone
  std::uint64_t events = 0;
};

class Node {
 public:
  // Binds the endpoints; an endpoint that cannot be bound is an `unavailable` error naming it.
  static proto::Result<std::unique_ptr<Node>> create(Loop& loop, NodeOptions options);
  ~Node();  // a last heartbeat with stopping = true, then the sockets close
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const;
  const std::string& incarnation() const;  // new on every start; events and snapshots carry it
  std::string request_endpoint() const;    // as bound (ZMQ_LAST_ENDPOINT): the real port
  std::string event_endpoint() const;
  Loop& loop() const;
  const Log& log() const;
  Log& log();
  const NodeStats& stats() const;

  // ---- requests --------------------------------------------------------------------------
  // Raw: the handler gets the request (body not yet decoded) and a Responder.
  using RawHandler = std::function<void(const proto::wire::Request&, RequestContext&, Responder)>;
  void serve(std::string type, int frames, RawHandler handler);

  // Typed, synchronous: f(const T&, RequestContext&) -> proto::Result<typename T::Reply>.
  template <proto::wire::RequestMessage T, class F>
  void handle(F f) {
    serve(std::string(T::kType), proto::wire::frames_of<T>(),
          [f = std::move(f)](const proto::wire::Request& req, RequestContext& ctx, Responder r) mutable {
            auto msg = proto::wire::decode<T>(req.body, "/body");
            if (!msg.ok()) return r.reply(msg.error());
            proto::Result<typename T::Reply> result = f(msg.value(), ctx);
            r.reply_typed(result, std::move(ctx.reply_frames));
          });
  }
  // Typed, asynchronous: f(const T&, RequestContext&, Responder) answers when it can.
  template <proto::wire::RequestMessage T, class F>
  void handle_async(F f) {
    serve(std::string(T::kType), proto::wire::frames_of<T>(),
          [f = std::move(f)](const proto::wire::Request& req, RequestContext& ctx, Responder r) mutable {
            auto msg = proto::wire::decode<T>(req.body, "/body");
            if (!msg.ok()) return r.reply(msg.error());
            f(msg.value(), ctx, std::move(r));
          });
  }
  // A `*.state` snapshot of `stream` (Clone pattern): f(const T&, RequestContext&) ->
  // Result<Reply> without its position; the node fills in the stream's current sequence number
  // and the incarnation, so the snapshot and the event stream agree by construction.
  template <proto::wire::RequestMessage T, class F>
  void handle_snapshot(std::string stream, F f) {
    handle<T>([this, stream = std::move(stream), f = std::move(f)](const T& req, RequestContext& ctx) mutable
              -> proto::Result<typename T::Reply> {
      proto::Result<typename T::Reply> r = f(req, ctx);
      if (r.ok()) r.value().position = proto::wire::StreamPosition{stream, sequence(stream), incarnation()};
      return r;
    });
  }

  // ---- events ----------------------------------------------------------------------------
  // Publishes on topic "<stream>.<event>" with the stream's next sequence number; returns it.
  // Never blocks: a subscriber too slow for the high-water mark loses events and sees the gap.
  std::uint64_t publish(std::string_view stream, std::string_view type, std::string_view event,
                        const proto::wire::Json& body, Frames frames = {});
  template <proto::wire::EventMessage T>
  std::uint64_t publish(std::string_view stream, const T& body, Frames frames = {}) {
    return publish(stream, T::kType, T::kEvent, proto::wire::encode(body), std::move(frames));
  }
  std::uint64_t sequence(std::string_view stream) const;  // the last published; 0 = none yet
  // Continue a stream from an outside sequence (the world model's change numbers): the next
  // event gets last + 1.
  void set_sequence(std::string_view stream, std::uint64_t last);
  // Publish a heartbeat now (also every heartbeat_interval).
  void heartbeat();

 private:
  struct Impl;
  explicit Node(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;  // shared with late Responders, which check it is still there
};

}  // namespace actionpool::runtime
