// actionpool sim render --world FILE [--robot FILE] --out map.png : a top view of a simulator world.
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <optional>

#include "actionpool/cli/command.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/sim/map_render.hpp"
#include "actionpool/sim/sim_robot.hpp"

namespace {

using namespace actionpool;

constexpr std::string_view kUsage =
    "usage: actionpool sim render [--world FILE] [--robot FILE] [--time T] [--width PX] --out FILE.png\n"
    "\n"
    "Draws a simulator world from above: walls, wall segments (coloured, labelled, arrow on the\n"
    "textured side), roadmap, named free locations, objects, the scripted humans and the robot.\n"
    "\n"
    "  --world FILE   a world file (hal/sim/WORLD.md); default: the robot config's world\n"
    "  --robot FILE   a robot config (tasks/robots/*.xml): draws the robot at its start pose\n"
    "  --time T       draw the humans where their scripts put them at time T [s]\n"
    "  --width PX     image width in pixels (default 900)\n"
    "  --out FILE     the PNG to write\n";

int render(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> world_file, robot_file, out_file;
  sim::MapRenderOptions opt;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> std::optional<std::string> {
      if (i + 1 == args.size()) {
        err << "actionpool sim render: " << a << " needs " << what << "\n\n" << kUsage;
        return std::nullopt;
      }
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      out << kUsage;
      return cli::kExitOk;
    } else if (a == "--world") {
      auto v = value("a file");
      if (!v) return cli::kExitUsage;
      world_file = *v;
    } else if (a == "--robot") {
      auto v = value("a file");
      if (!v) return cli::kExitUsage;
      robot_file = *v;
    } else if (a == "--out") {
      auto v = value("a file");
      if (!v) return cli::kExitUsage;
      out_file = *v;
    } else if (a == "--time" || a == "--width") {
      auto v = value("a number");
      if (!v) return cli::kExitUsage;
      try {
        std::size_t used = 0;
        const double x = std::stod(*v, &used);
        // Written so NaN fails every test: `x < 100` alone lets a NaN width through.
        if (used != v->size() || !std::isfinite(x) || (a == "--width" && !(x >= 100 && x <= 8000))) {
          throw std::invalid_argument("range");
        }
        if (a == "--time") opt.human_time = x;
        else opt.width_px = static_cast<int>(x);
      } catch (const std::exception&) {
        err << "actionpool sim render: " << a << " '" << *v << "' is not a valid number ("
            << (a == "--width" ? "100 to 8000 pixels" : "a finite time in s") << ")\n\n" << kUsage;
        return cli::kExitUsage;
      }
    } else {
      err << "actionpool sim render: unknown option '" << a << "'\n\n" << kUsage;
      return cli::kExitUsage;
    }
  }
  if (!out_file || (!world_file && !robot_file)) {
    err << "actionpool sim render: needs --out and --world or --robot\n\n" << kUsage;
    return cli::kExitUsage;
  }
  sim::World world;
  if (robot_file) {
    auto cfg = proto::load_robot_config(*robot_file);
    if (!cfg) {
      err << cfg.diagnostics.str();
      return cli::kExitFailure;
    }
    auto setup = sim::sim_setup_from_config(*cfg.value);
    if (!setup.ok()) {
      err << setup.error().message << "\n";
      return cli::kExitFailure;
    }
    auto& s = setup.value();
    world = std::move(s.world);
    opt.robot = s.params.sim.start;
    opt.robot_radius = s.params.sim.platform.radius;
    opt.title = "robot " + cfg.value->name + " in world " + world.name;
  }
  if (world_file) {
    auto w = sim::load_world(*world_file);
    err << w.diagnostics.str();
    if (!w) return cli::kExitFailure;
    world = std::move(*w.value);
    if (opt.title.empty()) opt.title = "world " + world.name;
  }
  const cv::Mat img = sim::render_map(world, opt);
  try {
    if (!cv::imwrite(out_file->string(), img, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
      err << "actionpool sim render: cannot write " << out_file->string() << "\n";
      return cli::kExitFailure;
    }
  } catch (const cv::Exception& e) {
    err << "actionpool sim render: cannot write " << out_file->string() << ": " << e.what() << "\n";
    return cli::kExitFailure;
  }
  out << "wrote " << out_file->string() << " (" << img.cols << "x" << img.rows << ")\n";
  return cli::kExitOk;
}

int run(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? err : out) << kUsage;
    return args.empty() ? cli::kExitUsage : cli::kExitOk;
  }
  if (args[0] == "render") return render(args.subspan(1), out, err);
  err << "actionpool sim: unknown action '" << args[0] << "'\n\n" << kUsage;
  return cli::kExitUsage;
}

const cli::Registrar registrar{{"sim", "simulator tools: render a world's map to a PNG", kUsage, &run}};

}  // namespace
