// actionpool-perception --robot FILE: the perception agents on hal's sensor streams (node "perception").
#include <cstdio>

#include "actionpool/perception/service.hpp"
#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/service_args.hpp"

int main(int argc, char** argv) {
  using namespace actionpool;
  auto args = runtime::parse_service_args(argc, argv, "perception");
  if (!args.ok()) {
    std::fprintf(stderr, "%s\n", args.error().message.c_str());
    return 2;
  }
  runtime::Loop loop(args->clock);
  runtime::NodeOptions node_options;
  node_options.name = "perception";
  node_options.requests = args->requests;
  node_options.events = args->events;
  auto node = runtime::Node::create(loop, node_options);
  if (!node.ok()) {
    std::fprintf(stderr, "actionpool-perception: %s\n", node.error().message.c_str());
    return 1;
  }
  perception::ServiceOptions options;
  options.robot = args->robot;
  auto service = perception::PerceptionService::create(*node.value(), std::move(options));
  if (!service.ok()) {
    node.value()->log().error("start_failed", {{"message", service.error().message}});
    return 1;
  }
  loop.stop_on_signals([&](int sig) { node.value()->log().info("signal", {{"signal", sig}}); });
  runtime::print_ready(*node.value());
  loop.run();
  return 0;
}
