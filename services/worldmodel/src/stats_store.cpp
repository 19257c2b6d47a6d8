#include "actionpool/worldmodel/stats_store.hpp"

#include <cmath>

#include "actionpool/proto/text.hpp"
#include "pg.hpp"

namespace actionpool::worldmodel {

using namespace detail;

std::string_view to_string(StatScope scope) { return scope == StatScope::Action ? "action" : "resource"; }

struct PgStatsStore::Impl {
  std::unique_ptr<pqxx::connection> conn;
};

PgStatsStore::PgStatsStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PgStatsStore::PgStatsStore(PgStatsStore&&) noexcept = default;
PgStatsStore& PgStatsStore::operator=(PgStatsStore&&) noexcept = default;
PgStatsStore::~PgStatsStore() = default;

Result<PgStatsStore> PgStatsStore::open(const std::string& url, const DatabaseTimeouts& timeouts) {
  auto c = connect(url, true, timeouts);
  if (!c.ok()) return c.error();
  auto impl = std::make_unique<Impl>();
  impl->conn = std::move(c.value());
  return PgStatsStore(std::move(impl));
}

Result<std::optional<LearnedStat>> PgStatsStore::load(StatScope scope, std::string_view key) {
  if (auto why = proto::check_text_field("statistics key", key, 500)) return make_error(ErrorCode::InvalidArgument, *why);
  try {
    pqxx::work w(*impl_->conn);
    auto r = w.exec_params("SELECT mean, variance, count FROM learned_stats WHERE scope = $1 AND key = $2",
                           std::string(to_string(scope)), std::string(key));
    if (r.empty()) return std::optional<LearnedStat>{};
    return std::optional<LearnedStat>{LearnedStat{r[0][0].as<double>(), r[0][1].as<double>(), r[0][2].as<std::int64_t>()}};
  } catch (const std::exception& e) {
    return db_error(e, "loading learned statistics");
  }
}

Result<std::map<std::string, LearnedStat>> PgStatsStore::load_all(StatScope scope) {
  try {
    pqxx::work w(*impl_->conn);
    std::map<std::string, LearnedStat> out;
    for (const auto& row : w.exec_params("SELECT key, mean, variance, count FROM learned_stats WHERE scope = $1",
                                         std::string(to_string(scope))))
      out.emplace(row[0].as<std::string>(),
                  LearnedStat{row[1].as<double>(), row[2].as<double>(), row[3].as<std::int64_t>()});
    return out;
  } catch (const std::exception& e) {
    return db_error(e, "loading learned statistics");
  }
}

Status PgStatsStore::save(StatScope scope, std::string_view key, const LearnedStat& s) {
  if (auto why = proto::check_text_field("statistics key", key, 500))
    return make_error(ErrorCode::InvalidArgument, *why);  // "goto\0evil" must not overwrite "goto"
  if (!std::isfinite(s.mean)) return make_error(ErrorCode::InvalidArgument, "statistics of '" + std::string(key) + "': mean is not finite");
  if (!std::isfinite(s.variance) || s.variance < 0)
    return make_error(ErrorCode::InvalidArgument, "statistics of '" + std::string(key) + "': variance must be finite and >= 0");
  if (std::fabs(s.mean) > 1e12 || s.variance > 1e24)
    return make_error(ErrorCode::InvalidArgument, "statistics of '" + std::string(key) + "': mean or variance is too large");
  if (s.count < 0) return make_error(ErrorCode::InvalidArgument, "statistics of '" + std::string(key) + "': count is negative");
  try {
    pqxx::work w(*impl_->conn);
    w.exec_params(
        "INSERT INTO learned_stats (scope, key, mean, variance, count) VALUES ($1, $2, $3, $4, $5)"
        " ON CONFLICT (scope, key) DO UPDATE SET mean = EXCLUDED.mean, variance = EXCLUDED.variance,"
        " count = EXCLUDED.count, updated_at = now()",
        std::string(to_string(scope)), std::string(key), s.mean, s.variance, s.count);
    w.commit();
    return {};
  } catch (const std::exception& e) {
    return db_error(e, "saving learned statistics");
  }
}

Status PgStatsStore::erase(StatScope scope, std::string_view key) {
  if (auto why = proto::check_text_field("statistics key", key, 500)) return make_error(ErrorCode::InvalidArgument, *why);
  try {
    pqxx::work w(*impl_->conn);
    w.exec_params("DELETE FROM learned_stats WHERE scope = $1 AND key = $2", std::string(to_string(scope)),
                  std::string(key));
    w.commit();
    return {};
  } catch (const std::exception& e) {
    return db_error(e, "erasing learned statistics");
  }
}

}  // namespace actionpool::worldmodel
