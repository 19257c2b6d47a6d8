// EL responses (SPEC §1.5): one command of a triggered EL applied to the pool.
#include "pool_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "actionpool/proto/xml.hpp"

namespace actionpool::engine::detail {

using proto::ErrorCode;
using proto::make_error;
using proto::Result;
using proto::Status;

// ---- EL responses (SPEC §1.5) -----------------------------------------------------------------

std::optional<proto::Action> PoolImpl::load_action_file(const std::string& filename, proto::Error& err) const {
  if (!config_.library) {
    err = make_error(ErrorCode::Conflict, "pool '" + config_.name + "' has no library to load '" + filename + "'", "pool " + config_.name);
    return std::nullopt;
  }
  auto p = config_.library->find(config_.library->action_dirs, filename);
  if (!p) {
    err = make_error(ErrorCode::NotFound, "no Action file '" + filename + "' in the library", "pool " + config_.name);
    return std::nullopt;
  }
  auto l = proto::load_action(*p);
  if (!l) {
    err = make_error(ErrorCode::InvalidArgument, l.diagnostics.str(), p->string());
    return std::nullopt;
  }
  proto::Diagnostics diags;
  proto::resolve(*l.value, *config_.library, diags);
  if (diags.has_errors()) {
    err = make_error(ErrorCode::InvalidArgument, diags.str(), p->string());
    return std::nullopt;
  }
  return std::move(*l.value);
}

Status PoolImpl::apply_response(const proto::Response& r, const ElContext& from) {
  const std::string src = "EL " + std::to_string(from.el) + " of Task " + std::to_string(from.task);
  auto fail = [&](ErrorCode code, std::string msg) -> Status {
    proto::Error e = make_error(code, "response '" + r.command + "': " + std::move(msg), src);
    record_error(from.task, from.action, e);
    return e;
  };
  if (!r.pool.empty() && !is_me(r.pool)) return fail(ErrorCode::InvalidArgument, "addressed to pool '" + r.pool + "', not '" + config_.name + "'");
  const Id task = r.task_id.value_or(from.task);
  const Id action = r.action_id.value_or(from.action);
  const std::string& c = r.command;
  if (c == "addAction") {
    proto::Error err;
    auto def = load_action_file(r.filename, err);
    if (!def) return fail(err.code, err.message);
    TaskState* t = find_task(task);
    Result<Id> res = t && !t->finished() ? add_action_to_task(task, std::move(*def), r.priority)
                                         : add_action(std::move(*def), r.priority);
    if (!res.ok()) return fail(res.error().code, res.error().message);
    return {};
  }
  if (c == "removeAction" || c == "restartAction") {
    if (!find(action)) return fail(ErrorCode::NotFound, "no Action " + std::to_string(action));
    return c == "removeAction" ? remove_action(action) : restart_action(action);
  }
  if (c == "addTask") {
    TaskStart s;
    s.priority = r.priority;
    auto res = add_task_file(r.filename, s);
    if (!res.ok()) return fail(res.error().code, res.error().message);
    return {};
  }
  if (c == "removeTask" || c == "pauseTask" || c == "resumeTask" || c == "setPriority") {
    TaskState* t = find_task(task);
    if (!t || t->finished()) return fail(ErrorCode::NotFound, "no Task " + std::to_string(task));
    if (c == "removeTask") return remove_task(task);
    if (c == "pauseTask") return pause_task(task);
    if (c == "resumeTask") return resume_task(task);
    if (!r.priority) return fail(ErrorCode::InvalidArgument, "setPriority needs a priority");
    return set_priority(task, *r.priority);
  }
  if (c == "addEL" || c == "removeEL") {
    if (!els_) return fail(ErrorCode::Unavailable, "pool has no EL port");
    ElCommand cmd;
    cmd.pool = config_.name;
    cmd.task = task;
    cmd.action = action;
    cmd.el = r.el_id.value_or(0);
    cmd.filename = r.filename;
    if (c == "addEL") {
      cmd.kind = ElCommand::Kind::Start;
      if (!config_.library) return fail(ErrorCode::Conflict, "pool has no library to load '" + r.filename + "'");
      auto p = config_.library->find(config_.library->el_dirs, r.filename);
      if (!p) return fail(ErrorCode::NotFound, "no EL file '" + r.filename + "' in the library");
      auto l = proto::load_el(*p);
      if (!l) return fail(ErrorCode::InvalidArgument, l.diagnostics.str());
      cmd.def = *l.value;
      // An EL is listed once (issue 12, point 13): a second addEL for a running EL_ID changes nothing.
      if (el_book_.running(task, cmd.el)) return {};
    } else {
      cmd.kind = ElCommand::Kind::Stop;
    }
    el_apply(std::move(cmd), {});
    return {};
  }
  return fail(ErrorCode::InvalidArgument, "unknown command (expected addAction, removeAction, restartAction, addTask, removeTask, "
              "pauseTask, resumeTask, addEL, removeEL or setPriority)");
}

void PoolImpl::report_el_error(const ElContext& from, proto::Error error) {
  record_error(from.task, from.action, error);
  TaskState* t = find_task(from.task);
  if (!t || t->finished()) return;
  if (error.severity == proto::Severity::Recoverable) {
    t->error = error;
    static_cast<void>(pause_task(from.task));  // cannot fail: the Task is live
  } else {
    finish_task(*t, TaskStatus::Failed, error);
  }
}

}  // namespace actionpool::engine::detail
