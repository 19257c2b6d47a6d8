#pragma once
// A request client (SPEC §4, the zguide's Lazy Pirate, never REQ): a DEALER to one node, any
// number of requests in flight, each with its own id, timeout and bounded retries. When an
// attempt times out the client closes its socket, opens a new one and resends every outstanding
// request with the same id (the node replays its cached reply rather than doing the work twice).
// After the last attempt the call completes with `timeout`; a client closed with calls in flight
// completes them with `unavailable`: a dead peer never hangs a caller. Callbacks run on the
// client's Loop; call() may be called from any thread. SyncClient is the blocking convenience
// for command-line tools.
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/wire/catalog.hpp"
#include "actionpool/proto/wire/envelope.hpp"
#include "actionpool/runtime/frames.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/socket_options.hpp"

namespace actionpool::runtime {

struct ClientOptions {
  std::string name = "client";  // `from` of its requests and the prefix of its request ids
  std::string endpoint;         // the node's ROUTER
  double timeout = 1.0;         // wall seconds per attempt
  int retries = 2;              // resends after the first attempt
  SocketOptions sockets;
};

struct CallOptions {
  std::optional<double> timeout;
  std::optional<int> retries;
  Frames frames;                  // binary frames after the request's JSON
  std::optional<std::string> id;  // the caller's own request id (e.g. one it persisted)
};

struct RawReply {
  proto::wire::Json body;
  Frames frames;
};

// A typed reply with its binary frames, for reply types that have them.
template <class R>
struct WithFrames {
  R body;
  Frames frames;
};
template <class R>
using ReplyOf = std::conditional_t<proto::wire::frames_of<R>() == 0, R, WithFrames<R>>;

class Client {
 public:
  Client(Loop& loop, ClientOptions options);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  using RawDone = std::function<void(proto::Result<RawReply>)>;
  // Returns the request id. done runs once, on the loop.
  std::string call_raw(std::string type, proto::wire::Json body, RawDone done, CallOptions options = {});

  template <proto::wire::RequestMessage T>
  std::string call(const T& request, std::function<void(proto::Result<ReplyOf<typename T::Reply>>)> done,
                   CallOptions options = {}) {
    using R = typename T::Reply;
    return call_raw(std::string(T::kType), proto::wire::encode(request),
                    [done = std::move(done)](proto::Result<RawReply> raw) {
                      if (!raw.ok()) return done(raw.error());
                      auto typed = proto::wire::decode<R>(raw.value().body, "/body");
                      if (!typed.ok()) {
                        proto::Error e = typed.error();
                        e.message = "malformed reply: " + e.message;
                        return done(e);
                      }
                      if constexpr (proto::wire::frames_of<R>() == 0) done(std::move(typed.value()));
                      else done(WithFrames<R>{std::move(typed.value()), std::move(raw.value().frames)});
                    },
                    std::move(options));
  }

  template <proto::wire::RequestMessage T>
  std::future<proto::Result<ReplyOf<typename T::Reply>>> call(const T& request, CallOptions options = {}) {
    using Out = proto::Result<ReplyOf<typename T::Reply>>;
    auto promise = std::make_shared<std::promise<Out>>();
    auto future = promise->get_future();
    call<T>(request, [promise](Out r) { promise->set_value(std::move(r)); }, std::move(options));
    return future;
  }

  const std::string& endpoint() const;
  std::size_t outstanding() const;  // loop thread
  std::uint64_t reconnects() const;  // loop thread

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

// A Client on a loop of its own thread: call() blocks until the reply or the bound.
class SyncClient {
 public:
  explicit SyncClient(ClientOptions options, Clock clock = Clock());
  ~SyncClient();

  template <proto::wire::RequestMessage T>
  proto::Result<ReplyOf<typename T::Reply>> call(const T& request, CallOptions options = {}) {
    return client_->call<T>(request, std::move(options)).get();
  }
  proto::Result<RawReply> call_raw(std::string type, proto::wire::Json body, CallOptions options = {});
  Loop& loop() { return loop_; }
  Client& client() { return *client_; }  // on its loop (call_on_loop)

 private:
  Loop loop_;
  std::unique_ptr<Client> client_;
  std::thread thread_;
};

}  // namespace actionpool::runtime
