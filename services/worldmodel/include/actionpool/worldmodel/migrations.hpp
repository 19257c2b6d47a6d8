#pragma once
// Schema migrations (db/migrations/NNN_name.sql, embedded at build time). Applied in order, each
// in one transaction, recorded in schema_migrations; a session advisory lock makes two processes
// starting at once safe. Applying twice is a no-op; an applied migration that changed is refused.
#include <string>
#include <vector>

#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

struct MigrationReport {
  std::vector<std::string> applied;  // names of the migrations applied now
  int version = 0;                   // the schema version afterwards
};

Result<MigrationReport> migrate(const std::string& url);

// DATABASE_URL if set, else the private cluster's URL file (<checkout>/var/pg/url, written by
// db/cluster.sh start), else nullopt.
std::optional<std::string> default_database_url(const std::string& checkout_root);

}  // namespace actionpool::worldmodel
