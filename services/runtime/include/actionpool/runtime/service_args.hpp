#pragma once
// What every service main does before it serves (S-contract): `--robot FILE` (plus the options
// a service names), the robot config loaded, the service's endpoints found in it, the robot
// Clock from the launcher's environment; and, once bound, the one stdout line
// `ready <node> <requests> <events>`. A tcp endpoint with port 0 (a placeholder the launcher
// did not resolve) binds an ephemeral port instead.
#include <map>
#include <set>
#include <string>
#include <string_view>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/runtime/clock.hpp"

namespace actionpool::runtime {

class Node;

struct ServiceArgs {
  proto::RobotConfig robot;
  std::string requests, events;              // bind endpoints of the service
  std::map<std::string, std::string> options;  // the other `--name value` options given
  Clock clock;
};

// `extra` lists the options besides --robot the service accepts (e.g. "resource").
// Usage errors and an unloadable config are bad_request errors with the message to print.
proto::Result<ServiceArgs> parse_service_args(int argc, char** argv, std::string_view service,
                                              const std::set<std::string>& extra = {});

// tcp://host:0 -> tcp://host:* (bind an ephemeral port); anything else unchanged.
std::string bind_endpoint(std::string configured);

// A request endpoint of another service in the robot config, or not_found naming it.
proto::Result<std::string> service_endpoint(const proto::RobotConfig& robot, std::string_view service);
proto::Result<std::string> service_events(const proto::RobotConfig& robot, std::string_view service);

// `ready <node> <requests> <events>` on stdout, flushed.
void print_ready(const Node& node);

}  // namespace actionpool::runtime
