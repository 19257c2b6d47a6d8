// estimate N=<n> total_us=<median> ...: the base Resource's estimate_batch for N targets at distinct
// free positions of the office (SPEC §9: 10,000 within 1 ms), from varying robot poses. The targets'
// visible-node caches are warm, as in a pool where Actions stay for many selections; cold_us is
// the first call that fills them.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/sim/sim_robot.hpp"

using namespace actionpool;

int main(int argc, char** argv) {
  // Optional: the sizes to run (default 1000 10000 100000).
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {1000, 10000, 100000};
  auto loaded = sim::load_world(std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/worlds/office.xml");
  if (!loaded) {
    std::fprintf(stderr, "%s", loaded.diagnostics.str().c_str());
    return 1;
  }
  const sim::World world = *loaded.value;
  hal::VirtualLoop loop;
  sim::SimRobotParams params;
  params.sim.start = {1.5, 6.0, 0.0};
  params.speech_to_stderr = false;
  sim::SimRobot robot(world, params, loop);
  const rtl::LineMap map(world.obstacle_segments(), 0.5);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.3, 23.7), uy(0.3, 11.7), ut(-3.14, 3.14);
  for (int n : sizes) {
    std::vector<hal::Target> targets;
    while (static_cast<int>(targets.size()) < n) {
      const rtl::Vec2 p{ux(rng), uy(rng)};
      if (map.clearance(p) < 0.35) continue;
      hal::Target t;
      t.location = {p.x, p.y, ut(rng)};
      targets.push_back(t);
    }
    std::vector<const hal::Target*> ptrs;
    for (const auto& t : targets) ptrs.push_back(&t);
    std::vector<hal::Estimate> out(targets.size());
    using clock = std::chrono::steady_clock;
    // Wall time, and this thread's CPU time (what it costs on one core when the box is shared).
    auto thread_cpu_us = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
    };
    std::vector<double> runs, cpu;
    auto time_us = [&](const hal::ResourceState& from) {
      const double c0 = thread_cpu_us();
      const auto t0 = clock::now();
      robot.base().estimate_batch(from, ptrs, out);
      const double us = std::chrono::duration<double, std::micro>(clock::now() - t0).count();
      cpu.push_back(thread_cpu_us() - c0);
      return us;
    };
    const double cold = time_us(robot.base().state());
    cpu.clear();
    // Starts far apart (different rooms) each time: the per-target blocking-wall hints rarely help.
    const std::vector<rtl::Vec2> starts = {{1.5, 6.0}, {12.0, 2.5}, {20.0, 9.5}, {4.0, 8.4}, {22.5, 6.0}};
    for (int rep = 0; rep < 51; ++rep) {
      const auto s = starts[static_cast<std::size_t>(rep) % starts.size()];
      runs.push_back(time_us({{s.x, s.y, 0.1 * rep}, {}, 0}));
    }
    std::sort(runs.begin(), runs.end());
    std::sort(cpu.begin(), cpu.end());
    // Selections while driving: successive starts 0.2 m apart down the corridor.
    std::vector<double> moving;
    for (int rep = 0; rep < 51; ++rep) moving.push_back(time_us({{2.0 + 0.2 * rep, 6.0, 0.0}, {}, 0}));
    std::sort(moving.begin(), moving.end());
    int reachable = 0;
    for (const auto& e : out) reachable += e.reachable;
    // Median and minimum: on a shared box the minimum shows the cost without other processes.
    std::printf("estimate N=%d total_us=%.1f cpu_us=%.1f min_us=%.1f p90_us=%.1f per_target_ns=%.1f cold_us=%.1f reachable=%d\n",
                n, runs[runs.size() / 2], cpu[cpu.size() / 2], runs.front(), runs[runs.size() * 9 / 10],
                1000.0 * runs[runs.size() / 2] / n, cold, reachable);
    std::printf("estimate_driving N=%d total_us=%.1f min_us=%.1f\n", n, moving[moving.size() / 2], moving.front());
  }
  return 0;
}
