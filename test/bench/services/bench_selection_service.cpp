// Selection inside the pool service (issue 13 §10): the pool service's library on this process's
// loop, exactly as actionpool-pool runs it, with actionpool-hal in another process streaming the
// robot's state (hal.resource, hal.localization, hal.laser at 10 Hz) over ipc://. 10,000 base
// Actions at random places of the office, one Task; every iteration re-selects over all of them with the
// in-process estimator (the roadmap planner over the shared map, from the streamed state), while one
// long Action without travel runs. Between iterations the loop runs, so the streamed state is
// taken in as it comes.
// Prints `selection_service N=10000 median_us=<x> p99_us=<y> cpu_median_us=<c> iterations=<i> actions=<a>`
// (wall and thread CPU time of one selection, the event it publishes included; a = Actions in the pool).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <time.h>
#include <vector>

#include "actionpool/pool/pool_service.hpp"
#include "actionpool/proto/xml.hpp"
#include "actionpool/runtime/clock.hpp"
#include "child_process.hpp"

using namespace actionpool;
namespace fs = std::filesystem;

namespace {

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

void run_loop_for(runtime::Loop& loop, double wall_seconds) {
  loop.call_after(wall_seconds * loop.clock().time_scale(), [&loop] { loop.stop(); });
  loop.run();
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 10000;
  const int iterations = argc > 2 ? std::atoi(argv[2]) : 200;
  std::string tmpl = (fs::temp_directory_path() / "ap-bench-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) return 1;
  const fs::path dir = tmpl, src = ACTIONPOOL_SOURCE_DIR;
  auto ep = [&](const std::string& node, const char* kind) { return "ipc://" + (dir / (node + kind)).string(); };
  {
    std::ofstream out(dir / "robot.xml");
    out << "<Robot name=\"bench\" time_scale=\"1\">\n  <Library actions=\"" << (src / "tasks/actions").string()
        << "\" tasks=\"" << (src / "tasks/tasks").string() << "\" els=\"" << (src / "tasks/els").string()
        << "\" worktasks=\"" << (src / "tasks/worktasks").string() << "\"/>\n"
        << "  <Resource name=\"base\" aliases=\"PS\" endpoint=\"" << ep("pool.base", ".req") << "\" events=\""
        << ep("pool.base", ".pub") << "\"/>\n"
        << "  <Service name=\"hal\" endpoint=\"" << ep("hal", ".req") << "\" events=\"" << ep("hal", ".pub") << "\"/>\n"
        << "  <Driver name=\"sim\"><Param name=\"world\" value=\"" << (src / "tasks/worlds/office.xml").string()
        << "\"/><Param name=\"start\" value=\"home\"/><Param name=\"platform\" value=\"rolloottori\"/></Driver>\n</Robot>\n";
  }
  runtime::Clock clock;
  auto env = clock.environment();
  env.emplace_back("ACTIONPOOL_LOG_LEVEL", "warn");
  test::ChildProcess hal(ACTIONPOOL_HAL_EXE, {"--robot", (dir / "robot.xml").string()}, env);
  if (!hal.read_line(30)) {
    std::fprintf(stderr, "bench_selection_service: hal did not start\n");
    return 1;
  }
  auto config = proto::load_robot_config(dir / "robot.xml");
  if (!config) return 1;
  runtime::Loop loop(clock);
  pool::PoolServiceOptions options;
  options.config = *config.value;
  options.resource = "base";
  auto service = pool::PoolService::create(loop, options);
  if (!service.ok()) {
    std::fprintf(stderr, "bench_selection_service: %s\n", service.error().message.c_str());
    return 1;
  }
  auto& p = service.value()->pool();
  const double t0 = runtime::Clock::wall_now();
  while (!service.value()->has_resource_state() && runtime::Clock::wall_now() - t0 < 10) run_loop_for(loop, 0.05);

  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(0.5, 23.5), y(0.5, 11.5);
  proto::Action a;
  a.name = "Photograph";
  a.time_mean = 3.0;
  a.time_var = 0.5;
  a.sigma = {0.15, 0.15};
  proto::PlanNode sleep;
  sleep.name = "PS_uTaskSleep";
  a.plan.nodes.push_back(sleep);
  proto::Task task;
  task.name = "Photograph every spot";
  task.priority = 0.5;
  for (int i = 0; i < n; ++i) {
    a.location = {x(rng), y(rng)};
    proto::TaskEntry e;
    e.filename = "Photograph.xml";
    e.order = i;
    e.action = a;
    task.entries.push_back(std::move(e));
  }
  // The pool is kept busy by one long Action that wins every selection (priority 10, no travel), so
  // each iteration is a full re-selection over all the others and none of them is ever started.
  auto hold = proto::parse_action(R"(<Action name="Hold" objectID="1" time="3600, 1"><Plan>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0"/>
    <SingleTask name="PS_uTaskSleep" category="PS" id="1"><Parameter type="Double" value="3600" name="sleepTime"/></SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="2"/>
    <Connections><Connect From="0" FromPos="3" To="1" ToPos="1"/><Connect From="1" FromPos="3" To="2" ToPos="1"/></Connections>
  </Plan></Action>)");
  if (!hold) return 1;
  p.pause();
  if (!p.add_task(std::move(task)).ok()) return 1;
  if (!p.add_action(std::move(*hold.value), 10.0).ok()) return 1;
  p.resume();
  run_loop_for(loop, 0.5);
  const auto running = p.running();
  if (!running || running->name != "Hold") {
    std::fprintf(stderr, "bench_selection_service: the pool is not running Hold\n");
    return 1;
  }
  std::vector<double> wall, cpu;
  for (int i = 0; i < iterations; ++i) {
    run_loop_for(loop, 0.01);  // take in what hal streamed
    const double w0 = runtime::Clock::wall_now(), c0 = thread_cpu_us();
    p.select_now();
    cpu.push_back(thread_cpu_us() - c0);
    wall.push_back((runtime::Clock::wall_now() - w0) * 1e6);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  auto pct = [](const std::vector<double>& v, double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  std::printf("selection_service N=%d median_us=%.1f p99_us=%.1f cpu_median_us=%.1f iterations=%d actions=%zu\n", n,
              pct(wall, 0.5), pct(wall, 0.99), pct(cpu, 0.5), iterations, p.size());
  service.value().reset();
  hal.signal(SIGTERM);
  hal.wait(5);
  std::error_code ec;
  fs::remove_all(dir, ec);
  return 0;
}
