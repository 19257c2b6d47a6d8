#pragma once
// The append-only execution log (SPEC §7): what each resource's Action pool did and when. The
// database refuses UPDATE, DELETE and TRUNCATE of it. Appends commit durably.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/worldmodel/database.hpp"
#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

struct LogEntry {
  std::int64_t id = 0;       // assigned on append
  double time = 0;           // robot time [s]
  std::string resource;      // "base", "ptu", ...
  std::optional<std::int64_t> task_id, action_id;
  std::string event;         // "selected", "started", "interrupted", "finished", ...
  std::string detail = "{}"; // a JSON object
};

class ExecutionLog {
 public:
  static Result<ExecutionLog> open(const std::string& url, const DatabaseTimeouts& timeouts = {});

  ExecutionLog(ExecutionLog&&) noexcept;
  ExecutionLog& operator=(ExecutionLog&&) noexcept;
  ~ExecutionLog();

  Result<std::int64_t> append(const LogEntry& entry);
  Result<std::vector<LogEntry>> read(std::int64_t after_id = 0, std::size_t limit = 1000);

 private:
  struct Impl;
  explicit ExecutionLog(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::worldmodel
