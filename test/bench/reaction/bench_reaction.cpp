// reaction (issue 13 §10): from a world-model change acknowledged by the worldmodel service to the
// decision arriving at the pool, through the listener, over real sockets between processes:
// actionpool-worldmodel and actionpool-listener run as processes on ipc://; this benchmark
// moves a human close to the robot (wm.update) and times the listener's pool.apply_response
// arriving at a pool stand-in (a Node here; S1's pool service and its `selected` event are not on
// this branch), then moves it away so the EL re-arms, n times.
//   reaction p50_ms=<x> p99_ms=<y> n=<n>                 ack of the write -> apply_response at the pool
//   reaction_from_write p50_ms=<x> p99_ms=<y> n=<n>      the write sent -> apply_response at the pool
//   reaction_from_event p50_ms=<x> p99_ms=<y> n=<n>      the wm.object.updated event here -> apply_response
//                                                        (the listener's own share: receive, evaluate, send)
//   wm_update_ack p50_ms=<x> p99_ms=<y> n=<n>            the write sent -> its ack (a durable commit)
// and the histogram of the first. The worldmodel publishes a change before it acknowledges the
// write, so the decision can arrive before the ack: those samples count as 0 ms (and are counted).
// Database: $DATABASE_URL, else a private cluster of its own. Usage: bench_reaction [n]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "kv_service.hpp"
#include "pg_cluster.hpp"
#include "stack.hpp"

namespace wire = actionpool::proto::wire;
namespace wm = actionpool::proto::wire::wm;
namespace lw = actionpool::proto::wire::listener;
namespace pw = actionpool::proto::wire::pool;
namespace runtime = actionpool::runtime;
using actionpool::test::run_until;

namespace {

double steady_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

void print(const char* name, const std::vector<double>& v) {
  std::printf("%s p50_ms=%.3f p99_ms=%.3f n=%zu\n", name, quantile(v, 0.5), quantile(v, 0.99), v.size());
}

class LatestValues final : public runtime::Replica {
 public:
  actionpool::proto::Status load(const wire::Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& e) override {
    if (e.event.type == lw::ElValue::kType) last = wire::decode<lw::ElValue>(e.event.body)->value;
  }
  std::optional<double> last;
};

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "bench_reaction: %s\n", why.c_str());
  std::exit(1);
}

