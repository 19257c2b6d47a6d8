#pragma once
// Load and save the thesis' XML formats. Every problem names file and line; unknown tags and
// attributes are warnings, not silently dropped. Loading never throws on bad input.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "actionpool/proto/model.hpp"

namespace actionpool::proto {

struct Diagnostic {
  enum class Severity { Warning, Error } severity = Severity::Error;
  std::string file;  // as given to the loader ("<string>" for in-memory text)
  int line = 0;      // 1-based; 0 when unknown
  std::string message;
  std::string str() const;  // "file:line: error: message"
};

// At most kMaxPerFile diagnostics of one file are kept (a garbage file or a Task naming 200,000
// missing files must not print millions of lines); the rest are counted, and one warning per file
// says so. A suppressed error still counts: has_errors() sees it.
struct Diagnostics {
  static constexpr std::size_t kMaxPerFile = 100;
  std::vector<Diagnostic> items;
  std::size_t suppressed_errors = 0;
  std::size_t suppressed_warnings = 0;
  bool has_errors() const;
  void warn(std::string file, int line, std::string message);
  void error(std::string file, int line, std::string message);
  // Adds other's diagnostics through the same cap, with its suppressed counts.
  void append(const Diagnostics& other);
  std::string str() const;  // one diagnostic per line
  // The "further diagnostics are not shown" warning (neither an error nor a finding of its own).
  static bool is_cap_notice(const Diagnostic& d);

 private:
  void add(Diagnostic d);
  void suppress(const std::string& file, Diagnostic::Severity severity, std::size_t n);
  std::map<std::string, std::size_t, std::less<>> shown_;  // per file, notices included
};

template <class T>
struct Loaded {
  std::optional<T> value;   // set when there were no errors
  Diagnostics diagnostics;
  explicit operator bool() const { return value.has_value(); }
};

// Where Task files find the Action and EL files they name (the robot config's library folders).
struct Library {
  std::vector<std::filesystem::path> action_dirs;
  std::vector<std::filesystem::path> el_dirs;
  std::vector<std::filesystem::path> task_dirs;
  std::vector<std::filesystem::path> worktask_dirs;
  // The shipped library under <root>/tasks (actions/, els/, tasks/, worktasks/).
  static Library shipped(const std::filesystem::path& repo_root);
  // Resolve a bare file name against dirs; refuses absolute paths, ".." and symbolic links that
  // lead out of the folder (outside() says where to).
  std::optional<std::filesystem::path> find(const std::vector<std::filesystem::path>& dirs,
                                            const std::string& filename) const;
  // Where filename really is when the first of dirs holding it is left through a symbolic link.
  std::optional<std::filesystem::path> outside(const std::vector<std::filesystem::path>& dirs,
                                               const std::string& filename) const;
  // The real path of file when it is not inside root once symbolic links are followed.
  static std::optional<std::filesystem::path> escapes(const std::filesystem::path& root,
                                                      const std::filesystem::path& file);
  // Why `filename` may not be looked up in a library folder (empty, absolute, "..", NUL), or
  // nullopt when it may. find() refuses exactly these names.
  static std::optional<std::string> refusal(std::string_view filename);
};

// Reads a regular file of at most max_bytes. Anything else (missing, unreadable, a FIFO or device,
// too large) is an error naming the file, and such a file is never opened. Every loader reads
// through this (XML library files: 64 MiB, world files, robot configs: see their loaders).
std::optional<std::string> read_input_file(const std::filesystem::path& file, std::size_t max_bytes,
                                           Diagnostics& diagnostics);

// Parse from text (file_label names it in diagnostics) or from a file.
Loaded<Task> parse_task(std::string_view xml, const std::string& file_label = "<string>");
Loaded<Action> parse_action(std::string_view xml, const std::string& file_label = "<string>");
Loaded<ElDef> parse_el(std::string_view xml, const std::string& file_label = "<string>");
Loaded<Plan> parse_plan(std::string_view xml, const std::string& file_label = "<string>");

Loaded<Task> load_task(const std::filesystem::path& file);
Loaded<Action> load_action(const std::filesystem::path& file);
Loaded<ElDef> load_el(const std::filesystem::path& file);
Loaded<Plan> load_plan(const std::filesystem::path& file);

// Any of the four formats, told apart by the root element (Task, Action, ELheader, Plan).
using Document = std::variant<Task, Action, ElDef, Plan>;
Loaded<Document> parse_document(std::string_view xml, const std::string& file_label = "<string>");
Loaded<Document> load_document(const std::filesystem::path& file);

// Fill TaskEntry::action of every entry from the library, and resolve EL files named by ADD
// interactions (inline header stays as written). Problems are appended to diagnostics.
void resolve(Task& task, const Library& library, Diagnostics& diagnostics);
void resolve(Action& action, const Library& library, Diagnostics& diagnostics);
// Check that the files an EL's responses name (addAction, addTask, addEL) exist in the library.
void resolve(ElDef& el, const Library& library, Diagnostics& diagnostics);
// Check that every workTask node (category "WorkTask") of plan names a file <name>.xml in the
// library's workTask folders; problems are reported at file and the node's line. resolve(Action&)
// does this for the Action's aPlan.
void check_worktasks(const Plan& plan, const std::string& file, const Library& library,
                     Diagnostics& diagnostics);

// Save in the same formats (undefined ids written as empty attributes; our additions only when set).
std::string save_task(const Task& task);
std::string save_action(const Action& action);
std::string save_el(const ElDef& el);
std::string save_plan(const Plan& plan);

}  // namespace actionpool::proto
