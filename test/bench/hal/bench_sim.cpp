// sim rtf=<x> ...: simulator real-time factor (simulated seconds per wall-clock second) in the
// office with its two scripted humans, the laser at 10 Hz, the camera rendering at 5 Hz and the
// base Resource driving a Goto loop between free locations, all on one thread (one core).
#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/sim/sim_robot.hpp"

using namespace actionpool;

namespace {
struct Result {
  double rtf = 0, sim_s = 0, wall_s = 0;
  int frames = 0, goals = 0;
};

Result run(const sim::World& world, double camera_hz, double sim_seconds) {
  hal::VirtualLoop loop;
  sim::SimRobotParams params;
  params.sim.start = {1.5, 6.0, 0.0};
  params.sim.laser.mount = {0.15, 0, 0};
  params.speech_to_stderr = false;
  sim::SimRobot robot(world, params, loop);
  Result r;
  std::function<void()> frame = [&] {
    const auto img = robot.camera()->capture();
    r.frames += img.width > 0;
    loop.call_after(1.0 / camera_hz, frame);
  };
  if (camera_hz > 0) loop.post(frame);
  const char* tour[] = {"office_a", "lab", "office_c", "water_point_front", "office_b", "meeting_room", "kitchen", "home"};
  std::size_t next = 0;
  std::unique_ptr<hal::Reservation> res;
  std::function<void()> go = [&] {
    const auto* p = world.place(tour[next++ % 8]);
    hal::Target t;
    t.location = {p->x, p->y};
    t.sigma = {0.2, 0.2};
    res = robot.base().reserve(t, [&](const proto::Status&) {
      ++r.goals;
      loop.post(go);
    });
  };
  loop.post(go);
  robot.simulator().command_ptu(0.6, 0.05, 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  loop.run_until(sim_seconds);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.sim_s = robot.simulator().time();
  r.rtf = r.sim_s / r.wall_s;
  return r;
}
}  // namespace

int main() {
  cv::setNumThreads(1);  // one core, as the figure says
  auto loaded = sim::load_world(std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/worlds/office.xml");
  if (!loaded) {
    std::fprintf(stderr, "%s", loaded.diagnostics.str().c_str());
    return 1;
  }
  const Result with = run(*loaded.value, 5.0, 120.0);
  const Result without = run(*loaded.value, 0.0, 120.0);
  std::printf("sim rtf=%.1f camera_hz=5 sim_s=%.0f wall_s=%.2f frames=%d frame_ms=%.1f goals=%d humans=%zu\n", with.rtf,
              with.sim_s, with.wall_s, with.frames, 1000.0 * (with.wall_s - without.wall_s) / std::max(1, with.frames), with.goals, loaded.value->humans.size());
  std::printf("sim_nocamera rtf=%.1f sim_s=%.0f wall_s=%.2f goals=%d\n", without.rtf, without.sim_s, without.wall_s,
              without.goals);
  return 0;
}
