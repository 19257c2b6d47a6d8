#pragma once
// The perception service (node "perception", SPEC §1.10, thesis §5.5): the perception agents on
// hal's sensor streams (hal.localization.pose, hal.laser.scan, and hal.camera.image while an agent
// that needs the camera runs: hal.stream_camera), writing their observations to the worldmodel
// service over the wire (wm.observe, one batch per sensor frame) rather than linking its library.
// An agent runs only while some EL or Action demands it (the AttentionController): perception.demand
// / release / release_all, perception.status / perception.state say which agents run and who
// demands them; perception.agent.started / stopped / error on stream "perception.agent".
// Loop thread only.
#include <memory>
#include <vector>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/proto/wire/perception.hpp"
#include "actionpool/runtime/node.hpp"

namespace actionpool::perception {

struct ServiceOptions {
  proto::RobotConfig robot;     // hal's and the worldmodel's endpoints
  double call_timeout = 1.0;    // wall seconds per attempt of wm.observe / hal.stream_camera
  int call_retries = 1;
  double error_check_period = 0.5;  // wall seconds between looks for new agent errors
};

class PerceptionService {
 public:
  static proto::Result<std::unique_ptr<PerceptionService>> create(runtime::Node& node, ServiceOptions options);
  ~PerceptionService();
  PerceptionService(const PerceptionService&) = delete;
  PerceptionService& operator=(const PerceptionService&) = delete;

  std::vector<proto::wire::perception::AgentStatus> status() const;

 private:
  struct Impl;
  explicit PerceptionService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::perception
