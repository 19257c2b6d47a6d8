// World-model benchmarks on a private PostgreSQL (fsync on):
//   wm_writes per_s=...        observations fused per second through the batched writer
//   wm_writes_durable per_s=...  the same with every batch committed durably
//   wm_near N=10000 median_us=...  "within r of a point" latency at 10,000 objects
//   wm_snapshot N=10000 ms=...     a consistent snapshot of all objects, and its X3D export
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include "actionpool/worldmodel/observation_writer.hpp"
#include "actionpool/worldmodel/world_model.hpp"
#include "actionpool/worldmodel/x3d.hpp"
#include "pg_cluster.hpp"

namespace wm = actionpool::worldmodel;
using Clock = std::chrono::steady_clock;

namespace {
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <class T>
T must(wm::Result<T> r, const char* what) {
  if (!r.ok()) {
    std::fprintf(stderr, "%s: %s\n", what, r.error().message.c_str());
    std::exit(1);
  }
  return std::move(r.value());
}

void bench_writes(const std::string& url, bool durable) {
  auto model = must(wm::WorldModel::open(url), "open");
  std::vector<wm::Object> humans(100);
  for (auto& h : humans) {
    h.node = wm::kWorldId;
    h.cls = "human";
    h.place_var = wm::PoseVariance{1, 1, 1, 1, 1, 1, 0, 0, 0};
  }
  humans = must(model.create_all(humans), "create");
  wm::ObservationWriter::Options opt;
  opt.durable = durable;
  opt.max_batch = 1000;
  opt.max_delay = std::chrono::milliseconds(20);
  auto writer = must(wm::ObservationWriter::start(url, opt), "writer");
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.05);
  constexpr int kCount = 50000;
  auto t0 = Clock::now();
  for (int i = 0; i < kCount; ++i) {
    wm::Observation o;
    o.object = humans[static_cast<std::size_t>(i) % humans.size()].id;
    o.time = 1e9 + i * 0.001;
    o.position = wm::PositionMeasurement{
        wm::Gaussian3{{1 + noise(rng), 2 + noise(rng), 0}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}}, wm::kWorldId};
    o.velocity = wm::Velocity{0.3, 0, 0, 0};
    while (!writer->submit(o).ok()) static_cast<void>(writer->flush());  // queue full: let the writer catch up
  }
  if (auto e = writer->flush(); !e.ok()) {
    std::fprintf(stderr, "flush: %s\n", e.error().message.c_str());
    std::exit(1);
  }
  double dt = seconds_since(t0);
  auto s = writer->stats();
  std::printf("%s per_s=%.0f observations=%llu batches=%llu objects=%zu durable=%d\n",
              durable ? "wm_writes_durable" : "wm_writes", static_cast<double>(s.applied) / dt,
              static_cast<unsigned long long>(s.applied), static_cast<unsigned long long>(s.batches), humans.size(),
              durable ? 1 : 0);
}

void bench_near(const std::string& url) {
  auto model = must(wm::WorldModel::open(url), "open");
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> xy(0, 100), z(0, 2);
  std::vector<wm::Object> objs(10000);
  for (auto& o : objs) {
    o.node = wm::kWorldId;
    o.place = wm::Pose{xy(rng), xy(rng), z(rng), 0, 0, 0};
  }
  must(model.create_all(objs), "create");
  pqxx::connection c(url);
  pqxx::nontransaction(c).exec("ANALYZE objects");
  constexpr int kQueries = 3000;
  const double r = 2.0;
  std::vector<double> us;
  std::size_t hits = 0;
  for (int i = 0; i < kQueries + 100; ++i) {
    wm::Point3 p{xy(rng), xy(rng), 1};
    auto t0 = Clock::now();
    auto found = must(model.near(p, r), "near");
    double t = seconds_since(t0) * 1e6;
    if (i >= 100) {  // warm-up first
      us.push_back(t);
      hits += found.size();
    }
  }
  std::sort(us.begin(), us.end());
  std::printf("wm_near N=10000 median_us=%.0f p99_us=%.0f r=%.1f mean_hits=%.1f queries=%d\n", us[us.size() / 2],
              us[us.size() * 99 / 100], r, static_cast<double>(hits) / kQueries, kQueries);

  auto t0 = Clock::now();
  auto snap = must(model.snapshot(), "snapshot");
  double snap_ms = seconds_since(t0) * 1e3;
  t0 = Clock::now();
  auto x3d = wm::to_x3d(snap);
  double x3d_ms = seconds_since(t0) * 1e3;
  std::printf("wm_snapshot N=%zu ms=%.1f x3d_ms=%.1f x3d_bytes=%zu\n", snap.objects.size(), snap_ms, x3d_ms,
              x3d.xml.size());
}
}  // namespace

int main() {
  try {
    actionpool::test::PrivateCluster cluster;
    auto admin = [&](const std::string& sql) {
      pqxx::connection c(cluster.url("postgres"));
      pqxx::nontransaction(c).exec(sql);
    };
    admin("CREATE DATABASE bench_writes");
    admin("CREATE DATABASE bench_writes_durable");
    admin("CREATE DATABASE bench_near");
    bench_writes(cluster.url("bench_writes"), false);
    bench_writes(cluster.url("bench_writes_durable"), true);
    bench_near(cluster.url("bench_near"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "worldmodel_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
