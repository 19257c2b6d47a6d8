#pragma once
// An error as uTasks, ELs and services report it (thesis §5.7.4, SPEC §1.6): a string that says
// what and why, where it came from, how bad it is, and a stable code that the wire and the REST
// gateway map to their own vocabularies (one table, error.cpp).
#include <optional>
#include <string>
#include <string_view>

namespace actionpool::proto {

enum class Severity {
  Recoverable,  // the Task is paused with this error until a user fixes it and resumes
  Fatal,        // the Action is aborted and marked failed
};

std::string_view to_string(Severity severity);

// Stable error codes, one vocabulary from the libraries to the wire to HTTP. Never renumber or
// rename one: clients match on the name (to_string).
enum class ErrorCode {
  Failed,              // "failed": a uTask, EL, Action or Task failed while running (see severity)
  InvalidArgument,     // "bad_request": a malformed or out-of-range value, a bad file
  NotFound,            // "not_found": an unknown id or name
  Conflict,            // "conflict": the state does not allow it (cycle, has children, running)
  Unavailable,         // "unavailable": a peer or the database is down or refused
  Timeout,             // "timeout": no answer in time
  Internal,            // "internal": a broken invariant caught at a boundary
  UnknownType,         // "unknown_type": a wire message type nobody serves
  UnsupportedVersion,  // "unsupported_version": a wire envelope of another version
  Unauthorized,        // "unauthorized": missing or wrong credentials
  TooLarge,            // "too_large": a message, body or file above its limit
  RateLimited,         // "rate_limited": too many requests from one client
};

std::string_view to_string(ErrorCode code);          // the wire name, e.g. "not_found"
std::optional<ErrorCode> error_code_from_string(std::string_view name);
int http_status(ErrorCode code);                     // e.g. NotFound → 404

struct Error {
  std::string message;
  Severity severity = Severity::Fatal;
  std::string source;  // e.g. "uTask PS_uTaskGoto (node 3)", "EL human_too_close"
  ErrorCode code = ErrorCode::Failed;
};

// Shorthand for an expected failure that is not a running Action's error.
inline Error make_error(ErrorCode code, std::string message, std::string source = {}) {
  return Error{std::move(message), Severity::Fatal, std::move(source), code};
}

// The same error reported by `source`: a caller that passes a library's error on names itself.
inline Error with_source(Error error, std::string source) {
  error.source = std::move(source);
  return error;
}

}  // namespace actionpool::proto
