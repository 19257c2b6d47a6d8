#pragma once
// Learned execution statistics (thesis §5.2, SPEC §1.7): an exponentially weighted mean and
// variance per Action definition (aPlan time) and per resource (reservation time, which is t_ave).
// The store only keeps them; the pool updates them. The world-model service's PostgreSQL store
// implements the same interface so they survive restarts.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace actionpool::engine {

struct RunningStat {
  double mean = 0;
  double var = 0;
  std::int64_t count = 0;  // observations folded in (the prior is not one)

  // Exponentially weighted update with weight lambda ∈ (0, 1] of the newest observation x
  // (West 1979 / Finch 2009 incremental form):
  //   d = x − mean;  mean += λ d;  var = (1 − λ)(var + λ d²)
  void add(double x, double lambda);
};

class StatsStore {
 public:
  virtual ~StatsStore() = default;
  virtual std::optional<RunningStat> plan_time(const std::string& action_key) const = 0;
  virtual void put_plan_time(const std::string& action_key, const RunningStat& stat) = 0;
  virtual std::optional<RunningStat> reservation_time(const std::string& resource) const = 0;
  virtual void put_reservation_time(const std::string& resource, const RunningStat& stat) = 0;
};

class InMemoryStatsStore final : public StatsStore {
 public:
  std::optional<RunningStat> plan_time(const std::string& action_key) const override;
  void put_plan_time(const std::string& action_key, const RunningStat& stat) override;
  std::optional<RunningStat> reservation_time(const std::string& resource) const override;
  void put_reservation_time(const std::string& resource, const RunningStat& stat) override;

 private:
  std::map<std::string, RunningStat> plan_;
  std::map<std::string, RunningStat> reservation_;
};

}  // namespace actionpool::engine
