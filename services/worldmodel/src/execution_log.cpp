#include "actionpool/worldmodel/execution_log.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "pg.hpp"

namespace actionpool::worldmodel {

using namespace detail;

struct ExecutionLog::Impl {
  std::unique_ptr<pqxx::connection> conn;
};

ExecutionLog::ExecutionLog(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ExecutionLog::ExecutionLog(ExecutionLog&&) noexcept = default;
ExecutionLog& ExecutionLog::operator=(ExecutionLog&&) noexcept = default;
ExecutionLog::~ExecutionLog() = default;

Result<ExecutionLog> ExecutionLog::open(const std::string& url) {
  auto c = connect(url, true);
  if (!c.ok()) return c.error();
  auto impl = std::make_unique<Impl>();
  impl->conn = std::move(c.value());
  return ExecutionLog(std::move(impl));
}

Result<std::int64_t> ExecutionLog::append(const LogEntry& e) {
  if (!std::isfinite(e.time)) return make_error(ErrorCode::InvalidArgument, "execution log: time is not finite");
  if (e.resource.empty()) return make_error(ErrorCode::InvalidArgument, "execution log: resource is empty");
  if (e.event.empty() || e.event.size() > 200)
    return make_error(ErrorCode::InvalidArgument, "execution log: event must have 1 to 200 characters");
  auto detail_json = nlohmann::json::parse(e.detail, nullptr, false);
  if (detail_json.is_discarded() || !detail_json.is_object())
    return make_error(ErrorCode::InvalidArgument, "execution log: detail is not a JSON object");
  try {
    pqxx::work w(*impl_->conn);
    auto r = w.exec_params1(
        "INSERT INTO execution_log (time, resource, task_id, action_id, event, detail)"
        " VALUES ($1, $2, NULLIF($3, '')::bigint, NULLIF($4, '')::bigint, $5, $6::jsonb) RETURNING id",
        e.time, e.resource, e.task_id ? std::to_string(*e.task_id) : std::string(),
        e.action_id ? std::to_string(*e.action_id) : std::string(), e.event, detail_json.dump());
    w.commit();
    return r[0].as<std::int64_t>();
  } catch (const std::exception& ex) {
    return db_error(ex, "appending to the execution log");
  }
}

Result<std::vector<LogEntry>> ExecutionLog::read(std::int64_t after_id, std::size_t limit) {
  try {
    pqxx::work w(*impl_->conn);
    std::vector<LogEntry> out;
    for (const auto& row : w.exec_params(
             "SELECT id, time, resource, task_id, action_id, event, detail::text FROM execution_log"
             " WHERE id > $1 ORDER BY id LIMIT $2",
             after_id, static_cast<std::int64_t>(limit))) {
      LogEntry e;
      e.id = row[0].as<std::int64_t>();
      e.time = row[1].as<double>();
      e.resource = row[2].as<std::string>();
      if (!row[3].is_null()) e.task_id = row[3].as<std::int64_t>();
      if (!row[4].is_null()) e.action_id = row[4].as<std::int64_t>();
      e.event = row[5].as<std::string>();
      e.detail = row[6].as<std::string>();
      out.push_back(std::move(e));
    }
    return out;
  } catch (const std::exception& ex) {
    return db_error(ex, "reading the execution log");
  }
}

}  // namespace actionpool::worldmodel
