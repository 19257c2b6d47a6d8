#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::NotFound: return "not_found";
    case ErrorCode::InvalidArgument: return "invalid_argument";
    case ErrorCode::Conflict: return "conflict";
    case ErrorCode::Database: return "database";
  }
  return "unknown";
}

proto::Error to_proto(const Error& error, std::string source) {
  // A lost database is worth retrying after a user fixed it; bad input is not.
  auto severity = error.code == ErrorCode::Database ? proto::Severity::Recoverable : proto::Severity::Fatal;
  return proto::Error{error.message, severity, std::move(source)};
}

}  // namespace actionpool::worldmodel
