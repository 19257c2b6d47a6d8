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

// Folders stand for every *.xml file below them, in name order.
std::vector<std::filesystem::path> expand(std::span<const std::filesystem::path> paths) {
  std::vector<std::filesystem::path> files;
  for (const std::filesystem::path& p : paths) {
    std::error_code ec;
    if (!std::filesystem::is_directory(p, ec)) {
      files.push_back(p);
      continue;
    }
    std::vector<std::filesystem::path> found;
    for (auto it = std::filesystem::recursive_directory_iterator(p, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_regular_file(ec) && it->path().extension() == ".xml") found.push_back(it->path());
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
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
  const std::vector<std::filesystem::path> files = expand(paths);
  std::set<std::string> printed;  // an Action named by several Tasks reports its problems once
  std::size_t valid = 0, errors = 0, warnings = 0;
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
      (d.severity == proto::Diagnostic::Severity::Error ? errors : warnings) += 1;
    }
    if (loaded && !diagnostics.has_errors()) ++valid;
  }
  const std::size_t invalid = files.size() - valid;
  out << files.size() << (files.size() == 1 ? " file" : " files") << " checked: " << valid
      << " valid, " << invalid << " invalid (" << errors << (errors == 1 ? " error, " : " errors, ")
      << warnings << (warnings == 1 ? " warning)" : " warnings)") << '\n';
  return invalid == 0 ? kExitOk : kExitFailure;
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
