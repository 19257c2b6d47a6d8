// Selection benchmark (SPEC §9): N base Actions at distinct locations, a straight-line travel
// estimate (KinematicResource, one estimate_batch per selection), full re-selection by eq. 5.1
// over all of them. Prints `selection N=<n> median_us=<x> p99_us=<y>` per N.
// Time is the selecting thread's CPU time (CLOCK_THREAD_CPUTIME_ID): the bar is "on one core", and
// on a shared build box wall time would also count other processes' time slices.
#include <algorithm>
#include <cstdio>
#include <random>
#include <time.h>
#include <vector>

#include "actionpool/engine/action_pool.hpp"
#include "actionpool/demo/kinematic_resource.hpp"
#include "actionpool/engine/stats_store.hpp"

using namespace actionpool;

namespace {

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

class IdleRunner final : public engine::PlanRunner {  // selection never gets that far here
 public:
  std::unique_ptr<engine::PlanRun> start(const proto::Plan&, const proto::ValueMap&,
                                         std::function<void(engine::PlanResult)>) override {
    return nullptr;
  }
};

void run(int n, int iterations) {
  hal::VirtualLoop loop;
  demo::KinematicResource base(loop, demo::KinematicConfig{"base", {0, 0, 0}, 0.5, 0.0, 0.1});
  IdleRunner runner;
  engine::InMemoryStatsStore stats;
  engine::PoolConfig cfg;
  cfg.name = "base";
  engine::ActionPool pool(cfg, loop, base, runner, stats);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> coord(0.0, 100.0), prio(0.0, 1.0);
  proto::Action a;
  a.name = "Photograph shelf";
  a.time_mean = 3.0;
  a.time_var = 0.5;
  a.sigma = {0.1, 0.1, 0.2};
  proto::PlanNode node;
  node.name = "PS_uTaskSleep";
  a.plan.nodes.push_back(node);
  // A warehouse-like Task: one photo Action per shelf face, all in one set, plus a few single
  // Actions of other priorities (each its own placeholder Task).
  proto::Task task;
  task.name = "Photograph every shelf";
  task.priority = 0.5;
  for (int i = 0; i < n; ++i) {
    a.location = {coord(rng), coord(rng), 0.0};
    proto::TaskEntry e;
    e.filename = "Photograph.xml";
    e.order = i;
    e.action = a;
    task.entries.push_back(std::move(e));
  }
  pool.pause();
  if (!pool.add_task(std::move(task)).ok()) return;
  for (int i = 0; i < std::min(n, 10); ++i) {
    a.location = {coord(rng), coord(rng), 0.0};
    if (!pool.add_action(a, prio(rng)).ok()) return;
  }
  pool.resume();  // the pool is busy with the first choice from here on (its reservation never ends)
  pool.select_now();
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(iterations));
  for (int i = 0; i < iterations; ++i) {
    const double t0 = thread_cpu_us();
    pool.select_now();
    us.push_back(thread_cpu_us() - t0);
  }
  std::sort(us.begin(), us.end());
  const double median = us[us.size() / 2];
  const double p99 = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(us.size())))];
  std::printf("selection N=%d median_us=%.1f p99_us=%.1f\n", n, median, p99);
}

}  // namespace

int main() {
  run(10, 5000);
  run(1000, 2000);
  run(10000, 300);
  run(100000, 40);
  return 0;
}
