// Subscriptions that survive late joining and lost events (the Clone pattern) against a
// publisher in another process: a late subscriber ends with the same state as an early one; a
// dropped sequence of events, a lost tail and a restarted publisher are each repaired by a
// snapshot; heartbeats mark a killed peer dead; SIGTERM stops a node cleanly.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <set>
#include <sys/wait.h>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/liveness.hpp"
#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "child_process.hpp"
#include "peer.hpp"
#include "kv_service.hpp"

namespace wire = actionpool::proto::wire;
namespace runtime = actionpool::runtime;
namespace kv = actionpool::test::kv;
using actionpool::test::ChildProcess;
using actionpool::test::Peer;
using actionpool::test::KvReplica;
using actionpool::test::run_until;

namespace {


runtime::SubscriptionOptions kv_subscription(const std::string& events, const std::string& requests) {
  runtime::SubscriptionOptions o;
  o.name = "sub";
  o.events = events;
  o.requests = requests;
  o.stream = std::string(kv::kStream);
  o.snapshot_type = std::string(kv::State::kType);
  o.snapshot_timeout = 1.0;
  o.retry_delay = 0.05;
  return o;
}

// Sits between a publisher and its subscribers and drops the events of `stream` whose sequence
// numbers are in `drop`: a lossy network, made exact.
class DroppingForwarder {
 public:
  DroppingForwarder(const std::string& upstream, std::string stream, std::set<std::uint64_t> drop)
      : stream_(std::move(stream)), drop_(std::move(drop)), in_(ctx_, zmq::socket_type::sub), out_(ctx_, zmq::socket_type::pub) {
    in_.set(zmq::sockopt::linger, 0);
    out_.set(zmq::sockopt::linger, 0);
    in_.set(zmq::sockopt::subscribe, "");
    in_.connect(upstream);
    out_.bind("tcp://127.0.0.1:*");
    endpoint_ = out_.get(zmq::sockopt::last_endpoint);
    thread_ = std::thread([this] { run(); });
  }
  ~DroppingForwarder() {
    stop_ = true;
    thread_.join();
  }
  const std::string& endpoint() const { return endpoint_; }
  int dropped() const { return dropped_; }
  int heartbeats() const { return heartbeats_; }

 private:
  void run() {
    while (!stop_) {
      zmq::pollitem_t item{in_.handle(), 0, ZMQ_POLLIN, 0};
      if (zmq::poll(&item, 1, std::chrono::milliseconds(10)) <= 0) continue;
      zmq::multipart_t m(in_);
      const std::string topic = m.peekstr(0);
      if (topic.rfind("hb.", 0) == 0) ++heartbeats_;
      auto ev = wire::parse_event(m.peekstr(1), m.size());
      if (ev.ok() && ev->stream == stream_ && drop_.count(ev->seq)) {
        ++dropped_;
        continue;
      }
      m.send(out_);
    }
  }
  std::string stream_;
  std::set<std::uint64_t> drop_;
  zmq::context_t ctx_;
  zmq::socket_t in_, out_;
  std::string endpoint_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> dropped_{0}, heartbeats_{0};
};

std::map<std::string, std::int64_t> peer_values(runtime::SyncClient& c, std::uint64_t* seq = nullptr) {
  auto s = c.call(kv::State{});
  REQUIRE(s.ok());
  if (seq) *seq = s->position.seq;
  return s->values;
}

runtime::ClientOptions client_of(const std::string& endpoint) {
  runtime::ClientOptions o;
  o.name = "t";
  o.endpoint = endpoint;
  o.timeout = 5.0;
  o.retries = 0;
  return o;
}

}  // namespace

TEST_CASE("a late subscriber ends with the same state as an early one") {
  Peer peer;
  runtime::SyncClient client(client_of(peer.requests));
  runtime::Loop loop;
  KvReplica early_state;
  runtime::Subscription early(loop, kv_subscription(peer.events, peer.requests), early_state);
  REQUIRE(run_until(loop, [&] { return early.synced(); }));
  for (int i = 0; i < 10; ++i) REQUIRE(client.call(kv::Set{"k" + std::to_string(i), i}).ok());

  KvReplica late_state;
  runtime::Subscription late(loop, kv_subscription(peer.events, peer.requests), late_state);
  for (int i = 5; i < 15; ++i) REQUIRE(client.call(kv::Set{"k" + std::to_string(i), 100 + i}).ok());

  std::uint64_t seq = 0;
  const auto truth = peer_values(client, &seq);
  CHECK(seq == 20);
  REQUIRE(run_until(loop, [&] { return early.position() == seq && late.position() == seq && late.synced(); }));
  CHECK(early_state.values == truth);
  CHECK(late_state.values == truth);
  CHECK(early.stats().applied == 20);        // every event, in order
  CHECK(late.stats().snapshots >= 1);
  CHECK(late_state.applied < 20);            // it joined late: the snapshot brought the rest
  CHECK(late.incarnation() == early.incarnation());
}

