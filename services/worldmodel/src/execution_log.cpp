#include "actionpool/worldmodel/execution_log.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "actionpool/proto/text.hpp"
#include "pg.hpp"

namespace actionpool::worldmodel {

using namespace detail;

namespace {
bool has_nul(const nlohmann::json& j) {
  if (j.is_string()) return j.get_ref<const std::string&>().find('\0') != std::string::npos;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key().find('\0') != std::string::npos || has_nul(it.value())) return true;
  }
  if (j.is_array())
    for (const auto& v : j)
      if (has_nul(v)) return true;
  return false;
}
}  // namespace

struct ExecutionLog::Impl {
  std::unique_ptr<pqxx::connection> conn;
};

ExecutionLog::ExecutionLog(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ExecutionLog::ExecutionLog(ExecutionLog&&) noexcept = default;
ExecutionLog& ExecutionLog::operator=(ExecutionLog&&) noexcept = default;
ExecutionLog::~ExecutionLog() = default;

Result<ExecutionLog> ExecutionLog::open(const std::string& url, const DatabaseTimeouts& timeouts) {
  auto c = connect(url, true, timeouts);
  if (!c.ok()) return c.error();
  auto impl = std::make_unique<Impl>();
  impl->conn = std::move(c.value());
  return ExecutionLog(std::move(impl));
}

Result<std::int64_t> ExecutionLog::append(const LogEntry& e) {
  if (!std::isfinite(e.time) || std::fabs(e.time) > 1e11)
    return make_error(ErrorCode::InvalidArgument, "execution log: time is not a finite number within +-1e11 s");
  if (e.resource.empty()) return make_error(ErrorCode::InvalidArgument, "execution log: resource is empty");
  if (auto why = proto::check_text_field("resource", e.resource, 200))
    return make_error(ErrorCode::InvalidArgument, "execution log: " + *why);
  if (auto why = proto::check_text_field("event", e.event, 200))
    return make_error(ErrorCode::InvalidArgument, "execution log: " + *why);
  if (auto why = proto::text_problem(e.detail))  // JSON would keep \u0000, jsonb refuses it
    return make_error(ErrorCode::InvalidArgument, "execution log: detail " + *why);
  auto detail_json = nlohmann::json::parse(e.detail, nullptr, false);
  if (detail_json.is_discarded() || !detail_json.is_object())
    return make_error(ErrorCode::InvalidArgument, "execution log: detail is not a JSON object");
  if (has_nul(detail_json))  // PostgreSQL's jsonb cannot keep \u0000
    return make_error(ErrorCode::InvalidArgument, "execution log: detail contains a NUL character (\\u0000)");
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
