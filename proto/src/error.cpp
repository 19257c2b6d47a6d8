#include "actionpool/proto/error.hpp"

#include <array>

#include "actionpool/proto/result.hpp"

namespace actionpool::proto {

namespace {

struct CodeRow {
  ErrorCode code;
  std::string_view name;  // the wire's error code
  int http;               // the gateway's status
};

// The one table from code to wire name and HTTP status (SPEC §4, §5).
constexpr std::array<CodeRow, 12> kCodes{{
    {ErrorCode::Failed, "failed", 422},
    {ErrorCode::InvalidArgument, "bad_request", 400},
    {ErrorCode::NotFound, "not_found", 404},
    {ErrorCode::Conflict, "conflict", 409},
    {ErrorCode::Unavailable, "unavailable", 503},
    {ErrorCode::Timeout, "timeout", 504},
    {ErrorCode::Internal, "internal", 500},
    {ErrorCode::UnknownType, "unknown_type", 400},
    {ErrorCode::UnsupportedVersion, "unsupported_version", 400},
    {ErrorCode::Unauthorized, "unauthorized", 401},
    {ErrorCode::TooLarge, "too_large", 413},
    {ErrorCode::RateLimited, "rate_limited", 429},
}};

const CodeRow& row(ErrorCode code) {
  for (const CodeRow& r : kCodes)
    if (r.code == code) return r;
  return kCodes[static_cast<std::size_t>(ErrorCode::Internal)];
}

}  // namespace

std::string_view to_string(ErrorCode code) { return row(code).name; }

std::optional<ErrorCode> error_code_from_string(std::string_view name) {
  for (const CodeRow& r : kCodes)
    if (r.name == name) return r.code;
  return std::nullopt;
}

int http_status(ErrorCode code) { return row(code).http; }

namespace detail {
void bad_result_access(const Error* error) {
  if (error) throw std::logic_error("value of a failed Result: " + error->message);
  throw std::logic_error("error() of a successful Result");
}
}  // namespace detail

}  // namespace actionpool::proto
