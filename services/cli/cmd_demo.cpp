// actionpool demo : the embedded Action pool demo (demo/demo.hpp) with the aPlan interpreter.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>

#include "actionpool/cli/command.hpp"
#include "actionpool/demo/demo.hpp"
#include "actionpool/engine/interpreter_plan_runner.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/proto/xml.hpp"
#include "actionpool/utasks/basic_utasks.hpp"

namespace {

using namespace actionpool;

constexpr std::string_view kUsage =
    "usage: actionpool demo [--root DIR] [--until SECONDS] [--winners-only]\n"
    "\n"
    "Runs one base Action pool on simulated time (no simulator needed: straight-line motion at\n"
    "1 m/s): the shipped periodic Task 'patrol', then 'fetchDrink' (higher priority, preempts\n"
    "it; water or coffee, whichever is cheaper from where the robot is), then the single Action\n"
    "'CheckStove'. Every pool event is printed with its time stamp, selections with the λ terms\n"
    "of thesis eq. 5.1 for every candidate.\n"
    "\n"
    "  --root DIR       checkout holding tasks/ (default: found above the executable or cwd)\n"
    "  --until SECONDS  simulated time to run (default 90)\n"
    "  --winners-only   print only the winner's λ terms under each selection\n";

// The demo robot has no devices: its aPlans only use the basic uTasks (Sleep, ...).
class NoDevices final : public hal::Robot {
 public:
  std::string name() const override { return "demo"; }
  hal::Resource* resource(std::string_view) override { return nullptr; }
  hal::Localization* localization() override { return nullptr; }
  hal::Laser* laser() override { return nullptr; }
  hal::Camera* camera() override { return nullptr; }
  hal::Bumper* bumper() override { return nullptr; }
  hal::Speaker* speaker() override { return nullptr; }
  hal::WorldAccess* world() override { return nullptr; }
};

// The engine's interpreter runner on the device-less demo robot, which it keeps alive.
class DemoRunner final : public engine::PlanRunner {
 public:
  DemoRunner(hal::EventLoop& loop, const std::filesystem::path& root)
      : runner_(loop, robot_, proto::Library::shipped(root), utasks::register_basic_utasks) {}
  std::unique_ptr<engine::PlanRun> start(const proto::Plan& plan, const proto::ValueMap& params,
                                         std::function<void(engine::PlanResult)> done) override {
    return runner_.start(plan, params, std::move(done));
  }

 private:
  NoDevices robot_;  // declared first: the runner's interpreter refers to it
  engine::InterpreterPlanRunner runner_;
};

std::optional<std::filesystem::path> find_root() {
  std::vector<std::filesystem::path> starts;
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) starts.push_back(exe.parent_path());
  starts.push_back(std::filesystem::current_path(ec));
  for (auto dir : starts) {
    for (; !dir.empty(); dir = dir.parent_path()) {
      if (std::filesystem::is_directory(dir / "tasks" / "actions", ec)) return dir;
      if (dir == dir.parent_path()) break;
    }
  }
  return std::nullopt;
}

int run(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  demo::DemoOptions o;
  std::optional<std::filesystem::path> root;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out << kUsage;
      return cli::kExitOk;
    } else if (a == "--root" && i + 1 < args.size()) {
      root = args[++i];
    } else if (a == "--until" && i + 1 < args.size()) {
      const std::string& v = args[++i];
      double t = 0;
      auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), t);
      if (ec != std::errc() || p != v.data() + v.size() || !std::isfinite(t) || t <= 0) {
        err << "actionpool demo: --until needs a finite positive number of seconds, not '" << v << "'\n\n" << kUsage;
        return cli::kExitUsage;
      }
      o.until = t;
    } else if (a == "--winners-only") {
      o.all_candidates = false;
    } else {
      err << "actionpool demo: unknown argument '" << a << "'\n\n" << kUsage;
      return cli::kExitUsage;
    }
  }
  if (!root) root = find_root();
  if (!root || !std::filesystem::is_directory(*root / "tasks" / "actions")) {
    err << "actionpool demo: no task library found (use --root DIR with DIR/tasks/actions)\n";
    return cli::kExitFailure;
  }
  o.repo_root = *root;
  o.make_runner = [root = *root](hal::EventLoop& loop) -> std::unique_ptr<engine::PlanRunner> {
    return std::make_unique<DemoRunner>(loop, root);
  };
  return demo::run_demo(o, out, err) == 0 ? cli::kExitOk : cli::kExitFailure;
}

const cli::Registrar registrar{{"demo", "run the embedded Action pool demo on simulated time", kUsage, &run}};

}  // namespace
