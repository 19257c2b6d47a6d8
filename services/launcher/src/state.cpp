#include "actionpool/launcher/state.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace actionpool::launcher {

namespace fs = std::filesystem;
using nlohmann::json;
using proto::ErrorCode;
using proto::make_error;

const ServiceState* StackState::service(const std::string& node) const {
  for (const auto& s : services)
    if (s.node == node) return &s;
  return nullptr;
}

json to_json(const StackState& s) {
  json services = json::array();
  for (const auto& v : s.services)
    services.push_back({{"node", v.node}, {"executable", v.executable}, {"pid", v.pid}, {"requests", v.requests},
                        {"events", v.events}, {"state", v.state}, {"restarts", v.restarts}, {"last_exit", v.last_exit}});
  return {{"launcher_pid", s.launcher_pid}, {"robot", s.robot},       {"robot_file", s.robot_file},
          {"resolved_file", s.resolved_file}, {"run_dir", s.run_dir}, {"transport", s.transport},
          {"epoch", s.epoch},               {"time_scale", s.time_scale}, {"database_url", s.database_url},
          {"services", services}};
}

proto::Result<StackState> stack_state_from_json(const json& j) {
  try {
    StackState s;
    s.launcher_pid = j.at("launcher_pid").get<std::int64_t>();
    s.robot = j.at("robot").get<std::string>();
    s.robot_file = j.at("robot_file").get<std::string>();
    s.resolved_file = j.at("resolved_file").get<std::string>();
    s.run_dir = j.at("run_dir").get<std::string>();
    s.transport = j.value("transport", "ipc");
    s.epoch = j.at("epoch").get<double>();
    s.time_scale = j.at("time_scale").get<double>();
    s.database_url = j.value("database_url", "");
    for (const auto& v : j.at("services")) {
      ServiceState x;
      x.node = v.at("node").get<std::string>();
      x.executable = v.value("executable", "");
      x.pid = v.value("pid", std::int64_t{0});
      x.requests = v.value("requests", "");
      x.events = v.value("events", "");
      x.state = v.value("state", "");
      x.restarts = v.value("restarts", 0);
      x.last_exit = v.value("last_exit", "");
      s.services.push_back(std::move(x));
    }
    return s;
  } catch (const json::exception& e) {
    return make_error(ErrorCode::InvalidArgument, std::string("malformed state file: ") + e.what());
  }
}

fs::path default_run_dir() {
  if (const char* d = std::getenv("ACTIONPOOL_RUN_DIR"); d && *d) return fs::path(d);
  if (const char* x = std::getenv("XDG_RUNTIME_DIR"); x && *x) return fs::path(x) / "actionpool";
  return fs::path("/tmp") / ("actionpool-" + std::to_string(::getuid()));
}

fs::path state_file(const fs::path& run_dir) { return run_dir / "state.json"; }

proto::Status write_state(const StackState& s) {
  const fs::path file = state_file(s.run_dir);
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << to_json(s).dump(2) << "\n";
    if (!out) return make_error(ErrorCode::Unavailable, "cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) return make_error(ErrorCode::Unavailable, "cannot write " + file.string() + ": " + ec.message());
  return {};
}

bool process_alive(std::int64_t pid) {
  if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM)) return false;
  // A zombie (ended, not yet reaped — a container's pid 1 may never reap it) is not running.
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return true;
  const auto close = text.rfind(')');
  return close == std::string::npos || close + 2 >= text.size() || text[close + 2] != 'Z';
}

proto::Result<StackState> read_state(const fs::path& run_dir) {
  const fs::path file = state_file(run_dir);
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::NotFound, "no stack is up: " + file.string() + " does not exist");
  std::stringstream ss;
  ss << in.rdbuf();
  json j = json::parse(ss.str(), nullptr, false);
  if (j.is_discarded()) return make_error(ErrorCode::InvalidArgument, "malformed state file " + file.string());
  auto s = stack_state_from_json(j);
  if (!s.ok()) return s;
  if (!process_alive(s.value().launcher_pid))
    return make_error(ErrorCode::Unavailable, "the stack in " + run_dir.string() + " is not running (its launcher, pid " +
                                                  std::to_string(s.value().launcher_pid) + ", is gone)");
  return s;
}

}  // namespace actionpool::launcher
