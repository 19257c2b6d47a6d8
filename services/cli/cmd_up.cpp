// actionpool up [--robot FILE] [--time-scale X] [--tcp] ... : brings a robot's services up
// (services/launcher); actionpool down: stops the stack `up` started.
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>
#include <unistd.h>

#include "actionpool/cli/command.hpp"
#include "actionpool/launcher/launcher.hpp"

namespace {

using namespace actionpool;
namespace fs = std::filesystem;

constexpr std::string_view kUpUsage =
    "usage: actionpool up [--robot FILE] [--time-scale X] [--tcp] [--run-dir DIR] [--bin DIR]\n"
    "                     [--no-db] [--only NODE]... [--task NAME[@POOL]]... [--ready-timeout S]\n"
    "\n"
    "Starts every service of the robot as a child process — hal, worldmodel, perception, one\n"
    "pool per Resource, listener — with their endpoints resolved into the run dir, prints one\n"
    "status line per service once it is up, restarts a service that dies (exponential backoff),\n"
    "and runs until Ctrl-C (or SIGTERM, or `actionpool down`), which stops them all within 5 s.\n"
    "\n"
    "  --robot FILE       the robot config (default: the shipped tasks/robots/rolloottori.xml)\n"
    "  --time-scale X     robot seconds per wall second (default: the config's time_scale)\n"
    "  --tcp              tcp on free loopback ports instead of ipc:// sockets in the run dir\n"
    "  --run-dir DIR      where state.json, robot.xml, the sockets and <service>.log go\n"
    "                     (default: $ACTIONPOOL_RUN_DIR, else $XDG_RUNTIME_DIR/actionpool or\n"
    "                     /tmp/actionpool-<uid>); the other commands find the stack there\n"
    "  --bin DIR          where the actionpool-<service> executables are (default: beside this one)\n"
    "  --no-db            start no PostgreSQL (default: db/cluster.sh's private cluster, unless\n"
    "                     DATABASE_URL is set)\n"
    "  --only NODE        start only this node (repeatable), e.g. --only hal --only pool.base\n"
    "  --task NAME[@POOL] once everything is up, start this Task of the library (default pool base)\n"
    "  --ready-timeout S  seconds a service may take to become ready (default 30)\n";

constexpr std::string_view kDownUsage =
    "usage: actionpool down [--run-dir DIR] [--timeout S]\n"
    "\n"
    "Stops the stack that `actionpool up` started (SIGTERM to its launcher) and waits until it is\n"
    "gone (default 10 s). Exit 0 when stopped or nothing ran, 1 when it did not stop in time.\n";

fs::path self_dir() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : p.parent_path();
}

int up(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  launcher::LaunchOptions o;
  o.source_dir = ACTIONPOOL_SOURCE_DIR;
  o.robot_file = o.source_dir / "tasks" / "robots" / "rolloottori.xml";
  o.bin_dir = self_dir();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 == args.size()) return std::nullopt;
      return args[++i];
    };
    auto number = [&](double& into) {
      auto v = value();
      if (!v) return false;
      try {
        std::size_t used = 0;
        into = std::stod(*v, &used);
        return used == v->size() && into > 0;
      } catch (const std::exception&) {
        return false;
      }
    };
    if (a == "--help" || a == "-h") {
      out << kUpUsage;
      return cli::kExitOk;
    } else if (a == "--tcp") {
      o.transport = launcher::Transport::tcp;
    } else if (a == "--no-db") {
      o.database = false;
    } else if (a == "--robot" || a == "--run-dir" || a == "--bin" || a == "--only" || a == "--task") {
      auto v = value();
      if (!v) {
        err << "actionpool up: " << a << " needs a value\n\n" << kUpUsage;
        return cli::kExitUsage;
      }
      if (a == "--robot") o.robot_file = *v;
      else if (a == "--run-dir") o.run_dir = *v;
      else if (a == "--bin") o.bin_dir = *v;
      else if (a == "--task") o.tasks.push_back(*v);
      else o.only.push_back(*v);
    } else if (a == "--time-scale" || a == "--ready-timeout") {
      double x = 0;
      if (!number(x)) {
        err << "actionpool up: " << a << " needs a positive number\n\n" << kUpUsage;
        return cli::kExitUsage;
      }
      if (a == "--time-scale") o.time_scale = x;
      else o.ready_timeout = x;
    } else {
      err << "actionpool up: unknown option '" << a << "'\n\n" << kUpUsage;
      return cli::kExitUsage;
    }
  }
  // What to try next, with the command as this shell can type it.
  std::string self = (self_dir() / "actionpool").string();
  std::error_code ec;
  const auto rel = fs::relative(self, fs::current_path(), ec);
  if (!ec && !rel.empty() && rel.string().rfind("..", 0) != 0) self = rel.string();
  o.hints = {"try, in another terminal:"};
  if (o.run_dir != launcher::default_run_dir()) o.hints.push_back("  export ACTIONPOOL_RUN_DIR=" + o.run_dir.string());
  o.hints.insert(o.hints.end(), {
             "  " + self + " pools                    the pools, their policy and running Action",
             "  " + self + " tasks list               every Task; tasks show ID for its Actions",
             "  " + self + " tasks start fetchDrink   start another Task (tasks remove ID removes it)",
             "  " + self + " listeners                the Event Listeners the running Actions started",
             "  " + self + " world list               the world model's objects",
             "  " + self + " events                   a live tail of everything that happens",
             "  the REST API: the gateway's address is on its line above; every change needs",
             "  -H \"Authorization: Bearer $(cat " + (o.run_dir / "token").string() + ")\"  (services/gateway/README.md)",
             "Ctrl-C stops the robot."});
  return launcher::run_up(o, out, err);
}

int down(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  fs::path run_dir = launcher::default_run_dir();
  double timeout = 10;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      out << kDownUsage;
      return cli::kExitOk;
    } else if (args[i] == "--run-dir" && i + 1 < args.size()) {
      run_dir = args[++i];
    } else if (args[i] == "--timeout" && i + 1 < args.size()) {
      timeout = std::atof(args[++i].c_str());
    } else {
      err << "actionpool down: unknown option '" << args[i] << "'\n\n" << kDownUsage;
      return cli::kExitUsage;
    }
  }
  auto s = launcher::read_state(run_dir);
  if (!s.ok()) {
    out << "nothing to stop: " << s.error().message << "\n";
    return cli::kExitOk;
  }
  const auto pid = static_cast<pid_t>(s.value().launcher_pid);
  ::kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (launcher::process_alive(pid)) {
    if (std::chrono::steady_clock::now() >= deadline) {
      err << "actionpool down: the launcher (pid " << pid << ") did not stop within " << timeout << " s\n";
      return cli::kExitFailure;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  out << "stopped the " << s.value().robot << " stack (launcher pid " << pid << ")\n";
  return cli::kExitOk;
}

const cli::Registrar up_registrar{{"up", "start every service of a robot and keep them running", kUpUsage, &up}};
const cli::Registrar down_registrar{{"down", "stop the stack `actionpool up` started", kDownUsage, &down}};

}  // namespace
