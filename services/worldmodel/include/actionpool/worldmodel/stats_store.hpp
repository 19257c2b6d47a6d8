#pragma once
// Learned execution statistics (SPEC §1.7) on PostgreSQL: per Action definition and per resource,
// an exponentially weighted mean and variance and the number of samples, by key. Saves commit
// durably. One connection: one thread at a time.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "actionpool/worldmodel/database.hpp"
#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

enum class StatScope { Action, Resource };
std::string_view to_string(StatScope scope);

struct LearnedStat {
  double mean = 0, variance = 0;
  std::int64_t count = 0;
};

class PgStatsStore {
 public:
  static Result<PgStatsStore> open(const std::string& url, const DatabaseTimeouts& timeouts = {});

  PgStatsStore(PgStatsStore&&) noexcept;
  PgStatsStore& operator=(PgStatsStore&&) noexcept;
  ~PgStatsStore();

  Result<std::optional<LearnedStat>> load(StatScope scope, std::string_view key);
  Result<std::map<std::string, LearnedStat>> load_all(StatScope scope);
  Status save(StatScope scope, std::string_view key, const LearnedStat& stat);
  Status erase(StatScope scope, std::string_view key);

 private:
  struct Impl;
  explicit PgStatsStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::worldmodel