TEST_CASE("a dropped sequence of events, and a lost tail, are recovered by a snapshot") {
  Peer peer;
  runtime::SyncClient client(client_of(peer.requests));
  // Events 4, 5, 6 and the last one (12) never reach the subscriber.
  DroppingForwarder lossy(peer.events, std::string(kv::kStream), {4, 5, 6, 12});
  runtime::Loop loop;
  KvReplica state;
  runtime::Subscription sub(loop, kv_subscription(lossy.endpoint(), peer.requests), state);
  // The forwarder and the subscriber are connected once heartbeats come through.
  REQUIRE(run_until(loop, [&] { return sub.synced() && lossy.heartbeats() > 1; }));
  // 7 shows the gap after 3.
  for (int i = 1; i <= 8; ++i) REQUIRE(client.call(kv::Set{"k" + std::to_string(i % 5), i}).ok());
  REQUIRE(run_until(loop, [&] { return sub.synced() && sub.position() == 8; }));
  CHECK(state.values == peer_values(client));
  CHECK(sub.stats().gaps == 1);
  CHECK(sub.stats().snapshots == 2);
  // Nothing follows the lost 12: only the heartbeat, which names the stream's last sequence, tells.
  for (int i = 9; i <= 12; ++i) REQUIRE(client.call(kv::Set{"k" + std::to_string(i % 5), i}).ok());
  std::uint64_t seq = 0;
  const auto truth = peer_values(client, &seq);
  REQUIRE(seq == 12);
  REQUIRE(run_until(loop, [&] { return sub.synced() && sub.position() == 12; }));
  CHECK(state.values == truth);
  CHECK(lossy.dropped() == 4);
  CHECK(sub.stats().gaps == 2);
  CHECK(sub.stats().snapshots == 3);
}

TEST_CASE("a restarted publisher (new incarnation) is followed from its new snapshot") {
  Peer first;
  runtime::SyncClient c1(client_of(first.requests));
  REQUIRE(c1.call(kv::Set{"old", 1}).ok());
  runtime::Loop loop;
  KvReplica state;
  runtime::Subscription sub(loop, kv_subscription(first.events, first.requests), state);
  REQUIRE(run_until(loop, [&] { return sub.synced() && state.values.count("old"); }));
  const std::string inc1 = sub.incarnation();
  first.process->signal(SIGKILL);
  REQUIRE(first.process->wait(5).has_value());
  // The same endpoints, a new process: its sequence starts again at 1.
  Peer second({"--requests", first.requests, "--events", first.events});
  runtime::SyncClient c2(client_of(second.requests));
  REQUIRE(c2.call(kv::Set{"new", 2}).ok());
  REQUIRE(run_until(loop, [&] { return sub.synced() && sub.incarnation() != inc1 && state.values.count("new"); }));
  CHECK(state.values == peer_values(c2));
  CHECK_FALSE(state.values.count("old"));
  CHECK(sub.stats().restarts >= 1);
}

TEST_CASE("heartbeats mark a killed peer dead, and the others stay alive") {
  Peer a({"--name", "alpha"}), b({"--name", "beta"});
  runtime::Loop loop;
  runtime::LivenessOptions lo;
  lo.dead_after = 10;  // 1 s of silence at 0.1 s heartbeats: a loaded test box does not flap
  runtime::Liveness live(loop, lo);
  live.watch(a.events, "alpha");
  live.watch(b.events, "beta");
  CHECK_FALSE(live.peer("alpha")->alive);  // listed, not heard yet
  REQUIRE(run_until(loop, [&] { return live.peer("alpha")->alive && live.peer("beta")->alive; }));
  CHECK(live.peer("alpha")->pid == a.process->pid());
  std::vector<std::string> changes;
  live.on_change([&](const runtime::PeerStatus& p) { changes.push_back(p.node + (p.alive ? " alive" : " dead")); });
  a.process->signal(SIGKILL);
  const double killed = runtime::Clock::wall_now();
  REQUIRE(run_until(loop, [&] { return !live.peer("alpha")->alive; }, 5));
  const double noticed = runtime::Clock::wall_now() - killed;
  CHECK(noticed >= 0.9);  // not before its 10 intervals of silence …
  CHECK(noticed < 3.0);   // … and soon after
  CHECK_FALSE(live.peer("alpha")->stopped);  // it went silent; it did not say goodbye
  CHECK(live.peer("beta")->alive);
  CHECK(std::count(changes.begin(), changes.end(), "alpha dead") == 1);
}

TEST_CASE("SIGTERM stops a node cleanly: exit 0, a last heartbeat saying so, the port released") {
  Peer peer;
  runtime::Loop loop;
  runtime::Liveness live(loop);
  live.watch(peer.events, "peer");
  REQUIRE(run_until(loop, [&] { return live.peer("peer")->alive; }));
  peer.process->signal(SIGTERM);
  auto status = peer.process->wait(5);
  REQUIRE(status.has_value());
  CHECK(WIFEXITED(*status));
  CHECK(WEXITSTATUS(*status) == 0);
  REQUIRE(run_until(loop, [&] { return live.peer("peer")->stopped; }, 2));
  CHECK_FALSE(live.peer("peer")->alive);
  // Nothing holds its endpoint any more.
  runtime::NodeOptions again;
  again.name = "again";
  again.requests = peer.requests;
  again.events = peer.events;
  auto node = runtime::Node::create(loop, again);
  CHECK_MESSAGE(node.ok(), (node.ok() ? "" : node.error().message));
}
