// estimate N=<n> total_us=<median> ...: the base Resource's estimate_batch for N targets at distinct
// free positions of the office (SPEC §9: 10,000 within 1 ms), from varying robot poses. The targets'
// visible-node caches are warm, as in a pool where Actions stay for many selections; cold_us is
// the first call that fills them.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/sim/sim_robot.hpp"

using namespace actionpool;

int main() {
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
  for (int n : {1000, 10000, 100000}) {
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
    auto time_us = [&](const hal::ResourceState& from) {
      const auto t0 = clock::now();
      robot.base().estimate_batch(from, ptrs, out);
      return std::chrono::duration<double, std::micro>(clock::now() - t0).count();
    };
    const double cold = time_us(robot.base().state());
    std::vector<double> runs;
    const std::vector<rtl::Vec2> starts = {{1.5, 6.0}, {12.0, 2.5}, {20.0, 9.5}, {4.0, 8.4}, {22.5, 6.0}};
    for (int rep = 0; rep < 51; ++rep) {
      const auto s = starts[static_cast<std::size_t>(rep) % starts.size()];
      runs.push_back(time_us({{s.x, s.y, 0.1 * rep}, {}, 0}));
    }
    std::sort(runs.begin(), runs.end());
    int reachable = 0;
    for (const auto& e : out) reachable += e.reachable;
    // Median and minimum: on a shared box the minimum shows the cost without other processes.
    std::printf("estimate N=%d total_us=%.1f min_us=%.1f p90_us=%.1f per_target_ns=%.1f cold_us=%.1f reachable=%d\n", n,
                runs[runs.size() / 2], runs.front(), runs[runs.size() * 9 / 10], 1000.0 * runs[runs.size() / 2] / n, cold,
                reachable);
  }
  return 0;
}
