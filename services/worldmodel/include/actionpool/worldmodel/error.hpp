#pragma once
// The world model's expected failures are proto's one vocabulary (proto/result.hpp), so a result
// travels from the library to the wire unchanged. The names are re-exported here because the
// library's signatures use them unqualified; they are the same types as proto's. Codes the library
// returns: NotFound (unknown object id, no such picture), InvalidArgument (NaN pose, negative
// variance, unknown shape or parent, not an image), Conflict (a cycle, an object that still has
// children, a full queue), Unavailable (connection lost, server refused; Recoverable).
#include "actionpool/proto/result.hpp"

namespace actionpool::worldmodel {

using proto::Error;
using proto::ErrorCode;
using proto::make_error;
using proto::Result;
using proto::Status;

}  // namespace actionpool::worldmodel
