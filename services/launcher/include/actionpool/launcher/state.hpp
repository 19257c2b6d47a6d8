#pragma once
// The state file of a running stack (services/launcher/README.md): `actionpool up` writes
// <run dir>/state.json — the robot, the resolved config, the clock, every service's node, pid,
// endpoints and state — and rewrites it (atomically) whenever a service changes. The command-line
// client reads it to find the stack without options. The run dir is $ACTIONPOOL_RUN_DIR, else
// $XDG_RUNTIME_DIR/actionpool (or /tmp/actionpool-<uid>): one stack per user and machine.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "actionpool/proto/result.hpp"

namespace actionpool::launcher {

struct ServiceState {
  std::string node;         // "hal", "pool.base", ...
  std::string executable;
  std::int64_t pid = 0;     // 0 while not running
  std::string requests;     // its ROUTER
  std::string events;       // its PUB
  std::string state;        // "starting", "up", "silent", "restarting", "failed", "stopped"
  int restarts = 0;
  std::string last_exit;    // why it last ended, e.g. "killed by signal 9"
};

struct StackState {
  std::int64_t launcher_pid = 0;
  std::string robot;            // the robot's name
  std::string robot_file;       // the file `up` was given
  std::string resolved_file;    // <run dir>/robot.xml, what every service got as --robot
  std::string run_dir;
  std::string transport;        // "ipc" or "tcp"
  double epoch = 0;             // ACTIONPOOL_EPOCH
  double time_scale = 1;        // ACTIONPOOL_TIME_SCALE
  std::string database_url;     // "" = none
  std::vector<ServiceState> services;

  const ServiceState* service(const std::string& node) const;
};

nlohmann::json to_json(const StackState& s);
proto::Result<StackState> stack_state_from_json(const nlohmann::json& j);

std::filesystem::path default_run_dir();
std::filesystem::path state_file(const std::filesystem::path& run_dir);

// Writes <run dir>/state.json atomically (a temporary file renamed over it).
proto::Status write_state(const StackState& s);
// Reads it: not_found when there is none, unavailable when its launcher is no longer running
// (a stale file), bad_request when it does not parse.
proto::Result<StackState> read_state(const std::filesystem::path& run_dir);

bool process_alive(std::int64_t pid);

}  // namespace actionpool::launcher
