#pragma once
// The launcher (`actionpool up`, services/launcher/README.md): resolves the robot config's
// endpoints into a run dir, starts the private PostgreSQL unless DATABASE_URL is set, starts every
// service of the robot as a child process with one robot clock (ACTIONPOOL_EPOCH /
// ACTIONPOOL_TIME_SCALE), waits for each one's `ready` line and first heartbeat and prints one
// status line per service, restarts a child that ends with exponential backoff (and says why),
// keeps <run dir>/state.json current, and on shutdown stops everything within the bound: SIGTERM
// to each child's process group, SIGKILL after stop_timeout. Children get PR_SET_PDEATHSIG
// (SIGKILL), so even a launcher killed with -9 leaves no orphan. Loop thread only.
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "actionpool/launcher/resolve.hpp"
#include "actionpool/launcher/state.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/runtime/loop.hpp"

namespace actionpool::launcher {

struct ServiceSpec {
  std::string node;                 // "hal", "pool.base", ...
  std::filesystem::path executable; // <bin>/actionpool-<service>
  std::vector<std::string> args;    // after --robot FILE, e.g. {"--resource", "base"}
};

// The services of a robot, in start order: hal, worldmodel, perception, one pool per Resource,
// listener, and the gateway if the config names one. Those whose executable is not in bin_dir
// are left out and named in `missing`.
std::vector<ServiceSpec> services_of(const proto::RobotConfig& config, const std::filesystem::path& bin_dir,
                                     std::vector<std::string>* missing = nullptr);

struct LaunchOptions {
  std::filesystem::path robot_file;
  std::filesystem::path run_dir = default_run_dir();
  std::filesystem::path bin_dir;            // where actionpool-<service> are
  std::filesystem::path source_dir;         // the checkout (db/cluster.sh)
  Transport transport = Transport::ipc;
  std::optional<double> time_scale;         // default: the robot config's
  bool database = true;                     // start db/cluster.sh unless DATABASE_URL is set
  std::filesystem::path database_dir;       // cluster.sh's DIR; default <source>/var/pg
  std::vector<std::string> only;            // start only these nodes (empty: all)
  double ready_timeout = 30;                // wall s for `ready` and the first heartbeat
  double stop_timeout = 4;                  // wall s from SIGTERM to SIGKILL
  double backoff_initial = 0.25;            // wall s before the first restart, doubled per crash ...
  double backoff_max = 8;                   // ... up to this
  double stable_after = 30;                 // a child up this long has its backoff reset
  // Tasks started once every service is up: "NAME" (pool base) or "NAME@POOL".
  std::vector<std::string> tasks;
  std::vector<std::string> hints;           // lines printed after that (what to try)
};

class Launcher {
 public:
  // `out` gets the status lines (people); the JSON log goes to stderr.
  Launcher(runtime::Loop& loop, LaunchOptions options, std::ostream& out);
  ~Launcher();  // shutdown()
  Launcher(const Launcher&) = delete;
  Launcher& operator=(const Launcher&) = delete;

  // Resolves, starts the database and every service (returns once all are spawned; their
  // readiness is reported on the loop). Refuses when a stack is already up in the run dir.
  proto::Status start();
  // Stops every child within stop_timeout (+ a SIGKILL), the database if it started it, and
  // removes the state file. Blocks; call after the loop has stopped (or from its thread).
  void shutdown();
  const StackState& state() const;
  bool all_up() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The whole of `actionpool up`: a loop on this thread, SIGINT/SIGTERM → shutdown. Exit code.
int run_up(const LaunchOptions& options, std::ostream& out, std::ostream& err);

}  // namespace actionpool::launcher
