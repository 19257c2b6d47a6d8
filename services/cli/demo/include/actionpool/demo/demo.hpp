#pragma once
// The embedded demo (`actionpool demo`): one base Action pool on a VirtualLoop with a
// KinematicResource, running the shipped Tasks — a periodic "patrol", a higher-priority
// "fetchDrink" added mid-run that preempts it, and an opportunistic low-priority "CheckStove" —
// and printing every pool event as a line with its simulated time.
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include "actionpool/engine/plan_runner.hpp"
#include "actionpool/engine/pool_event.hpp"
#include "actionpool/hal/event_loop.hpp"

namespace actionpool::demo {

// One readable line per event, e.g.
//   t=12.30 base selected "GetCoffee" (task 2) λ=1.23 [p=0.90 t_p=6.00 v_p=2.00 t_r=3.20 ...]
std::string format_event(const engine::PoolEvent& event);

struct DemoOptions {
  std::filesystem::path repo_root;   // holds tasks/ (the shipped library)
  double until = 90.0;               // simulated seconds
  double fetch_drink_at = 12.0;      // when the higher-priority Task is added
  double check_stove_at = 30.0;      // when the low-priority single Action is added
  bool all_candidates = true;        // print every candidate's λ terms under a selection
  // Makes the aPlan runner on the demo's loop; nullptr = a fixed-duration runner that waits the
  // Plan's var_sleepTime (or 1 s).
  std::function<std::unique_ptr<engine::PlanRunner>(hal::EventLoop&)> make_runner;
};

// Runs the demo; returns 0, or 1 with a message on err if the shipped files do not load.
int run_demo(const DemoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace actionpool::demo
