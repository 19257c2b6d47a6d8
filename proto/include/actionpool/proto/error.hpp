#pragma once
// An error as uTasks, ELs and services report it (thesis §5.7.4, SPEC §1.6): a string that says
// what and why, where it came from, and how bad it is.
#include <string>
#include <string_view>

namespace actionpool::proto {

enum class Severity {
  Recoverable,  // the Task is paused with this error until a user fixes it and resumes
  Fatal,        // the Action is aborted and marked failed
};

std::string_view to_string(Severity severity);

struct Error {
  std::string message;
  Severity severity = Severity::Fatal;
  std::string source;  // e.g. "uTask PS_uTaskGoto (node 3)", "EL human_too_close"
};

}  // namespace actionpool::proto
