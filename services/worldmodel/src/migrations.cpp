#include "actionpool/worldmodel/migrations.hpp"

#include <cstdlib>
#include <fstream>
#include <map>

#include "embedded_migrations.hpp"
#include "pg.hpp"

namespace actionpool::worldmodel {
namespace detail {

namespace {
std::string fnv1a(std::string_view s) {  // a stable checksum: detects an edited applied migration
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}
}  // namespace

Result<MigrationReport> migrate_on(pqxx::connection& c) {
  MigrationReport report;
  try {
    {
      pqxx::nontransaction n(c);
      n.exec("SELECT pg_advisory_lock(" + std::to_string(kMigrationLock) + ")");
    }
    struct Unlock {
      pqxx::connection& c;
      ~Unlock() {
        try {
          pqxx::nontransaction n(c);
          n.exec("SELECT pg_advisory_unlock(" + std::to_string(kMigrationLock) + ")");
        } catch (...) {  // the lock dies with the session anyway
        }
      }
    } unlock{c};

    std::map<int, std::string> applied;
    {
      pqxx::work w(c);
      w.exec("SET LOCAL client_min_messages = warning");
      w.exec(
          "CREATE TABLE IF NOT EXISTS schema_migrations ("
          " version int PRIMARY KEY, name text NOT NULL, checksum text NOT NULL,"
          " applied_at timestamptz NOT NULL DEFAULT now())");
      for (const auto& row : w.exec("SELECT version, checksum FROM schema_migrations"))
        applied[row[0].as<int>()] = row[1].as<std::string>();
      w.commit();
    }
    for (const auto& m : embedded_migrations()) {
      int version = std::atoi(std::string(m.file.substr(0, m.file.find('_'))).c_str());
      std::string sum = fnv1a(m.sql);
      if (auto it = applied.find(version); it != applied.end()) {
        if (it->second != sum)
          return unavailable("migration " + std::string(m.file) +
                             " was changed after it was applied; add a new migration instead");
        continue;
      }
      pqxx::work w(c);
      try {
        w.exec(std::string(m.sql));
      } catch (const std::exception& e) {
        return db_error(e, "applying migration " + std::string(m.file));
      }
      w.exec_params("INSERT INTO schema_migrations (version, name, checksum) VALUES ($1, $2, $3)", version,
                    std::string(m.file), sum);
      w.commit();
      report.applied.emplace_back(m.file);
      applied[version] = sum;
    }
    report.version = applied.empty() ? 0 : applied.rbegin()->first;
  } catch (const std::exception& e) {
    return db_error(e, "migrating the world-model database");
  }
  return report;
}

}  // namespace detail

Result<MigrationReport> migrate(const std::string& url) {
  try {
    pqxx::connection c(url);
    return detail::migrate_on(c);
  } catch (const std::exception& e) {
    return detail::db_error(e, "connecting to the world-model database");
  }
}

std::optional<std::string> default_database_url(const std::string& checkout_root) {
  if (const char* env = std::getenv("DATABASE_URL"); env && *env) return std::string(env);
  std::ifstream in(checkout_root + "/var/pg/url");
  std::string url;
  if (in && std::getline(in, url) && !url.empty()) return url;
  return std::nullopt;
}

}  // namespace actionpool::worldmodel
