// actionpool validate FILE... : check Task, Action, EL and aPlan XML files.
#include <filesystem>
#include <optional>

#include "actionpool/cli/command.hpp"
#include "actionpool/cli/validate.hpp"

namespace {

using namespace actionpool;

constexpr std::string_view kUsage =
    "usage: actionpool validate [--library DIR] FILE...\n"
    "\n"
    "Checks Task, Action, EL (ELheader) and aPlan (Plan) XML files; the kind is told by the root\n"
    "element. A FILE that is a folder stands for every *.xml file below it. A Task's Action\n"
    "files, an Action's EL and workTask files and an EL's response files are looked up in the\n"
    "task library and checked too.\n"
    "\n"
    "  --library DIR  the task library: a checkout (DIR/tasks/actions, ...) or its tasks folder\n"
    "                 (DIR/actions, DIR/els, DIR/tasks, DIR/worktasks). Default: the checkout\n"
    "                 holding this executable, else the one at or above the current directory.\n"
    "\n"
    "Prints file:line: error|warning: message lines and a summary. Exit status: 0 all files\n"
    "valid (warnings allowed), 1 some file invalid, 2 bad command line.\n";

int run(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> library_dir;
  std::vector<std::filesystem::path> files;
  bool options = true;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (options && a == "--") {
      options = false;
    } else if (options && a == "--library") {
      if (i + 1 == args.size()) {
        err << "actionpool validate: --library needs a folder\n\n" << kUsage;
        return cli::kExitUsage;
      }
      library_dir = args[++i];
    } else if (options && a.rfind("--library=", 0) == 0) {
      library_dir = a.substr(10);
    } else if (options && a.size() > 1 && a[0] == '-') {
      err << "actionpool validate: unknown option '" << a << "'\n\n" << kUsage;
      return cli::kExitUsage;
    } else {
      files.emplace_back(a);
    }
  }
  if (files.empty()) {
    err << "actionpool validate: no files given\n\n" << kUsage;
    return cli::kExitUsage;
  }
  std::optional<proto::Library> library;
  if (library_dir) {
    library = cli::library_in(*library_dir);
    if (!library) {
      err << "actionpool validate: '" << library_dir->string()
          << "' is not a task library (neither tasks/actions nor actions in it)\n";
      return cli::kExitUsage;
    }
  } else {
    std::error_code ec;
    std::vector<std::filesystem::path> starts;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) starts.push_back(exe.parent_path());
    starts.push_back(std::filesystem::current_path(ec));
    library = cli::find_library(starts);
    if (!library) {
      err << "actionpool validate: no task library found (tasks/actions beside the executable or at "
             "or above the current directory); pass --library DIR\n";
      return cli::kExitUsage;
    }
  }
  return cli::validate_files(files, *library, out);
}

const cli::Registrar registrar{{"validate", "check Task, Action, EL and aPlan XML files", kUsage, &run}};

}  // namespace
