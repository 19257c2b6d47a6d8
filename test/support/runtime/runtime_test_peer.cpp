// The peer in another process for the runtime's tests and benchmarks: a KvService on a Node.
// Prints one JSON line {"requests":…,"events":…,"pid":…} once bound, then serves until SIGINT or
// SIGTERM (exit 0) — or crashes on `--crash-after-set`, to play a dead peer.
// Usage: runtime_test_peer [--name N] [--requests EP] [--events EP] [--heartbeat SECONDS]
#include <cstdio>
#include <cstring>
#include <string>

#include "actionpool/runtime/node.hpp"
#include "kv_service.hpp"

int main(int argc, char** argv) {
  using namespace actionpool;
  runtime::NodeOptions options;
  options.name = "peer";
  options.requests = "tcp://127.0.0.1:*";
  options.events = "tcp://127.0.0.1:*";
  options.heartbeat_interval = 0.1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--name") options.name = v;
    else if (k == "--requests") options.requests = v;
    else if (k == "--events") options.events = v;
    else if (k == "--heartbeat") options.heartbeat_interval = std::stod(v);
    else {
      std::fprintf(stderr, "runtime_test_peer: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  auto clock = runtime::Clock::from_environment();
  if (!clock.ok()) {
    std::fprintf(stderr, "runtime_test_peer: %s\n", clock.error().message.c_str());
    return 2;
  }
  runtime::Loop loop(clock.value());
  auto node = runtime::Node::create(loop, options);
  if (!node.ok()) {
    std::fprintf(stderr, "runtime_test_peer: %s\n", node.error().message.c_str());
    return 1;
  }
  test::KvService service(*node.value());
  loop.stop_on_signals([&](int sig) { node.value()->log().info("signal", {{"signal", sig}}); });
  std::printf("{\"requests\":\"%s\",\"events\":\"%s\",\"pid\":%d}\n", node.value()->request_endpoint().c_str(),
              node.value()->event_endpoint().c_str(), static_cast<int>(::getpid()));
  std::fflush(stdout);
  loop.run();
  return 0;
}
