#pragma once
// HAL drivers by name (SPEC §3, STYLE "the simulator is a driver like any other, picked by name in
// the robot config"): a driver turns the robot config's <Driver name=... > parameters into a Robot.
// Drivers register themselves with a registry at start-up (sim::register_driver, a hardware
// driver's own register function); the stack creates the one its config names.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"

namespace actionpool::hal {

// The robot lives on `loop` (its resources and sensors step on it) until it is destroyed.
using DriverFactory = std::function<proto::Result<std::unique_ptr<Robot>>(const proto::RobotConfig& config, EventLoop& loop)>;

class DriverRegistry {
 public:
  void add(std::string name, std::string description, DriverFactory factory);
  // Error (not_found) names the driver and lists the registered ones when it is unknown.
  proto::Result<std::unique_ptr<Robot>> create(const proto::RobotConfig& config, EventLoop& loop) const;
  std::vector<std::pair<std::string, std::string>> list() const;  // name, description

 private:
  struct Entry {
    std::string name, description;
    DriverFactory factory;
  };
  std::vector<Entry> entries_;
};

}  // namespace actionpool::hal
