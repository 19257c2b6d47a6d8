#include "actionpool/pool/persistent_stats_store.hpp"

namespace actionpool::pool {

namespace {
engine::RunningStat from_db(const worldmodel::LearnedStat& s) { return {s.mean, s.variance, s.count}; }
worldmodel::LearnedStat to_db(const engine::RunningStat& s) { return {s.mean, s.var, s.count}; }
}  // namespace

worldmodel::Result<std::unique_ptr<PersistentStatsStore>> PersistentStatsStore::open(const std::string& database_url,
                                                                                    ErrorSink on_error) {
  auto db = worldmodel::PgStatsStore::open(database_url);
  if (!db.ok()) return db.error();
  auto plans = db->load_all(worldmodel::StatScope::Action);
  if (!plans.ok()) return plans.error();
  auto reservations = db->load_all(worldmodel::StatScope::Resource);
  if (!reservations.ok()) return reservations.error();
  std::unique_ptr<PersistentStatsStore> store(new PersistentStatsStore(std::move(db).value(), std::move(on_error)));
  for (const auto& [key, s] : plans.value()) store->plan_[key] = from_db(s);
  for (const auto& [key, s] : reservations.value()) store->reservation_[key] = from_db(s);
  return store;
}

PersistentStatsStore::PersistentStatsStore(worldmodel::PgStatsStore db, ErrorSink on_error)
    : db_(std::move(db)), on_error_(std::move(on_error)) {}

std::optional<engine::RunningStat> PersistentStatsStore::plan_time(const std::string& action_key) const {
  std::lock_guard lock(mu_);
  auto it = plan_.find(action_key);
  if (it == plan_.end()) return std::nullopt;
  return it->second;
}

std::optional<engine::RunningStat> PersistentStatsStore::reservation_time(const std::string& resource) const {
  std::lock_guard lock(mu_);
  auto it = reservation_.find(resource);
  if (it == reservation_.end()) return std::nullopt;
  return it->second;
}

void PersistentStatsStore::put_plan_time(const std::string& action_key, const engine::RunningStat& stat) {
  put(worldmodel::StatScope::Action, action_key, stat);
}

void PersistentStatsStore::put_reservation_time(const std::string& resource, const engine::RunningStat& stat) {
  put(worldmodel::StatScope::Resource, resource, stat);
}

void PersistentStatsStore::put(worldmodel::StatScope scope, const std::string& key, const engine::RunningStat& stat) {
  std::lock_guard lock(mu_);
  (scope == worldmodel::StatScope::Action ? plan_ : reservation_)[key] = stat;
  if (auto saved = db_.save(scope, key, to_db(stat)); !saved.ok()) {
    ++failed_writes_;
    if (on_error_) {
      on_error_(proto::with_source(saved.error(), "learned statistics of " + std::string(worldmodel::to_string(scope)) +
                                                      " '" + key + "'"));
    }
  }
}

int PersistentStatsStore::failed_writes() const {
  std::lock_guard lock(mu_);
  return failed_writes_;
}

}  // namespace actionpool::pool
