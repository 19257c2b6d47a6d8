// Endpoint resolution (services/launcher/resolve.hpp) and the tests' stack helper
// (test/support/service_stack.hpp) over real processes: placeholders become ipc:// (or free tcp)
// endpoints every service agrees on, relative paths keep their meaning, services started with
// the resolved copy answer on them, and the helper leaves no process and no directory behind.
#include <doctest/doctest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>

#include "actionpool/runtime/client.hpp"
#include "kv_service.hpp"
#include "service_stack.hpp"

using namespace actionpool;
namespace fs = std::filesystem;

TEST_CASE("resolve: every placeholder of the shipped robot becomes a distinct ipc endpoint in the run dir") {
  const fs::path dir = test::make_temp_dir();
  auto r = launcher::resolve_robot_config(test::shipped_robot(), dir);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  const auto& robot = r.value();
  CHECK(robot.file == fs::absolute(dir) / "robot.xml");
  CHECK(fs::exists(robot.file));
  for (const char* node : {"hal", "pool.base", "pool.ptu", "worldmodel", "listener", "perception"}) {
    REQUIRE_MESSAGE(robot.nodes.count(node) == 1, node);
    CHECK(robot.nodes.at(node).requests == "ipc://" + (fs::absolute(dir) / (std::string(node) + ".req")).string());
    CHECK(robot.nodes.at(node).events == "ipc://" + (fs::absolute(dir) / (std::string(node) + ".pub")).string());
  }
  // The gateway speaks HTTP: a free tcp port, never 0.
  const auto gw = robot.nodes.at("gateway").requests;
  CHECK(gw.rfind("http://127.0.0.1:", 0) == 0);
  CHECK_FALSE(launcher::is_placeholder(gw));
  // Relative paths mean what they meant in the original: the library and the world file.
  CHECK(robot.config.library.task_dirs.at(0) == (fs::absolute(ACTIONPOOL_SOURCE_DIR "/tasks/tasks")).lexically_normal());
  CHECK(fs::exists(robot.config.resolve(*robot.config.driver.get("world"))));
  fs::remove_all(dir);
}

TEST_CASE("resolve: --tcp gives distinct free ports; an endpoint with a port is kept") {
  const fs::path dir = test::make_temp_dir();
  auto r = launcher::resolve_robot_config(test::shipped_robot(), dir, launcher::Transport::tcp);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  std::set<std::string> seen;
  for (const auto& [node, ep] : r.value().nodes) {
    for (const auto& e : {ep.requests, ep.events}) {
      if (e.empty()) continue;
      CHECK_MESSAGE(!launcher::is_placeholder(e), node);
      CHECK_MESSAGE(seen.insert(e).second, "endpoint used twice: " << e);
    }
  }
  CHECK(r.value().nodes.at("pool.base").requests.rfind("tcp://127.0.0.1:", 0) == 0);
  // Resolving the resolved copy changes nothing (no placeholder left).
  const fs::path dir2 = test::make_temp_dir();
  auto again = launcher::resolve_robot_config(r.value().file, dir2);
  REQUIRE(again.ok());
  CHECK(again.value().nodes.at("pool.base").requests == r.value().nodes.at("pool.base").requests);
  CHECK(again.value().config.library.task_dirs == r.value().config.library.task_dirs);
  fs::remove_all(dir);
  fs::remove_all(dir2);
}

TEST_CASE("resolve: a bad robot file or a too long ipc path is an error naming it") {
  const fs::path dir = test::make_temp_dir();
  auto missing = launcher::resolve_robot_config(dir / "nope.xml", dir);
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == proto::ErrorCode::InvalidArgument);
  CHECK(missing.error().message.find("nope.xml") != std::string::npos);
  const fs::path deep = dir / std::string(100, 'd');
  auto too_long = launcher::resolve_robot_config(test::shipped_robot(), deep);
  REQUIRE_FALSE(too_long.ok());
  CHECK(too_long.error().message.find("--tcp") != std::string::npos);
  // ... and tcp works from the same directory.
  CHECK(launcher::resolve_robot_config(test::shipped_robot(), deep, launcher::Transport::tcp).ok());
  fs::remove_all(dir);
}

TEST_CASE("stack: services started with the resolved copy answer on its endpoints; nothing is left behind") {
  fs::path dir;
  pid_t hal = 0, pool = 0;
  {
    test::ServiceStack stack;
    dir = stack.dir();
    const auto line = stack.start("hal", ACTIONPOOL_STANDIN, {"--node", "hal"});
    CHECK(line == "ready hal " + stack.endpoints("hal").requests + " " + stack.endpoints("hal").events);
    stack.start("pool.base", ACTIONPOOL_STANDIN, {"--node", "pool.base"});
    hal = stack.process("hal").pid();
    pool = stack.process("pool.base").pid();
    for (const char* node : {"hal", "pool.base"}) {
      runtime::SyncClient c({.name = "t", .endpoint = stack.endpoints(node).requests, .timeout = 5.0, .retries = 0, .sockets = {}});
      REQUIRE(c.call(test::kv::Set{"k", 4}).ok());
      auto got = c.call(test::kv::Get{"k"});
      REQUIRE(got.ok());
      CHECK(got.value().value == 4);
    }
    CHECK_THROWS_WITH_AS(stack.start("hal", ACTIONPOOL_STANDIN), doctest::Contains("already started"), std::runtime_error);
    // A stop is clean (SIGTERM, exit 0), and the node can start again.
    auto st = stack.stop("hal");
    REQUIRE(st.has_value());
    CHECK(WIFEXITED(*st));
    CHECK(WEXITSTATUS(*st) == 0);
    stack.start("hal", ACTIONPOOL_STANDIN, {"--node", "hal"});
    hal = stack.process("hal").pid();
  }
  CHECK(::kill(hal, 0) == -1);
  CHECK(::kill(pool, 0) == -1);
  CHECK_FALSE(fs::exists(dir));
}

TEST_CASE("stack: a service that exits or is silent fails its start with the reason") {
  test::ServiceStackOptions options;
  options.ready_timeout = 3;
  test::ServiceStack stack(test::shipped_robot(), options);
  CHECK_THROWS_WITH_AS(stack.start("nobody", ACTIONPOOL_STANDIN, {"--node", "nobody"}),
                       doctest::Contains("exited before it was ready"), std::runtime_error);
  const fs::path silent = stack.dir() / "silent.sh";
  {
    std::ofstream(silent) << "#!/bin/sh\nexec sleep 30\n";
  }
  fs::permissions(silent, fs::perms::owner_all);
  CHECK_THROWS_WITH_AS(stack.start("silent", silent.string()), doctest::Contains("printed no ready line"),
                       std::runtime_error);
}
