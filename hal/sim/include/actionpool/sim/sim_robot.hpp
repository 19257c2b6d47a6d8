#pragma once
// The simulated robot (hal::Robot) — the default HAL driver "sim". Owns the Simulator and the
// real-time layer on top of it: the base Resource (roadmap planner + obstacle avoidance) and the
// PTU Resource, the sensors (localisation, laser, camera, bumper), the speaker and an in-memory
// world model. Resource names: "base" (aliases "PS", as in the thesis' Appendix B, and any
// aliases in the robot config) and "ptu".
#include <filesystem>
#include <map>
#include <memory>

#include "actionpool/hal/driver.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/rtl/base_resource.hpp"
#include "actionpool/rtl/ptu_resource.hpp"
#include "actionpool/sim/sim_camera.hpp"
#include "actionpool/sim/sim_speaker.hpp"
#include "actionpool/sim/sim_world_access.hpp"
#include "actionpool/sim/simulator.hpp"

namespace actionpool::sim {

struct SimRobotParams {
  std::string name = "sim";
  SimParams sim;
  rtl::BaseParams base;
  rtl::PtuParams ptu;
  double planning_margin = 0.05;           // planner radius = platform radius + margin [m]
  bool visibility_graph = true;            // corner nodes + visibility edges (rtl::PlannerOptions)
  std::filesystem::path speech_dir;        // WAV output of the speaker ("" = log only)
  bool speech_to_stderr = true;
  std::map<std::string, std::string> aliases{{"PS", "base"}, {"BASE", "base"}, {"PTU", "ptu"}};
};

// The driver parameters of a robot config (tasks/robots/README.md) → world + parameters.
struct SimSetup {
  World world;
  SimRobotParams params;
};
proto::Result<SimSetup> sim_setup_from_config(const proto::RobotConfig& config);

class SimRobot final : public hal::Robot {
 public:
  // Starts the simulator on `loop`.
  SimRobot(World world, SimRobotParams params, hal::EventLoop& loop);
  ~SimRobot() override;

  std::string name() const override { return params_.name; }
  hal::Resource* resource(std::string_view name) override;
  hal::Localization* localization() override;
  hal::Laser* laser() override;
  hal::Camera* camera() override { return &camera_; }
  hal::Bumper* bumper() override;
  hal::Speaker* speaker() override { return &speaker_; }
  hal::WorldAccess* world() override { return world_; }

  // Replace the in-memory world model (the stack's world-model client); resources follow it.
  void set_world(hal::WorldAccess* world);

  Simulator& simulator() { return *sim_; }
  rtl::BaseResource& base() { return *base_; }
  rtl::PtuResource& ptu() { return *ptu_; }
  SimWorldAccess& sim_world() { return sim_world_; }
  SimSpeaker& sim_speaker() { return speaker_; }
  SimCamera& sim_camera() { return camera_; }
  const SimRobotParams& params() const { return params_; }

  struct Devices;  // private adapters

 private:
  SimRobotParams params_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<Devices> dev_;
  SimWorldAccess sim_world_;
  hal::WorldAccess* world_;
  SimCamera camera_;
  SimSpeaker speaker_;
  std::unique_ptr<rtl::BaseResource> base_;
  std::unique_ptr<rtl::PtuResource> ptu_;
};

// Register the "sim" driver (SimRobot from the robot config's driver parameters).
void register_driver(hal::DriverRegistry& registry);

}  // namespace actionpool::sim
