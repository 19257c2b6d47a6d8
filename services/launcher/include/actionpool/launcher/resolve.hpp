#pragma once
// Endpoint resolution (services/launcher/README.md): the robot config's placeholder endpoints
// (port 0, e.g. `tcp://127.0.0.1:0`) become real addresses before any service starts, and a
// resolved copy of the config is written into the stack's run directory; every service is given
// that copy as --robot, so all of them agree on every address. Placeholders become
// ipc://<rundir>/<node>.req (the request socket) and ipc://<rundir>/<node>.pub (the event
// socket) — no port races — or, with Transport::tcp, tcp://127.0.0.1:<free port>. An http://
// placeholder (the gateway) always gets a free tcp port. Endpoints that name a port are kept.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/robot_config.hpp"

namespace actionpool::launcher {

enum class Transport { ipc, tcp };

struct Endpoints {
  std::string requests;  // the node's ROUTER
  std::string events;    // its PUB ("" if it has none)
};

struct ResolvedRobot {
  std::filesystem::path original;             // the robot file it was made from
  std::filesystem::path file;                 // the resolved copy: <rundir>/robot.xml
  proto::RobotConfig config;                  // the resolved copy, loaded
  std::map<std::string, Endpoints> nodes;     // "hal", "pool.base", "worldmodel", ... (proto/WIRE.md)
};

// The node name of a resource's pool: "pool.<resource>".
std::string pool_node(std::string_view resource);

// True for a placeholder endpoint: a tcp:// or http:// address whose port is 0.
bool is_placeholder(std::string_view endpoint);

// Reads `robot_file`, resolves its placeholders for `rundir` (created if missing) and writes
// <rundir>/robot.xml (atomically). Relative paths keep their meaning: the copy names the
// original's folder (<Robot folder=…>). Errors: the config's own (bad_request, file:line), an
// ipc path longer than the socket address allows (bad_request: use --tcp or a shorter dir), a
// file that cannot be written (unavailable).
proto::Result<ResolvedRobot> resolve_robot_config(const std::filesystem::path& robot_file,
                                                  const std::filesystem::path& rundir,
                                                  Transport transport = Transport::ipc);

// The nodes and endpoints of an already resolved (or fully specified) config.
std::map<std::string, Endpoints> node_endpoints(const proto::RobotConfig& config);

}  // namespace actionpool::launcher
