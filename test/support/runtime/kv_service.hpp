#pragma once
// A small service for the runtime's tests and benchmarks: a key → value store on a Node, with
// typed requests, a stream of change events ("test.kv") and its snapshot, built exactly as the
// real services are built on the runtime. KvReplica is its subscriber-side copy. Used in-process
// and by the runtime_test_peer binary (the peer in another process).
#include <chrono>
#include <future>
#include <thread>
#include <map>
#include <stdexcept>
#include <string>

#include "actionpool/proto/wire/common.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/subscription.hpp"

namespace actionpool::test {

namespace kv {

namespace wire = proto::wire;
using wire::field;

inline constexpr std::string_view kStream = "test.kv";
inline constexpr wire::Limits kKey = wire::length(1, 64);
inline constexpr wire::Limits kValue = wire::between(0, 1000000);

struct Set {
  static constexpr std::string_view kType = "test.set";
  using Reply = wire::Empty;
  std::string key;
  std::int64_t value = 0;
  static constexpr auto fields() { return std::tuple{field("key", &Set::key, kKey), field("value", &Set::value, kValue)}; }
};

struct ValueReply {
  std::int64_t value = 0;
  static constexpr auto fields() { return std::tuple{field("value", &ValueReply::value)}; }
};

struct Get {
  static constexpr std::string_view kType = "test.get";
  using Reply = ValueReply;
  std::string key;
  static constexpr auto fields() { return std::tuple{field("key", &Get::key, kKey)}; }
};

struct Echo {
  static constexpr std::string_view kType = "test.echo";
  using Reply = Echo;
  std::string text;
  static constexpr auto fields() { return std::tuple{field("text", &Echo::text)}; }
};

// Answers after `ms` milliseconds of robot time; the reply says how often it was executed.
struct Slow {
  static constexpr std::string_view kType = "test.slow";
  struct Reply {
    std::int64_t executions = 0;
    static constexpr auto fields() { return std::tuple{field("executions", &Reply::executions)}; }
  };
  std::int64_t ms = 0;
  static constexpr auto fields() { return std::tuple{field("ms", &Slow::ms, wire::between(0, 60000))}; }
};

struct Counters {
  std::int64_t sets = 0;
  std::int64_t slows = 0;
  static constexpr auto fields() { return std::tuple{field("sets", &Counters::sets), field("slows", &Counters::slows)}; }
};
struct Count {
  static constexpr std::string_view kType = "test.count";
  using Reply = Counters;
  static constexpr auto fields() { return std::tuple{}; }
};

// A handler that throws: the node's boundary must answer `internal` and keep going.
struct Boom {
  static constexpr std::string_view kType = "test.boom";
  using Reply = wire::Empty;
  static constexpr auto fields() { return std::tuple{}; }
};

// One binary frame in, the same bytes back.
struct BlobInfo {
  static constexpr int kFrames = 1;
  std::uint64_t bytes = 0;
  static constexpr auto fields() { return std::tuple{field("bytes", &BlobInfo::bytes)}; }
};
struct Blob {
  static constexpr std::string_view kType = "test.blob";
  static constexpr int kFrames = 1;
  using Reply = BlobInfo;
  static constexpr auto fields() { return std::tuple{}; }
};

// Publishes `count` change events as fast as it can (the bus benchmark), then answers.
struct Burst {
  static constexpr std::string_view kType = "test.burst";
  struct Reply {
    std::uint64_t last_seq = 0;
    static constexpr auto fields() { return std::tuple{field("last_seq", &Reply::last_seq)}; }
  };
  std::int64_t count = 0;
  static constexpr auto fields() { return std::tuple{field("count", &Burst::count, wire::between(1, 100000000))}; }
};

struct KvState {
  wire::StreamPosition position;
  std::map<std::string, std::int64_t> values;
  static constexpr auto fields() {
    return std::tuple{field("position", &KvState::position), field("values", &KvState::values)};
  }
};
struct State {
  static constexpr std::string_view kType = "test.state";
  using Reply = KvState;
  static constexpr auto fields() { return std::tuple{}; }
};

struct Changed {
  static constexpr std::string_view kType = "test.changed";
  static constexpr std::string_view kEvent = "changed";
  std::string key;
  std::int64_t value = 0;
  static constexpr auto fields() { return std::tuple{field("key", &Changed::key), field("value", &Changed::value)}; }
};

}  // namespace kv

// The service: its state is owned by the node's loop.
class KvService {
 public:
  explicit KvService(runtime::Node& node) : node_(node) {
    node.handle<kv::Set>([this](const kv::Set& s, runtime::RequestContext&) -> proto::Result<proto::wire::Empty> {
      set(s.key, s.value);
      return proto::wire::Empty{};
    });
    node.handle<kv::Get>([this](const kv::Get& g, runtime::RequestContext&) -> proto::Result<kv::ValueReply> {
      auto it = values_.find(g.key);
      if (it == values_.end()) return proto::make_error(proto::ErrorCode::NotFound, "no key '" + g.key + "'", "kv");
      return kv::ValueReply{it->second};
    });
    node.handle<kv::Echo>([](const kv::Echo& e, runtime::RequestContext&) -> proto::Result<kv::Echo> { return e; });
    node.handle_async<kv::Slow>([this](const kv::Slow& s, runtime::RequestContext&, runtime::Responder r) {
      const std::int64_t n = ++counters_.slows;
      node_.loop().call_after(static_cast<double>(s.ms) / 1000.0, [r, n] { r.reply_typed(proto::Result<kv::Slow::Reply>(kv::Slow::Reply{n})); });
    });
    node.handle<kv::Count>([this](const kv::Count&, runtime::RequestContext&) -> proto::Result<kv::Counters> { return counters_; });
    node.handle<kv::Boom>([](const kv::Boom&, runtime::RequestContext&) -> proto::Result<proto::wire::Empty> {
      throw std::runtime_error("boom");
    });
    node.handle<kv::Blob>([](const kv::Blob&, runtime::RequestContext& ctx) -> proto::Result<kv::BlobInfo> {
      kv::BlobInfo info{ctx.frames.at(0).size()};
      ctx.reply_frames = ctx.frames;
      return info;
    });
    node.handle<kv::Burst>([this](const kv::Burst& b, runtime::RequestContext&) -> proto::Result<kv::Burst::Reply> {
      for (std::int64_t i = 0; i < b.count; ++i) set("k" + std::to_string(i % 1000), i % 1000000);
      return kv::Burst::Reply{node_.sequence(kv::kStream)};
    });
    node.handle_snapshot<kv::State>(std::string(kv::kStream), [this](const kv::State&, runtime::RequestContext&) -> proto::Result<kv::KvState> {
      kv::KvState s;
      s.values = values_;
      return s;
    });
  }

