// actionpool diagram FILE [-o OUT.svg] [--pool NAME] [--library DIR]: the Task's graphical
// representation (thesis §5.6.2) as SVG — the same drawing the gateway serves.
#include <filesystem>
#include <fstream>
#include <optional>

#include "actionpool/cli/command.hpp"
#include "actionpool/cli/library.hpp"
#include "actionpool/cli/validate.hpp"
#include "actionpool/diagram/task_diagram.hpp"

namespace {

using namespace actionpool;

constexpr std::string_view kUsage =
    "usage: actionpool diagram TASK.xml [-o OUT.svg] [--pool NAME] [--library DIR]\n"
    "\n"
    "Draws the Task as the thesis' swimlane diagram (§5.6.2): a lane per Action pool and one for\n"
    "the ELs, walls between the sets, alternatives side by side, EL add (solid) and remove (dashed)\n"
    "arrows, the initial and the final state. The Task's Action files are looked up in the task\n"
    "library (default: the checkout holding this executable, else the one at or above the current\n"
    "directory). Writes the SVG to OUT.svg, or to standard output.\n"
    "\n"
    "  --pool NAME  the pool the Task is started in (its initial state's lane; default base)\n"
    "\n"
    "Exit status: 0 drawn, 1 the Task could not be loaded, 2 bad command line.\n";

int run(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> file, output, library_dir;
  diagram::DiagramOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* what) -> std::optional<std::string> {
      if (i + 1 == args.size()) {
        err << "actionpool diagram: " << a << " needs " << what << "\n\n" << kUsage;
        return std::nullopt;
      }
      return args[++i];
    };
    if (a == "-o" || a == "--output") {
      auto v = value("a file name");
      if (!v) return cli::kExitUsage;
      output = *v;
    } else if (a == "--pool") {
      auto v = value("a pool name");
      if (!v) return cli::kExitUsage;
      options.pool = *v;
    } else if (a == "--library") {
      auto v = value("a folder");
      if (!v) return cli::kExitUsage;
      library_dir = *v;
    } else if (a.size() > 1 && a[0] == '-') {
      err << "actionpool diagram: unknown option '" << a << "'\n\n" << kUsage;
      return cli::kExitUsage;
    } else if (file) {
      err << "actionpool diagram: one Task file at a time\n\n" << kUsage;
      return cli::kExitUsage;
    } else {
      file = a;
    }
  }
  if (!file) {
    err << "actionpool diagram: no Task file given\n\n" << kUsage;
    return cli::kExitUsage;
  }
  std::optional<proto::Library> library = library_dir ? cli::library_in(*library_dir) : cli::default_library();
  if (!library) {
    err << "actionpool diagram: no task library found; pass --library DIR\n";
    return cli::kExitUsage;
  }
  auto task = proto::load_task(*file);
  if (!task) {
    err << task.diagnostics.str();
    return cli::kExitFailure;
  }
  proto::Diagnostics diagnostics = std::move(task.diagnostics);
  proto::resolve(*task.value, *library, diagnostics);
  for (const auto& d : diagnostics.items) err << d.str() << '\n';  // drawn anyway, unresolved marked
  const std::string svg = diagram::task_svg(*task.value, options);
  if (!output) {
    out << svg;
    return cli::kExitOk;
  }
  std::ofstream o(*output, std::ios::trunc);
  o << svg;
  if (!o) {
    err << "actionpool diagram: cannot write " << output->string() << '\n';
    return cli::kExitFailure;
  }
  out << "wrote " << output->string() << '\n';
  return cli::kExitOk;
}

const cli::Registrar registrar{{"diagram", "draw a Task as the thesis' swimlane diagram (SVG)", kUsage, &run}};

}  // namespace
