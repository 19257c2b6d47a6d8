#pragma once
// The hal service (SPEC §3, §6; node "hal"): the robot of the config's <Driver> (the simulator by
// default) with its real-time layer, on one runtime::Loop, behind proto/wire/hal.hpp. It serves
// reservations (hal.reserve / cancel / pause / resume) and hardware uTask executions
// (hal.utask.*), both accepted at once and reported on stream "hal.exec" (hal.state is its
// snapshot); Resource state, estimates, one-shot sensor reads and speech; and publishes the
// latest-value sensor streams: pose, laser scans, Resource states and, while some client demands
// it, camera frames. Reservations and executions are named by their clients, so a retried start
// never starts a second motion. Loop thread only.
#include <memory>
#include <string>

#include "actionpool/hal/robot.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/node.hpp"

namespace actionpool::hal_service {

struct HalServiceOptions {
  proto::RobotConfig config;
  std::string requests;             // override of the config's <Service name="hal" endpoint>
  std::string events;               // override of its events
  double heartbeat_interval = 1.0;  // wall seconds
  double state_rate_hz = 10;        // hal.localization.pose and hal.resource.state, robot time
  double laser_rate_hz = 10;        // hal.laser.scan (only new scans are published)
  double camera_rate_hz = 5;        // hal.camera.image while demanded (a demand's rate_hz wins)
  std::size_t keep_ended = 256;     // ended reservations / executions kept for hal.state
};

class HalService {
 public:
  // Creates the robot from the config's driver and binds the node; an error names what failed.
  static proto::Result<std::unique_ptr<HalService>> create(runtime::Loop& loop, HalServiceOptions options);
  ~HalService();
  HalService(const HalService&) = delete;
  HalService& operator=(const HalService&) = delete;

  runtime::Node& node();
  hal::Robot& robot();

  struct Impl;

 private:
  explicit HalService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A config endpoint as a bind address: a placeholder "tcp://host:0" binds an ephemeral port.
std::string bind_address(const std::string& endpoint);

}  // namespace actionpool::hal_service