// When this process saw the world model's change event that moved the human close.
class ChangeTimes final : public runtime::Replica {
 public:
  actionpool::proto::Status load(const wire::Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& e) override {
    auto c = wire::decode<wm::ObjectChange>(e.event.body);
    if (c.ok() && c->object && c->object->place.x < 1) close = steady_ms();
  }
  std::optional<double> close;
};

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 300;
  std::optional<actionpool::test::PrivateCluster> cluster;
  std::string url;
  if (const char* env = std::getenv("DATABASE_URL")) url = env;
  if (url.empty()) {
    cluster.emplace();
    url = cluster->url("postgres");
  }
  actionpool::test::TestRobot robot;
  runtime::Loop loop;

  // The pool stand-in: when did the decision arrive.
  runtime::NodeOptions po;
  po.name = "pool.base";
  po.requests = robot.at("pool.base").requests;
  po.heartbeat_interval = 0;
  auto pool = runtime::Node::create(loop, po);
  if (!pool.ok()) die(pool.error().message);
  std::optional<double> arrived;
  pool.value()->handle<pw::ApplyResponse>([&](const pw::ApplyResponse&, runtime::RequestContext&) -> actionpool::proto::Result<wire::Empty> {
    arrived = steady_ms();
    return wire::Empty{};
  });

  actionpool::test::Service worldmodel("actionpool-worldmodel", robot, {{"DATABASE_URL", url}});
  actionpool::test::Service listener("actionpool-listener", robot);
  runtime::ClientOptions co;
  co.name = "bench";
  co.timeout = 10;
  co.retries = 0;
  co.endpoint = worldmodel.endpoints().requests;
  runtime::Client wmc(loop, co);
  co.endpoint = listener.endpoints().requests;
  runtime::Client elc(loop, co);
  runtime::SubscriptionOptions so;
  so.name = "bench";
  so.events = listener.endpoints().events;
  so.stream = std::string(lw::kStream);
  LatestValues values;
  runtime::Subscription sub(loop, so, values);
  so.events = worldmodel.endpoints().events;
  so.stream = std::string(wm::kStream);
  ChangeTimes changes;
  runtime::Subscription wm_sub(loop, so, changes);

  wm::ObjectRecord human;
  human.name = "bench_human";
  human.cls = "human";
  human.node = 0;
  human.existence = 0.9;
  human.place = {3, 0, 0, 0, 0, 0};
  bool ok = false;
  wmc.call<wm::Create>(wm::Create{human}, [&](auto r) {
    if (!r.ok()) die(r.error().message);
    human = r.value();
    ok = true;
  });
  if (!run_until(loop, [&] { return ok; }, 30)) die("no reply to wm.create");

  lw::ElSpec spec;
  spec.kind = "human_too_close";
  spec.threshold = 1.0;
  spec.type = actionpool::proto::TriggerType::Below;
  pw::ResponseCommand pause;
  pause.command = "pauseTask";
  pause.task = 1;
  spec.responses = {pause};
  ok = false;
  elc.call<lw::StartEl>(lw::StartEl{{"base", 1, 1}, 1, spec, ""}, [&](auto r) {
    if (!r.ok()) die(r.error().message);
    ok = true;
  });
  if (!run_until(loop, [&] { return ok && values.last && *values.last == 3.0; }, 30)) die("the EL never evaluated");

  std::vector<double> from_ack, from_write, from_event, ack;
  int early = 0;
  for (int i = 0; i < n; ++i) {
    // Close: the EL fires.
    arrived.reset();
    changes.close.reset();
    std::optional<double> acked;
    human.place.x = 0.5;
    const double sent = steady_ms();
    wmc.call<wm::Update>(wm::Update{human, std::nullopt}, [&](auto r) {
      if (!r.ok()) die(r.error().message);
      acked = steady_ms();
    });
    if (!run_until(loop, [&] { return acked && arrived && changes.close; }, 10)) die("no decision at the pool within 10 s");
    from_event.push_back(*arrived - *changes.close);
    ack.push_back(*acked - sent);
    from_write.push_back(*arrived - sent);
    if (*arrived < *acked) ++early;
    from_ack.push_back(std::max(0.0, *arrived - *acked));
    // Away: the EL re-arms.
    ok = false;
    values.last.reset();
    human.place.x = 3;
    wmc.call<wm::Update>(wm::Update{human, std::nullopt}, [&](auto r) {
      if (!r.ok()) die(r.error().message);
      ok = true;
    });
    if (!run_until(loop, [&] { return ok && values.last && *values.last == 3.0; }, 10)) die("the EL did not re-arm");
  }

  print("reaction", from_ack);
  print("reaction_from_write", from_write);
  print("reaction_from_event", from_event);
  print("wm_update_ack", ack);
  std::printf("reaction_decisions_before_ack count=%d of n=%d\n", early, n);
  std::printf("reaction histogram (ack -> apply_response at the pool):\n");
  const double edges[] = {0.1, 0.25, 0.5, 1, 2, 5, 10, 1e9};
  double lo = 0;
  for (double hi : edges) {
    const auto c = std::count_if(from_ack.begin(), from_ack.end(), [&](double v) { return v >= lo && v < hi; });
    if (hi < 1e9) std::printf("  [%6.2f, %6.2f) ms %5ld %s\n", lo, hi, static_cast<long>(c), std::string(static_cast<std::size_t>(c * 60 / n), '#').c_str());
    else std::printf("  [%6.2f,    inf) ms %5ld %s\n", lo, static_cast<long>(c), std::string(static_cast<std::size_t>(c * 60 / n), '#').c_str());
    lo = hi;
  }
  return 0;
}
