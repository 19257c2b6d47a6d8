#include "actionpool/runtime/service_args.hpp"

#include <cstdio>

#include "actionpool/runtime/node.hpp"

namespace actionpool::runtime {

namespace {
proto::Error usage(std::string_view service, std::string message) {
  return proto::make_error(proto::ErrorCode::InvalidArgument, std::move(message), "actionpool-" + std::string(service));
}
}  // namespace

std::string bind_endpoint(std::string configured) {
  if (configured.rfind("tcp://", 0) == 0 && configured.size() > 2 && configured.compare(configured.size() - 2, 2, ":0") == 0)
    configured.replace(configured.size() - 1, 1, "*");
  return configured;
}

proto::Result<std::string> service_endpoint(const proto::RobotConfig& robot, std::string_view service) {
  auto it = robot.services.find(std::string(service));
  if (it == robot.services.end() || it->second.empty())
    return proto::make_error(proto::ErrorCode::NotFound,
                             "the robot config " + robot.file.string() + " names no endpoint for service '" +
                                 std::string(service) + "'");
  return it->second;
}

proto::Result<std::string> service_events(const proto::RobotConfig& robot, std::string_view service) {
  auto it = robot.service_events.find(std::string(service));
  if (it == robot.service_events.end() || it->second.empty())
    return proto::make_error(proto::ErrorCode::NotFound,
                             "the robot config " + robot.file.string() + " names no events endpoint for service '" +
                                 std::string(service) + "'");
  return it->second;
}

proto::Result<ServiceArgs> parse_service_args(int argc, char** argv, std::string_view service,
                                              const std::set<std::string>& extra) {
  std::string robot_file;
  std::map<std::string, std::string> options;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || i + 1 >= argc)
      return usage(service, "usage: actionpool-" + std::string(service) + " --robot FILE" +
                                (extra.empty() ? "" : " [--" + *extra.begin() + " VALUE]") + " (at '" + arg + "')");
    std::string name = arg.substr(2), value = argv[++i];
    if (name == "robot") robot_file = value;
    else if (extra.count(name)) options[name] = value;
    else return usage(service, "actionpool-" + std::string(service) + ": unknown option " + arg);
  }
  if (robot_file.empty()) return usage(service, "usage: actionpool-" + std::string(service) + " --robot FILE");
  auto loaded = proto::load_robot_config(robot_file);
  if (!loaded) return usage(service, loaded.diagnostics.str());
  ServiceArgs args{std::move(*loaded.value), {}, {}, std::move(options), Clock()};
  auto clock = Clock::from_environment(args.robot.time_scale);
  if (!clock.ok()) return clock.error();
  args.clock = clock.value();
  auto req = service_endpoint(args.robot, service);
  if (!req.ok()) return req.error();
  args.requests = bind_endpoint(req.value());
  if (auto ev = service_events(args.robot, service); ev.ok()) args.events = bind_endpoint(ev.value());
  return args;
}

void print_ready(const Node& node) {
  std::printf("ready %s %s %s\n", node.name().c_str(), node.request_endpoint().c_str(), node.event_endpoint().c_str());
  std::fflush(stdout);
}

}  // namespace actionpool::runtime
