// drive world=<w> n=<n> contacts=<c> timeouts=<t> err_p50=<x> within_2sd=<y> path_ratio_p50=<z>
// (issue 11): each shipped world's robot drives N random start/target pairs (default 240) with the
// world's scripted humans, and again without them (`drive_nopeople`, where the estimate's
// calibration is judged); the estimate is taken just before each drive, the optimal path length
// from a visibility graph over the inflated wall map (test/support/sim/drive_audit.hpp).
// Usage: bench_hal_drive [N] [seed]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/drive_audit.hpp"

using namespace actionpool;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 240;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  struct W {
    const char* file;
    const char* name;
    sim::PlatformKind kind;
  };
  for (const W w : {W{"office.xml", "office", sim::PlatformKind::Differential}, W{"mary_lab.xml", "mary_lab", sim::PlatformKind::Omni}}) {
    auto loaded = sim::load_world(std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/worlds/" + w.file);
    if (!loaded) {
      std::fprintf(stderr, "%s", loaded.diagnostics.str().c_str());
      return 1;
    }
    {  // the planner's graph: nodes, edges, and the nodes a free point sees on average
      hal::VirtualLoop loop;
      auto params = drive_audit::robot_params(w.kind, seed);
      sim::SimRobot robot(*loaded.value, params, loop);
      const auto& pl = robot.base().planner();
      std::size_t links = 0, points = 0;
      for (double x = 0.25; x < 24; x += 0.5)
        for (double y = 0.25; y < 12; y += 0.5)
          if (auto g = pl.visible_nodes({x, y}); !g.empty()) links += g.size(), ++points;
      std::printf("planner world=%s nodes=%zu edges=%zu links_avg=%.1f\n", w.name, pl.nodes().size(), pl.edges(),
                  points ? static_cast<double>(links) / static_cast<double>(points) : 0.0);
    }
    if (n == 0) continue;
    for (bool people : {true, false}) {
      drive_audit::Config cfg;
      cfg.world = w.file;
      cfg.kind = w.kind;
      cfg.drives = n;
      cfg.seed = seed;
      cfg.people = people;
      if (const char* tr = std::getenv("DRIVE_TRACE")) cfg.trace = std::atoi(tr);
      if (const char* only = std::getenv("DRIVE_WORLD"); only && std::string(only) != w.name) continue;
      if (std::getenv("DRIVE_PEOPLE_ONLY") && !people) continue;
      int index = 0;
      const auto drives = drive_audit::run(*loaded.value, cfg, [&](const drive_audit::Drive& d) {
        const int i = index++;
        if (!d.ok || d.contact || cfg.trace >= 0)
          std::fprintf(stderr, "  #%d %s%s: (%.2f, %.2f) -> (%.2f, %.2f) est %.1f actual %.1f contact=%d min_human=%.3f panics=%d %s\n",
                       i, w.name, people ? "" : " (no people)", d.start.x, d.start.y, d.goal.x, d.goal.y, d.estimate,
                       d.actual, d.contact, d.min_human, d.panics, d.error.c_str());
      });
      const auto s = drive_audit::summarise(drives);
      std::printf("%s world=%s n=%d contacts=%d timeouts=%d err_p50=%.3f within_2sd=%.3f path_ratio_p50=%.3f"
                  " path_ratio_p90=%.3f path_ratio_max=%.3f bias_p50=%+.3f unreachable=%d min_human_m=%.3f\n",
                  people ? "drive" : "drive_nopeople", w.name, s.n, s.contacts, s.timeouts, s.err_p50, s.within_2sd,
                  s.path_ratio_p50, s.path_ratio_p90, s.path_ratio_max, s.bias_p50, s.unreachable, s.min_human);
      std::fflush(stdout);
    }
  }
  return 0;
}
