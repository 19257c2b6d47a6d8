// actionpool-pool --robot FILE --resource base|ptu: the Action pool service of one Resource
// (services/pool, SPEC §3). Prints one line "ready pool.<resource> <requests> <events>" once
// bound; logs are JSON lines on stderr; SIGINT/SIGTERM stop it. DATABASE_URL, when set, keeps the
// learned statistics in PostgreSQL.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "actionpool/pool/pool_service.hpp"
#include "actionpool/runtime/clock.hpp"
#include "actionpool/runtime/log.hpp"

using namespace actionpool;

int main(int argc, char** argv) {
  std::string robot_file, resource = "base";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--robot") == 0 && i + 1 < argc) robot_file = argv[++i];
    else if (std::strcmp(argv[i], "--resource") == 0 && i + 1 < argc) resource = argv[++i];
    else robot_file.clear(), i = argc;
  }
  if (robot_file.empty()) {
    std::fprintf(stderr, "usage: actionpool-pool --robot FILE [--resource base|ptu]\n");
    return 2;
  }
  runtime::Log log("pool." + resource);
  auto config = proto::load_robot_config(robot_file);
  if (!config) {
    log.error("config", {{"file", robot_file}, {"message", config.diagnostics.str()}});
    return 2;
  }
  auto clock = runtime::Clock::from_environment(config.value->time_scale);
  if (!clock.ok()) {
    log.error("clock", {{"message", clock.error().message}});
    return 2;
  }
  runtime::Loop loop(clock.value());
  pool::PoolServiceOptions options;
  options.config = *config.value;
  options.resource = resource;
  if (const char* url = std::getenv("DATABASE_URL")) options.database_url = url;
  auto service = pool::PoolService::create(loop, std::move(options));
  if (!service.ok()) {
    log.error("start", {{"message", service.error().message}, {"source", service.error().source}});
    return 1;
  }
  auto& node = service.value()->node();
  std::printf("ready %s %s %s\n", node.name().c_str(), node.request_endpoint().c_str(), node.event_endpoint().c_str());
  std::fflush(stdout);
  node.log().info("ready", {{"requests", node.request_endpoint()}, {"events", node.event_endpoint()}});
  loop.stop_on_signals();
  loop.run();
  node.log().info("stopped");
  return 0;
}
