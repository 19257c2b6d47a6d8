#include "actionpool/cli/validate.hpp"

#include <algorithm>
#include <set>
#include <variant>

#include "actionpool/cli/command.hpp"
#include "actionpool/engine/check.hpp"
#include "actionpool/engine/worktask_source.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "actionpool/utasks/hal_utasks.hpp"

namespace actionpool::cli {

namespace {

namespace fs = std::filesystem;

struct Walk {
  std::vector<fs::path> files;
  proto::Diagnostics problems;  // folders that could not be read, links out of a folder
};

// Adds the *.xml files below `root`, in name order; every folder it cannot read is a problem,
// and the walk goes on. Symbolic links to folders are not followed; a linked file whose real
// path is outside `root` is refused before it is opened.
void walk(const fs::path& root, Walk& out) {
  std::vector<fs::path> found;
  std::vector<fs::path> pending{root};
  while (!pending.empty()) {
    const fs::path dir = std::move(pending.back());
    pending.pop_back();
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
      std::error_code entry_ec;
      const fs::file_status own = it->symlink_status(entry_ec);
      if (fs::is_directory(own)) {
        pending.push_back(it->path());
      } else if (it->path().extension() == ".xml") {
        if (const auto real = fs::is_symlink(own) ? proto::Library::escapes(root, it->path()) : std::nullopt) {
          out.problems.error(it->path().string(), 0,
                             "refused: it is a symbolic link to \"" + real->string() + "\", outside " +
                                 root.string() + " (path traversal)");
        } else if (!fs::is_directory(it->status(entry_ec))) {
          found.push_back(it->path());  // a FIFO or device is refused by the loader, unopened
        }
      }
    }
    if (ec) out.problems.error(dir.string(), 0, "cannot read folder: " + ec.message());
  }
  std::sort(found.begin(), found.end());
  out.files.insert(out.files.end(), found.begin(), found.end());
}

// Folders stand for every *.xml file below them.
Walk expand(std::span<const fs::path> paths) {
  Walk out;
  for (const fs::path& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      walk(p, out);
    } else {
      out.files.push_back(p);  // the loader says what is wrong with it
    }
  }
  return out;
}

// What the engine refuses beyond the loader (engine/check.hpp), as diagnostics.
void add_problems(const std::vector<engine::Problem>& problems, const std::string& fallback_file,
                  proto::Diagnostics& diagnostics) {
  for (const engine::Problem& p : problems) {
    std::string message = p.error.message;
    // Inside a workTask, say where: the problem is reported at the node that calls it.
    if (p.error.source.find(" > ") != std::string::npos) message = p.error.source + ": " + message;
    diagnostics.error(p.file.empty() ? fallback_file : p.file, p.line, std::move(message));
  }
}

}  // namespace

int validate_files(std::span<const std::filesystem::path> paths, const proto::Library& library,
                   std::ostream& out) {
  const Walk found = expand(paths);
  const std::vector<fs::path>& files = found.files;
  std::set<std::string> printed;  // an Action named by several Tasks reports its problems once
  std::size_t valid = 0, errors = 0, warnings = 0;
  std::size_t unread = found.problems.suppressed_errors;
  for (const proto::Diagnostic& d : found.problems.items) {
    out << d.str() << '\n';
    unread += proto::Diagnostics::is_cap_notice(d) ? 0 : 1;
  }
  errors += unread;
  // The uTasks every robot registers and the library's workTasks: what the pool's interpreter uses.
  hal::UTaskRegistry utasks;
  utasks::register_basic_utasks(utasks);
  utasks::register_hal_utasks(utasks);
  const engine::LibraryWorkTaskSource worktasks(library);
  const engine::CheckContext engine_checks{utasks, &worktasks};
  for (const std::filesystem::path& file : files) {
    proto::Loaded<proto::Document> loaded = proto::load_document(file);
    proto::Diagnostics diagnostics = std::move(loaded.diagnostics);
    if (loaded) {
      std::visit(
          [&](auto& doc) {
            using T = std::decay_t<decltype(doc)>;
            if constexpr (std::is_same_v<T, proto::Plan>) {
              proto::check_worktasks(doc, file.string(), library, diagnostics);
              if (diagnostics.has_errors()) return;
              proto::Action holder;  // a workTask is checked as the aPlan of an Action
              holder.plan = doc;
              holder.source_file = file.string();
              add_problems(engine::check_action(holder, {}, engine_checks), file.string(), diagnostics);
            } else {
              proto::resolve(doc, library, diagnostics);
              if (diagnostics.has_errors()) return;  // the engine's checks need what resolve loads
              if constexpr (std::is_same_v<T, proto::Task>) {
                add_problems(engine::check_task(doc, engine_checks), file.string(), diagnostics);
              } else if constexpr (std::is_same_v<T, proto::Action>) {
                add_problems(engine::check_action(doc, {}, engine_checks), file.string(), diagnostics);
              }
            }
          },
          *loaded.value);
    }
    for (const proto::Diagnostic& d : diagnostics.items) {
      if (!printed.insert(d.str()).second) continue;
      out << d.str() << '\n';
      if (proto::Diagnostics::is_cap_notice(d)) continue;
      (d.severity == proto::Diagnostic::Severity::Error ? errors : warnings) += 1;
    }
    errors += diagnostics.suppressed_errors;  // not printed, but found
    warnings += diagnostics.suppressed_warnings;
    if (loaded && !diagnostics.has_errors()) ++valid;
  }
  const std::size_t invalid = files.size() - valid;
  out << files.size() << (files.size() == 1 ? " file" : " files") << " checked: " << valid
      << " valid, " << invalid << " invalid (" << errors << (errors == 1 ? " error, " : " errors, ")
      << warnings << (warnings == 1 ? " warning)" : " warnings)");
  if (unread > 0) out << "; " << unread << (unread == 1 ? " entry" : " entries") << " not read";
  out << '\n';
  return invalid == 0 && unread == 0 ? kExitOk : kExitFailure;
}

std::optional<proto::Library> library_in(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::is_directory(dir / "tasks" / "actions", ec)) return proto::Library::shipped(dir);
  if (std::filesystem::is_directory(dir / "actions", ec)) {
    proto::Library library;
    library.action_dirs = {dir / "actions"};
    library.el_dirs = {dir / "els"};
    library.task_dirs = {dir / "tasks"};
    library.worktask_dirs = {dir / "worktasks"};
    return library;
  }
  return std::nullopt;
}

std::optional<proto::Library> find_library(const std::vector<std::filesystem::path>& starts) {
  for (const std::filesystem::path& start : starts) {
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::absolute(start, ec);
    if (ec) continue;
    for (int depth = 0; depth < 64 && !dir.empty(); ++depth) {
      if (std::filesystem::is_directory(dir / "tasks" / "actions", ec)) return proto::Library::shipped(dir);
      if (dir == dir.parent_path()) break;
      dir = dir.parent_path();
    }
  }
  return std::nullopt;
}

}  // namespace actionpool::cli
