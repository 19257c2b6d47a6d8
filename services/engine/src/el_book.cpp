// Event Listeners started and stopped by this pool: the ELstart / ELfinal interactions (SPEC §1.5).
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

// ---- Event Listener interactions --------------------------------------------------------------

void PoolImpl::run_interactions(const std::vector<proto::ElInteraction>& list, const PoolAction& a,
                                  std::vector<ElCommand>& applied, std::function<void()> all_done) {
  if (list.empty() || !els_) {
    all_done();
    return;
  }
  std::vector<ElCommand> cmds;
  for (const auto& ia : list) {
    ElCommand c;
    c.kind = ia.kind == proto::ElInteraction::Kind::Add ? ElCommand::Kind::Start : ElCommand::Kind::Stop;
    c.pool = config_.name;
    c.task = ia.task_id.value_or(a.task->id);  // "IDs will get actions IDs"; 0 = independent
    c.action = ia.action_id.value_or(a.id);
    c.el = ia.el_id;
    c.filename = ia.filename;
    if (c.kind == ElCommand::Kind::Start) {
      if (ia.header) {
        c.def = ia.header;
      } else if (!ia.filename.empty() && config_.library) {
        if (auto p = config_.library->find(config_.library->el_dirs, ia.filename)) {
          auto l = proto::load_el(*p);
          if (l) c.def = *l.value;
          else record_error(a.task->id, a.id, make_error(ErrorCode::InvalidArgument, l.diagnostics.str(), p->string()));
        }
      }
      if (!c.def) {
        record_error(a.task->id, a.id, make_error(ErrorCode::NotFound,
                                                  "EL " + std::to_string(ia.el_id) + ": no definition for '" + ia.filename + "'",
                                                  "Action " + a.def->name));
        continue;
      }
    }
    cmds.push_back(std::move(c));
  }
  auto pending = std::make_shared<std::size_t>(cmds.size());
  if (cmds.empty()) {
    all_done();
    return;
  }
  auto done = std::make_shared<std::function<void()>>(std::move(all_done));
  std::weak_ptr<bool> alive = alive_;
  for (auto& c : cmds) {
    // Bookkeeping of running ELs per Task, so removing a Task stops them and undo can restart.
    const auto key = std::make_pair(c.task, c.el);
    if (c.kind == ElCommand::Kind::Start) {
      if (TaskState* t = find_task(c.task)) {
        if (std::find(t->els.begin(), t->els.end(), c.el) == t->els.end()) t->els.push_back(c.el);
      }
      el_defs_.erase(std::remove_if(el_defs_.begin(), el_defs_.end(), [&](const auto& e) { return e.first == key; }), el_defs_.end());
      el_defs_.emplace_back(key, *c.def);
      emit(EventKind::ElStarted, c.task, c.action, c.def->exe_filename, "EL " + std::to_string(c.el));
    } else {
      if (TaskState* t = find_task(c.task)) t->els.erase(std::remove(t->els.begin(), t->els.end(), c.el), t->els.end());
      if (!c.def) {
        for (const auto& e : el_defs_)
          if (e.first == key) c.def = e.second;
      }
      emit(EventKind::ElStopped, c.task, c.action, c.def ? c.def->exe_filename : c.filename, "EL " + std::to_string(c.el));
    }
    applied.push_back(c);
    const Id task_id = a.task->id, action_id = a.id;
    els_->apply(c, [this, pending, done, alive, task_id, action_id](Status s) {
      if (auto l = alive.lock(); !l || !*l) return;
      if (!s.ok()) record_error(task_id, action_id, s.error());
      if (--*pending == 0) (*done)();
    });
  }
}

void PoolImpl::undo_interactions(const std::vector<ElCommand>& applied) {
  if (!els_) return;
  for (auto it = applied.rbegin(); it != applied.rend(); ++it) {
    ElCommand c = *it;
    if (c.kind == ElCommand::Kind::Start) {
      c.kind = ElCommand::Kind::Stop;
      if (TaskState* t = find_task(c.task)) t->els.erase(std::remove(t->els.begin(), t->els.end(), c.el), t->els.end());
    } else {
      if (!c.def) continue;  // an EL this pool never saw started cannot be restarted
      c.kind = ElCommand::Kind::Start;
      if (TaskState* t = find_task(c.task)) t->els.push_back(c.el);
    }
    emit(c.kind == ElCommand::Kind::Start ? EventKind::ElStarted : EventKind::ElStopped, c.task, c.action,
         c.def ? c.def->exe_filename : c.filename, "EL " + std::to_string(c.el) + " (undo ELstart)");
    els_->apply(c, [](const Status&) {});
  }
}

void PoolImpl::stop_task_els(TaskState& task) {
  std::vector<int> els = std::move(task.els);
  task.els.clear();
  if (!els_) return;
  for (int el : els) {
    ElCommand c;
    c.kind = ElCommand::Kind::Stop;
    c.pool = config_.name;
    c.task = task.id;
    c.el = el;
    emit(EventKind::ElStopped, task.id, 0, {}, "EL " + std::to_string(el) + " (Task ended)");
    els_->apply(c, [](const Status&) {});
  }
}

}  // namespace actionpool::engine::detail
