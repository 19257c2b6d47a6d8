// The library folders and resolving the files a Task, Action or EL names (thesis §6.2.1: "the
// directory where the Task's XML file resides can be found on the basis of the common
// configuration file").
#include <cctype>
#include <map>

#include "xml_reader.hpp"

namespace actionpool::proto {

namespace {

std::string dir_list(const std::vector<std::filesystem::path>& dirs) {
  if (dirs.empty()) return "(no library folder configured)";
  std::string out;
  for (const auto& d : dirs) {
    if (!out.empty()) out += ", ";
    out += d.string();
  }
  return out;
}

// Finds `filename` in `dirs`, reporting a refused or missing name at file:line.
std::optional<std::filesystem::path> locate(const Library& library,
                                            const std::vector<std::filesystem::path>& dirs,
                                            const std::string& filename, const char* what,
                                            const std::string& file, int line,
                                            Diagnostics& diagnostics) {
  if (auto why = Library::refusal(filename)) {
    diagnostics.error(file, line, std::string(what) + " " + xml_detail::quote(filename) +
                                      " refused: " + *why);
    return std::nullopt;
  }
  if (const auto escaped = library.outside(dirs, filename)) {
    diagnostics.error(file, line, std::string(what) + " " + xml_detail::quote(filename) +
                                      " refused: it is a symbolic link to " +
                                      xml_detail::quote(escaped->string()) +
                                      ", outside the library folder (path traversal)");
    return std::nullopt;
  }
  auto path = library.find(dirs, filename);
  if (!path) {
    diagnostics.error(file, line, std::string(what) + " " + xml_detail::quote(filename) +
                                      " not found in " + dir_list(dirs));
  }
  return path;
}

}  // namespace

Library Library::shipped(const std::filesystem::path& repo_root) {
  const std::filesystem::path tasks = repo_root / "tasks";
  Library library;
  library.action_dirs = {tasks / "actions"};
  library.el_dirs = {tasks / "els"};
  library.task_dirs = {tasks / "tasks"};
  library.worktask_dirs = {tasks / "worktasks"};
  return library;
}

std::optional<std::string> Library::refusal(std::string_view filename) {
  if (filename.empty()) return "the file name is empty";
  if (filename.find('\0') != std::string_view::npos) return "the file name contains a NUL byte";
  const std::filesystem::path p{std::string(filename)};
  if (p.has_root_path()) {
    return "absolute paths are not allowed; name a file inside the library folders";
  }
  for (const auto& part : p) {
    if (part == "..") return "'..' is not allowed in library file names (path traversal)";
  }
  return std::nullopt;
}

std::optional<std::filesystem::path> Library::escapes(const std::filesystem::path& root,
                                                      const std::filesystem::path& file) {
  // Only the path is resolved (no file is opened): symlinks inside the folder may stay.
  std::error_code ec;
  const std::filesystem::path real_root = std::filesystem::weakly_canonical(root, ec);
  if (ec) return std::nullopt;
  const std::filesystem::path real = std::filesystem::weakly_canonical(file, ec);
  if (ec) return std::nullopt;
  const std::filesystem::path relative = real.lexically_relative(real_root);
  if (relative.empty() || *relative.begin() == "..") return real;
  return std::nullopt;
}

std::optional<std::filesystem::path> Library::outside(const std::vector<std::filesystem::path>& dirs,
                                                      const std::string& filename) const {
  if (refusal(filename)) return std::nullopt;
  for (const auto& dir : dirs) {
    std::error_code ec;
    const std::filesystem::path candidate = dir / filename;
    if (!std::filesystem::exists(std::filesystem::symlink_status(candidate, ec))) continue;
    return escapes(dir, candidate);  // the first folder holding the name is the one find() uses
  }
  return std::nullopt;
}

std::optional<std::filesystem::path> Library::find(const std::vector<std::filesystem::path>& dirs,
                                                   const std::string& filename) const {
  if (refusal(filename)) return std::nullopt;
  for (const auto& dir : dirs) {
    std::error_code ec;
    const std::filesystem::path candidate = dir / filename;
    if (!std::filesystem::exists(std::filesystem::symlink_status(candidate, ec))) continue;
    if (escapes(dir, candidate)) return std::nullopt;  // a symlink out of the library
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

void resolve(ElDef& el, const Library& library, Diagnostics& diagnostics) {
  for (const Response& r : el.responses) {
    if (r.filename.empty()) continue;
    if (r.command == "addAction") {
      locate(library, library.action_dirs, r.filename, "Action file", el.source_file, r.line, diagnostics);
    } else if (r.command == "addTask") {
      locate(library, library.task_dirs, r.filename, "Task file", el.source_file, r.line, diagnostics);
    } else if (r.command == "addEL") {
      locate(library, library.el_dirs, r.filename, "EL file", el.source_file, r.line, diagnostics);
    }
  }
}

void check_worktasks(const Plan& plan, const std::string& file, const Library& library,
                     Diagnostics& diagnostics) {
  for (const PlanNode& node : plan.nodes) {
    std::string category = node.category;
    for (char& c : category) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (category != "worktask") continue;
    // The aPlan interpreter's convention (services/engine worktask_library.cpp): <name>.xml.
    locate(library, library.worktask_dirs, node.name + ".xml", "workTask file", file, node.line,
           diagnostics);
  }
}

void resolve(Action& action, const Library& library, Diagnostics& diagnostics) {
  check_worktasks(action.plan, action.source_file, library, diagnostics);
  for (auto* list : {&action.el_start, &action.el_final}) {
    for (ElInteraction& in : *list) {
      if (in.kind != ElInteraction::Kind::Add) continue;
      if (!in.header && !in.filename.empty()) {
        const auto path = locate(library, library.el_dirs, in.filename, "EL file",
                                 action.source_file, in.line, diagnostics);
        if (!path) continue;
        Loaded<ElDef> el = load_el(*path);
        diagnostics.append(el.diagnostics);
        if (!el) {
          diagnostics.error(action.source_file, in.line,
                            "EL file " + xml_detail::quote(in.filename) + " (" + path->string() +
                                ") does not load");
          continue;
        }
        in.header = std::move(*el.value);
      }
      if (in.header) resolve(*in.header, library, diagnostics);
    }
  }
}

void resolve(Task& task, const Library& library, Diagnostics& diagnostics) {
  struct Resolved {
    std::optional<Action> action;
    std::string failure;  // why it is missing, reported at every entry naming it
  };
  std::map<std::string, Resolved> cache;  // sampleTask names Sleep.xml twice: load it once
  for (TaskEntry& entry : task.entries) {
    if (entry.filename.empty()) continue;
    auto it = cache.find(entry.filename);
    if (it == cache.end()) {
      Resolved r;
      Diagnostics where;
      const auto path = locate(library, library.action_dirs, entry.filename, "Action file",
                               task.source_file, entry.line, where);
      if (!path) {
        r.failure = where.items.front().message;
      } else {
        Loaded<Action> loaded = load_action(*path);
        diagnostics.append(loaded.diagnostics);
        if (loaded) {
          Diagnostics nested;
          resolve(*loaded.value, library, nested);
          diagnostics.append(nested);
          if (nested.has_errors()) {
            r.failure = "Action file " + xml_detail::quote(entry.filename) + " (" + path->string() +
                        ") names files that are missing or invalid";
          }
          r.action = std::move(loaded.value);
        } else {
          r.failure = "Action file " + xml_detail::quote(entry.filename) + " (" + path->string() +
                      ") does not load";
        }
      }
      it = cache.emplace(entry.filename, std::move(r)).first;
    }
    if (!it->second.failure.empty()) diagnostics.error(task.source_file, entry.line, it->second.failure);
    entry.action = it->second.action;
    if (entry.remote != RemoteKind::None && !entry.pool && !(entry.action && entry.action->pool)) {
      diagnostics.error(task.source_file, entry.line,
                        "remote Action entry needs the pool it is sent to: 'pool' on the entry or "
                        "on the Action");
    }
  }
}

}  // namespace actionpool::proto
