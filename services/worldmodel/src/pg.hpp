#pragma once
// libpqxx plumbing shared by the library's classes: connecting, turning database exceptions into
// Error values, and the objects table's row <-> Object mapping.
#include <pqxx/pqxx>

#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/worldmodel/change.hpp"
#include "actionpool/worldmodel/database.hpp"
#include "actionpool/worldmodel/error.hpp"
#include "actionpool/worldmodel/migrations.hpp"
#include "actionpool/worldmodel/object.hpp"

namespace actionpool::worldmodel::detail {

// Advisory lock keys ("APWM" + n).
inline constexpr long long kMigrationLock = 0x4150574D0001LL;
// Held by every transaction that writes objects, until its commit: writers are serialised, so the
// maintained world frame stays consistent and change sequence numbers are in commit order.
inline constexpr long long kWriterLock = 0x4150574D0002LL;
inline constexpr const char* kChangeChannel = "wm_changes";

Result<MigrationReport> migrate_on(pqxx::connection& c);
// Connects with timeouts (db/README.md "Timeouts"): connect_timeout is added to the URL unless it
// names one, and the session's statement_timeout is set unless the URL's options set it.
Result<std::unique_ptr<pqxx::connection>> connect(const std::string& url, bool migrate,
                                                  const DatabaseTimeouts& timeouts = {});
// url with connect_timeout=seconds added (URL or key=value form), unless it has one.
std::string with_connect_timeout(const std::string& url, std::chrono::seconds timeout);

// What a database exception means for the caller, with what we were doing.
Error db_error(const std::exception& e, std::string_view doing);
// The database is down or refused (Unavailable): worth retrying once a user fixed it, so Recoverable.
Error unavailable(std::string message);

// SELECT list matching parse_object().
extern const std::string kObjectSelect;
Object parse_object(const pqxx::row& row);

// One JSON object per row for json_populate_recordset(NULL::objects, ...): every column but the
// pictures.
std::string rows_json(const std::vector<Object>& objects);
extern const std::string kObjectWriteColumns;
extern const std::string kObjectSetClause;  // (name, ...) = (r.name, ...), all but id

// The changes after `after` in sequence order; Conflict if some of them were pruned.
Result<std::vector<Change>> changes_after(pqxx::work& w, std::int64_t after, std::size_t limit);

std::string id_array(const std::vector<Id>& ids);  // '{1,2,3}'

}  // namespace actionpool::worldmodel::detail