  void set(const std::string& key, std::int64_t value) {
    ACTIONPOOL_ASSERT_ON_LOOP(node_.loop());
    ++counters_.sets;
    values_[key] = value;
    node_.publish(kv::kStream, kv::Changed{key, value});
  }
  const std::map<std::string, std::int64_t>& values() const { return values_; }

 private:
  runtime::Node& node_;
  std::map<std::string, std::int64_t> values_;
  kv::Counters counters_;
};

// The subscriber's copy.
class KvReplica final : public runtime::Replica {
 public:
  proto::Status load(const proto::wire::Json& snapshot) override {
    auto s = proto::wire::decode<kv::KvState>(snapshot, "/body");
    if (!s.ok()) return s.error();
    values = s->values;
    ++loads;
    return {};
  }
  void apply(const runtime::ReceivedEvent& event) override {
    auto c = proto::wire::decode<kv::Changed>(event.event.body, "/body");
    if (!c.ok()) return;
    values[c->key] = c->value;
    ++applied;
  }
  std::map<std::string, std::int64_t> values;
  int loads = 0;
  int applied = 0;
};

// Runs `loop` on this thread until pred() holds or `timeout` wall seconds pass; returns pred().
inline bool run_until(runtime::Loop& loop, const std::function<bool()>& pred, double timeout = 10.0) {
  if (pred()) return true;
  const double deadline = runtime::Clock::wall_now() + timeout;
  std::function<void()> check;
  bool done = false;
  hal::EventLoop::TimerId timer = 0;
  check = [&] {
    if (pred() || runtime::Clock::wall_now() > deadline) {
      done = true;
      loop.stop();
      return;
    }
    timer = loop.call_after(0.001 * loop.clock().time_scale(), check);
  };
  timer = loop.post(check);
  loop.run();
  if (!done) loop.cancel(timer);
  loop.cancel(timer);
  return pred();
}

// A loop running on a thread of its own (started: its thread owns it); stopped and joined at the end.
class LoopThread {
 public:
  explicit LoopThread(runtime::Loop& loop) : loop_(loop) {
    std::promise<void> running;
    auto started = running.get_future();
    loop_.post([&running] { running.set_value(); });
    thread_ = std::thread([this] { loop_.run(); });
    started.wait();
  }
  ~LoopThread() {
    loop_.stop();
    thread_.join();
  }
  LoopThread(const LoopThread&) = delete;
  LoopThread& operator=(const LoopThread&) = delete;

 private:
  runtime::Loop& loop_;
  std::thread thread_;
};

}  // namespace actionpool::test
