#pragma once
// The robot configuration file (SPEC §3; thesis §6.2.1: "the same configuration file is used by all
// the APs and ELs of one robot"): the robot's name, its resources and their pools' endpoints, the
// other services' endpoints, the HAL driver by name with its parameters, the task library folders
// and the time scale. Format: tasks/robots/README.md. Load errors name file:line.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/proto/xml.hpp"

namespace actionpool::proto {

struct ResourceConfig {
  std::string name;                 // "base", "ptu"
  std::vector<std::string> aliases; // other names Actions use for it ("PS")
  std::string endpoint;             // the pool's request socket (ROUTER)
  std::string events;               // the pool's event socket (PUB)
  std::string parent;               // dependency tree (SPEC §1.1); "" = the root (base)
};

struct DriverConfig {
  std::string name = "sim";                        // HAL driver, looked up in the driver registry
  std::map<std::string, std::string> params;       // driver-specific, as written
  // Typed access; nullopt when absent, an error string when present but malformed.
  std::optional<std::string> get(std::string_view key) const;
};

struct RobotConfig {
  std::string name;
  double time_scale = 1.0;          // robot seconds per wall-clock second
  std::filesystem::path file;       // where it was loaded from
  std::filesystem::path folder;     // relative paths are relative to it
  std::vector<ResourceConfig> resources;
  std::map<std::string, std::string> services;        // "worldmodel" -> its request socket (ROUTER)
  std::map<std::string, std::string> service_events;  // "worldmodel" -> its event socket (PUB), if any
  DriverConfig driver;
  Library library;

  const ResourceConfig* resource(std::string_view name_or_alias) const;
  // A path from the file, resolved against its folder.
  std::filesystem::path resolve(const std::string& path) const;
};

// A robot configuration larger than this is refused unread (tasks/robots/README.md).
inline constexpr std::size_t kMaxRobotConfigBytes = 1024u * 1024u;

// Loads a regular file of at most kMaxRobotConfigBytes (a FIFO or device is never opened).
Loaded<RobotConfig> load_robot_config(const std::filesystem::path& file);
Loaded<RobotConfig> parse_robot_config(std::string_view xml, const std::string& file_label = "<string>",
                                       const std::filesystem::path& folder = {});

}  // namespace actionpool::proto
