// The runtime's event bus and request round trip, each against a node in another process
// (runtime_test_peer) over loopback TCP. Prints
//   bus events_per_s=<x> events=<n> lost=<k> publish_per_s=<y> subscriber_cpu_us_per_event=<c> publisher_cpu_us_per_event=<p>
// (events_per_s is wall time on a shared box; the CPU costs per event say what one core sustains)
//   rpc p50_us=<x> p99_us=<y> n=<n>
// Usage: bench_runtime [events] [requests]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>
#include <ctime>
#include <vector>

#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/liveness.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "child_process.hpp"
#include "kv_service.hpp"

namespace runtime = actionpool::runtime;
namespace kv = actionpool::test::kv;
namespace wire = actionpool::proto::wire;
using actionpool::test::run_until;

namespace {

// Counts what arrives; the subscriber's real work per event (envelope parse) is in the runtime.
class Counter final : public runtime::Replica {
 public:
  actionpool::proto::Status load(const wire::Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& e) override {
    if (count == 0) first = runtime::Clock::wall_now();
    last = runtime::Clock::wall_now();
    last_seq = e.event.seq;
    ++count;
  }
  std::uint64_t count = 0, last_seq = 0;
  double first = 0, last = 0;
};

// CPU seconds of this thread: the box is shared, so wall time alone says little about cost.
double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// CPU seconds (user + system) a process has used, from /proc/<pid>/stat.
double process_cpu(pid_t pid) {
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (!f) return 0;
  char buf[2048];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = 0;
  const char* p = std::strrchr(buf, ')');  // the command may contain spaces
  if (!p) return 0;
  unsigned long utime = 0, stime = 0;
  // fields after ")": state ppid pgrp session tty tpgid flags minflt cminflt majflt cmajflt utime stime
  std::sscanf(p + 2, "%*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lu %lu", &utime, &stime);
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

runtime::ClientOptions client_of(const std::string& endpoint, double timeout) {
  runtime::ClientOptions co;
  co.name = "bench";
  co.endpoint = endpoint;
  co.timeout = timeout;
  co.retries = 0;
  return co;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t events = argc > 1 ? std::atoll(argv[1]) : 200000;
  const int requests = argc > 2 ? std::atoi(argv[2]) : 20000;

  actionpool::test::ChildProcess peer(RUNTIME_TEST_PEER, {"--heartbeat", "0.2"}, {{"ACTIONPOOL_LOG_LEVEL", "warn"}});
  auto line = peer.read_line(10);
  if (!line) {
    std::fprintf(stderr, "bench_runtime: the peer did not start\n");
    return 1;
  }
  const auto endpoints = wire::Json::parse(*line);
  runtime::Loop loop;

  // ---- bus: events through the peer's PUB to a subscriber here ----
  {
    Counter counter;
    runtime::SubscriptionOptions so;
    so.events = endpoints["events"];
    so.stream = std::string(kv::kStream);  // latest-value mode: count gaps, do not repair them
    runtime::Subscription sub(loop, so, counter);
    runtime::Client client(loop, client_of(endpoints["requests"], 60));
    // The subscription is in place once the peer's heartbeats arrive on it (no sleep).
    std::optional<actionpool::proto::Result<wire::NodeInfo>> ping;
    client.call(wire::Ping{}, [&](auto r) { ping = std::move(r); });
    run_until(loop, [&] { return ping.has_value(); }, 10);
    runtime::Liveness live(loop);
    live.watch(endpoints["events"], "peer");
    run_until(loop, [&] { return live.peer("peer")->beats >= 2; }, 10);

    const double t0 = runtime::Clock::wall_now();
    const double cpu0 = thread_cpu();
    const double peer_cpu0 = process_cpu(peer.pid());
    std::optional<actionpool::proto::Result<kv::Burst::Reply>> done;
    double published_at = 0;
    client.call(kv::Burst{events}, [&](auto r) {
      published_at = runtime::Clock::wall_now();
      done = std::move(r);
    });
    std::uint64_t seen = 0;
    double progress = runtime::Clock::wall_now();
    run_until(loop, [&] {
      if (counter.count != seen) {
        seen = counter.count;
        progress = runtime::Clock::wall_now();
      }
      const bool all = done && done->ok() && counter.last_seq >= done->value().last_seq;
      return all || runtime::Clock::wall_now() - progress > 2.0;  // the rest was dropped
    }, 120);
    if (!done || !done->ok()) {
      std::fprintf(stderr, "bench_runtime: the burst failed\n");
      return 1;
    }
    const double cpu = thread_cpu() - cpu0;
    const double peer_cpu = process_cpu(peer.pid()) - peer_cpu0;
    const double span = counter.last > counter.first ? counter.last - counter.first : 1e-9;
    std::printf("bus events_per_s=%.0f events=%llu lost=%llu publish_per_s=%.0f subscriber_cpu_us_per_event=%.2f "
                "publisher_cpu_us_per_event=%.2f\n",
                static_cast<double>(counter.count) / span, static_cast<unsigned long long>(counter.count),
                static_cast<unsigned long long>(static_cast<std::uint64_t>(events) - counter.count),
                static_cast<double>(events) / (published_at - t0), cpu * 1e6 / static_cast<double>(std::max<std::uint64_t>(counter.count, 1)),
                peer_cpu * 1e6 / static_cast<double>(events));
  }

  // ---- rpc: sequential request round trips ----
  {
    runtime::Client client(loop, client_of(endpoints["requests"], 5));
    std::vector<double> rtt;
    rtt.reserve(static_cast<std::size_t>(requests));
    const kv::Echo echo{std::string(200, 'x')};  // about a pool request's size
    int sent = 0, failed = 0;
    std::function<void()> next = [&] {
      const double t = runtime::Clock::wall_now();
      client.call(echo, [&, t](actionpool::proto::Result<kv::Echo> r) {
        if (r.ok()) rtt.push_back((runtime::Clock::wall_now() - t) * 1e6);
        else ++failed;
        if (++sent < requests + 200) next();
      });
    };
    next();
    run_until(loop, [&] { return sent >= requests + 200; }, 120);
    if (rtt.size() > 200) rtt.erase(rtt.begin(), rtt.begin() + 200);  // warm-up
    if (rtt.empty()) {
      std::fprintf(stderr, "bench_runtime: no request succeeded\n");
      return 1;
    }
    std::printf("rpc p50_us=%.1f p99_us=%.1f n=%zu failed=%d\n", percentile(rtt, 0.5), percentile(rtt, 0.99), rtt.size(), failed);
  }
  peer.signal(SIGTERM);
  peer.wait(5);
  return 0;
}
