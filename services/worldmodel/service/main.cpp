// actionpool-worldmodel --robot FILE [--database URL]: the world-model service (node
// "worldmodel") on PostgreSQL at --database, else $DATABASE_URL.
#include <cstdio>
#include <cstdlib>

#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/service_args.hpp"
#include "actionpool/worldmodel/service.hpp"

int main(int argc, char** argv) {
  using namespace actionpool;
  auto args = runtime::parse_service_args(argc, argv, "worldmodel", {"database"});
  if (!args.ok()) {
    std::fprintf(stderr, "%s\n", args.error().message.c_str());
    return 2;
  }
  std::string url = args->options.count("database") ? args->options["database"] : "";
  if (url.empty())
    if (const char* env = std::getenv("DATABASE_URL")) url = env;
  if (url.empty()) {
    std::fprintf(stderr, "actionpool-worldmodel: no database: give --database URL or set DATABASE_URL\n");
    return 2;
  }
  runtime::Loop loop(args->clock);
  runtime::NodeOptions node_options;
  node_options.name = "worldmodel";
  node_options.requests = args->requests;
  node_options.events = args->events;
  auto node = runtime::Node::create(loop, node_options);
  if (!node.ok()) {
    std::fprintf(stderr, "actionpool-worldmodel: %s\n", node.error().message.c_str());
    return 1;
  }
  auto service = worldmodel::WorldModelService::create(*node.value(), {.database_url = url});
  if (!service.ok()) {
    node.value()->log().error("start_failed", {{"message", service.error().message}});
    return 1;
  }
  loop.stop_on_signals([&](int sig) { node.value()->log().info("signal", {{"signal", sig}}); });
  runtime::print_ready(*node.value());
  loop.run();
  return 0;
}
