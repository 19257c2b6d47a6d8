// A stand-in for a service process, for the launcher's tests until (and beside) the real ones:
// it keeps the service contract (S-contract.md) — `--robot FILE [--resource NAME]`, its endpoints
// from the robot config, JSON logs on stderr, one `ready <node> <requests> <events>` line on
// stdout once bound, heartbeats, a clean stop on SIGINT/SIGTERM — and serves the runtime test
// peer's key-value requests. Its node is named after the executable it is started as
// (actionpool-hal -> hal, actionpool-pool --resource base -> pool.base) or by --node.
// Pool nodes and the listener answer the command-line client's requests (fake_pool.hpp).
// --exit-after S: exits with status 3 after S wall seconds (a crashing service).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "actionpool/launcher/resolve.hpp"
#include "actionpool/runtime/node.hpp"
#include "fake_pool.hpp"
#include "kv_service.hpp"

int main(int argc, char** argv) {
  using namespace actionpool;
  std::string robot, resource, node_name, self = std::filesystem::path(argv[0]).filename().string();
  double exit_after = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--robot") robot = v;
    else if (k == "--resource") resource = v;
    else if (k == "--node") node_name = v;
    else if (k == "--exit-after") exit_after = std::stod(v);
    else {
      std::fprintf(stderr, "%s: unknown option %s\n", self.c_str(), k.c_str());
      return 2;
    }
  }
  if (node_name.empty()) {
    std::string svc = self.rfind("actionpool-", 0) == 0 ? self.substr(11) : self;
    node_name = svc == "pool" ? launcher::pool_node(resource) : svc;
  }
  auto cfg = proto::load_robot_config(robot);
  if (!cfg) {
    std::fprintf(stderr, "%s: %s\n", self.c_str(), cfg.diagnostics.str().c_str());
    return 2;
  }
  const auto nodes = launcher::node_endpoints(*cfg.value);
  auto it = nodes.find(node_name);
  if (it == nodes.end()) {
    std::fprintf(stderr, "%s: the robot config has no node %s\n", self.c_str(), node_name.c_str());
    return 2;
  }
  auto clock = runtime::Clock::from_environment(cfg.value->time_scale);
  if (!clock.ok()) {
    std::fprintf(stderr, "%s: %s\n", self.c_str(), clock.error().message.c_str());
    return 2;
  }
  runtime::Loop loop(clock.value());
  runtime::NodeOptions options;
  options.name = node_name;
  options.requests = it->second.requests;
  options.events = it->second.events;
  options.heartbeat_interval = 0.1;
  auto node = runtime::Node::create(loop, options);
  if (!node.ok()) {
    std::fprintf(stderr, "%s: %s\n", self.c_str(), node.error().message.c_str());
    return 1;
  }
  test::KvService service(*node.value());
  // A pool node or the listener also answers what the command-line client asks them.
  std::unique_ptr<test::FakePool> pool;
  if (node_name.rfind("pool.", 0) == 0) pool = std::make_unique<test::FakePool>(*node.value(), node_name.substr(5));
  if (node_name == "listener") test::fake_listener(*node.value());
  loop.stop_on_signals([&](int sig) { node.value()->log().info("signal", {{"signal", sig}}); });
  if (exit_after > 0) loop.call_at(loop.now() + exit_after * clock.value().time_scale(), [] { std::_Exit(3); });
  std::printf("ready %s %s %s\n", node_name.c_str(), node.value()->request_endpoint().c_str(),
              node.value()->event_endpoint().c_str());
  std::fflush(stdout);
  loop.run();
  return 0;
}
