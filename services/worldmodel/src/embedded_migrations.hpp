#pragma once
// The migrations compiled into the library (generated embedded_migrations.cpp).
#include <string_view>
#include <vector>

namespace actionpool::worldmodel::detail {

struct EmbeddedMigration {
  std::string_view file;  // NNN_name.sql
  std::string_view sql;
};

const std::vector<EmbeddedMigration>& embedded_migrations();

}  // namespace actionpool::worldmodel::detail
