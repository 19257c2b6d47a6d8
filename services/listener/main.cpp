// actionpool-listener --robot FILE: the Event Listener runtime (node "listener").
#include <cstdio>

#include "actionpool/listener/listener_service.hpp"
#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/service_args.hpp"

int main(int argc, char** argv) {
  using namespace actionpool;
  auto args = runtime::parse_service_args(argc, argv, "listener", {"seed"});
  if (!args.ok()) {
    std::fprintf(stderr, "%s\n", args.error().message.c_str());
    return 2;
  }
  runtime::Loop loop(args->clock);
  runtime::NodeOptions node_options;
  node_options.name = "listener";
  node_options.requests = args->requests;
  node_options.events = args->events;
  auto node = runtime::Node::create(loop, node_options);
  if (!node.ok()) {
    std::fprintf(stderr, "actionpool-listener: %s\n", node.error().message.c_str());
    return 1;
  }
  listener::ListenerOptions options;
  options.robot = args->robot;
  if (args->options.count("seed")) options.seed = std::stoull(args->options["seed"]);
  auto service = listener::ListenerService::create(*node.value(), std::move(options));
  if (!service.ok()) {
    node.value()->log().error("start_failed", {{"message", service.error().message}});
    return 1;
  }
  loop.stop_on_signals([&](int sig) { node.value()->log().info("signal", {{"signal", sig}}); });
  runtime::print_ready(*node.value());
  loop.run();
  return 0;
}
