#pragma once
// The engine's learned statistics (SPEC §1.7) kept in PostgreSQL so they survive restarts:
// reads come from a cache filled at open, every update is written through durably. A failed
// write keeps the cached value, is counted and reported through the error callback, and is
// retried with the next update of the same key.
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "actionpool/engine/stats_store.hpp"
#include "actionpool/proto/error.hpp"
#include "actionpool/worldmodel/stats_store.hpp"

namespace actionpool::pool {

class PersistentStatsStore final : public engine::StatsStore {
 public:
  using ErrorSink = std::function<void(const proto::Error&)>;

  // Connects, loads every stored statistic; an error names what failed.
  static worldmodel::Result<std::unique_ptr<PersistentStatsStore>> open(const std::string& database_url,
                                                                        ErrorSink on_error = {});

  std::optional<engine::RunningStat> plan_time(const std::string& action_key) const override;
  void put_plan_time(const std::string& action_key, const engine::RunningStat& stat) override;
  std::optional<engine::RunningStat> reservation_time(const std::string& resource) const override;
  void put_reservation_time(const std::string& resource, const engine::RunningStat& stat) override;

  int failed_writes() const;

 private:
  PersistentStatsStore(worldmodel::PgStatsStore db, ErrorSink on_error);
  void put(worldmodel::StatScope scope, const std::string& key, const engine::RunningStat& stat);

  mutable std::mutex mu_;
  worldmodel::PgStatsStore db_;
  ErrorSink on_error_;
  std::map<std::string, engine::RunningStat> plan_;
  std::map<std::string, engine::RunningStat> reservation_;
  int failed_writes_ = 0;
};

}  // namespace actionpool::pool
