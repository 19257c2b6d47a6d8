#pragma once
// Where a command finds the task library when it is not told: the checkout holding the
// executable, else the one at or above the current directory.
#include <optional>

#include "actionpool/proto/xml.hpp"

namespace actionpool::cli {

std::optional<proto::Library> default_library();

}  // namespace actionpool::cli
