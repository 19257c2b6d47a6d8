#pragma once
// How long a database call may take before it fails with Unavailable instead of hanging
// (db/README.md "Timeouts"). A URL that sets connect_timeout or statement_timeout itself wins.
#include <chrono>

namespace actionpool::worldmodel {

struct DatabaseTimeouts {
  std::chrono::seconds connect{5};           // libpq connect_timeout; 0 = wait for ever
  std::chrono::milliseconds statement{10000};  // server statement_timeout per statement; 0 = none
};

}  // namespace actionpool::worldmodel
