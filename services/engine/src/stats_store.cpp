#include "actionpool/engine/stats_store.hpp"

#include <algorithm>

namespace actionpool::engine {

void RunningStat::add(double x, double lambda) {
  const double w = std::clamp(lambda, 1e-6, 1.0);
  const double d = x - mean;
  mean += w * d;
  var = (1.0 - w) * (var + w * d * d);
  ++count;
}

std::optional<RunningStat> InMemoryStatsStore::plan_time(const std::string& key) const {
  auto it = plan_.find(key);
  if (it == plan_.end()) return std::nullopt;
  return it->second;
}
void InMemoryStatsStore::put_plan_time(const std::string& key, const RunningStat& stat) { plan_[key] = stat; }
std::optional<RunningStat> InMemoryStatsStore::reservation_time(const std::string& resource) const {
  auto it = reservation_.find(resource);
  if (it == reservation_.end()) return std::nullopt;
  return it->second;
}
void InMemoryStatsStore::put_reservation_time(const std::string& resource, const RunningStat& stat) {
  reservation_[resource] = stat;
}

}  // namespace actionpool::engine
