#pragma once
// A stack of real service processes for a test (S-contract.md): a per-test run directory, the
// robot config resolved into it (port-0 placeholders -> ipc://<dir>/<node>.req / .pub, or tcp on
// free ports), services started as children with `--robot <resolved copy>` and one robot clock
// (ACTIONPOOL_EPOCH / ACTIONPOOL_TIME_SCALE), each start bounded by its `ready` line, and on
// destruction every child stopped (SIGTERM, then SIGKILL after the bound) and the directory
// removed. Errors throw std::runtime_error with the reason (a doctest case reports it), so
// benchmarks can use it too. Link actionpool::launcher.
//
//   test::ServiceStack stack;                                   // the shipped Rolloottori
//   stack.start("worldmodel", ACTIONPOOL_BIN_DIR "/actionpool-worldmodel");
//   stack.start("pool.base", ACTIONPOOL_BIN_DIR "/actionpool-pool", {"--resource", "base"});
//   runtime::SyncClient c({.endpoint = stack.endpoints("pool.base").requests});
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <csignal>
#include <unistd.h>

#include "actionpool/launcher/resolve.hpp"
#include "child_process.hpp"

namespace actionpool::test {

// The shipped robot files.
inline std::filesystem::path shipped_robot(const std::string& name = "rolloottori") {
#ifdef ACTIONPOOL_SOURCE_DIR
  return std::filesystem::path(ACTIONPOOL_SOURCE_DIR) / "tasks" / "robots" / (name + ".xml");
#else
  return std::filesystem::path("tasks") / "robots" / (name + ".xml");
#endif
}

// A fresh, private, short directory (ipc paths must stay under 108 characters).
inline std::filesystem::path make_temp_dir(const std::string& prefix = "ap-") {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/" + prefix + "XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
  return std::filesystem::path(buf.data());
}

struct ServiceStackOptions {
  launcher::Transport transport = launcher::Transport::ipc;
  std::optional<double> time_scale;  // default: the robot config's
  double ready_timeout = 20;         // seconds a service may take to print `ready`
  double stop_timeout = 5;           // seconds after SIGTERM before SIGKILL
};

class ServiceStack {
 public:
  explicit ServiceStack(const std::filesystem::path& robot_file = shipped_robot(), ServiceStackOptions options = {})
      : options_(options), dir_(make_temp_dir()) {
    auto r = launcher::resolve_robot_config(robot_file, dir_, options_.transport);
    if (!r.ok()) {
      remove_dir();
      throw std::runtime_error("resolving " + robot_file.string() + ": " + r.error().message);
    }
    robot_ = std::move(r.value());
    const double scale = options_.time_scale.value_or(robot_.config.time_scale);
    // One robot clock for every child: epoch now, the scale given or the config's.
    char epoch[64];
    std::snprintf(epoch, sizeof epoch, "%.6f", wall_now());
    char ts[64];
    std::snprintf(ts, sizeof ts, "%.17g", scale);
    env_ = {{"ACTIONPOOL_EPOCH", epoch}, {"ACTIONPOOL_TIME_SCALE", ts}};
  }
  ~ServiceStack() {
    stop_all();
    remove_dir();
  }
  ServiceStack(const ServiceStack&) = delete;
  ServiceStack& operator=(const ServiceStack&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& robot_file() const { return robot_.file; }
  const launcher::ResolvedRobot& robot() const { return robot_; }
  const proto::RobotConfig& config() const { return robot_.config; }
  // The environment every child gets (the robot clock); add it to processes you start yourself.
  const std::vector<std::pair<std::string, std::string>>& environment() const { return env_; }

  // A node's endpoints from the resolved config ("hal", "pool.base", "worldmodel", ...).
  const launcher::Endpoints& endpoints(const std::string& node) const {
    auto it = robot_.nodes.find(node);
    if (it == robot_.nodes.end()) throw std::runtime_error("the robot config has no node '" + node + "'");
    return it->second;
  }

  // Starts `executable --robot <resolved> args...` as `node` and waits for its `ready ...` line
  // (returned). Lines before it (there should be none) are skipped. Throws when it exits or stays
  // silent for ready_timeout.
  std::string start(const std::string& node, const std::string& executable, std::vector<std::string> args = {}) {
    if (children_.count(node)) throw std::runtime_error("service '" + node + "' is already started");
    std::vector<std::string> argv{"--robot", robot_.file.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    auto child = std::make_unique<ChildProcess>(executable, argv, env_);
    auto& c = *child;
    children_[node] = std::move(child);
    order_.push_back(node);
    for (;;) {
      auto line = c.read_line(options_.ready_timeout);
      if (!line) {
        const bool ran = c.running();
        throw std::runtime_error("service '" + node + "' (" + executable + ") " +
                                 (ran ? "printed no ready line within " + std::to_string(options_.ready_timeout) + " s"
                                      : "exited before it was ready"));
      }
      if (line->rfind("ready ", 0) == 0) return *line;
    }
  }

  ChildProcess& process(const std::string& node) {
    auto it = children_.find(node);
    if (it == children_.end()) throw std::runtime_error("service '" + node + "' was not started");
    return *it->second;
  }
  bool has(const std::string& node) const { return children_.count(node) != 0; }

  // SIGTERM, then SIGKILL after stop_timeout; returns its wait status (or nullopt if it needed
  // SIGKILL). The node can be started again afterwards.
  std::optional<int> stop(const std::string& node) {
    auto it = children_.find(node);
    if (it == children_.end()) return std::nullopt;
    it->second->signal(SIGTERM);
    auto st = it->second->wait(options_.stop_timeout);
    children_.erase(it);  // SIGKILLs and reaps a child still running
    std::erase(order_, node);
    return st;
  }

  // Stops every child, the last started first, all within one stop_timeout.
  void stop_all() {
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) children_[*it]->signal(SIGTERM);
    const double deadline = wall_now() + options_.stop_timeout;
    for (auto it = order_.rbegin(); it != order_.rend(); ++it)
      (void)children_[*it]->wait(std::max(0.0, deadline - wall_now()));
    children_.clear();  // SIGKILL for any left
    order_.clear();
  }

 private:
  static double wall_now() {
    timespec t{};
    ::clock_gettime(CLOCK_REALTIME, &t);
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
  }
  void remove_dir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  ServiceStackOptions options_;
  std::filesystem::path dir_;
  launcher::ResolvedRobot robot_;
  std::vector<std::pair<std::string, std::string>> env_;
  std::map<std::string, std::unique_ptr<ChildProcess>> children_;
  std::vector<std::string> order_;
};

}  // namespace actionpool::test
