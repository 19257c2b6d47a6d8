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

// Every EL start and stop of this pool: the book first, then the event, then the port.
void PoolImpl::el_apply(ElCommand c, const std::string& note, ElDone done) {
  const std::string detail = "EL " + std::to_string(c.el) + (note.empty() ? "" : " (" + note + ")");
  if (c.kind == ElCommand::Kind::Start) {
    el_book_.start(c.task, c.el, c.def);
    emit(EventKind::ElStarted, c.task, c.action, c.def ? c.def->exe_filename : c.filename, detail);
  } else {
    std::optional<proto::ElDef> def = el_book_.stop(c.task, c.el);
    if (!c.def) c.def = std::move(def);
    emit(EventKind::ElStopped, c.task, c.action, c.def ? c.def->exe_filename : c.filename, detail);
  }
  if (!els_) {
    if (done) done(make_error(ErrorCode::Unavailable, "pool '" + config_.name + "' has no EL port", "pool " + config_.name));
    return;
  }
  if (!done) done = [](const Status&) {};
  els_->apply(c, std::move(done));
}

void PoolImpl::run_interactions(const std::vector<proto::ElInteraction>& list, const PoolAction& a,
                                std::vector<ElCommand>& applied, std::function<void(Status)> all_done) {
  if (list.empty() || !els_) {
    all_done({});
    return;
  }
  std::vector<ElCommand> cmds;
  std::optional<proto::Error> first_error;  // an EL that cannot be started: the Action does not run unguarded
  for (const auto& ia : list) {
    ElCommand c;
    c.kind = ia.kind == proto::ElInteraction::Kind::Add ? ElCommand::Kind::Start : ElCommand::Kind::Stop;
    c.pool = config_.name;
    c.task = ia.task_id.value_or(a.task->id);  // "IDs will get actions IDs"; 0 = independent
    c.action = ia.action_id.value_or(a.id);
    c.el = ia.el_id;
    c.filename = ia.filename;
    if (c.kind == ElCommand::Kind::Start) {
      std::optional<proto::Error> why;
      if (ia.header) {
        c.def = ia.header;
      } else if (!ia.filename.empty() && config_.library) {
        if (auto p = config_.library->find(config_.library->el_dirs, ia.filename)) {
          auto l = proto::load_el(*p);
          if (l) c.def = *l.value;
          else why = make_error(ErrorCode::InvalidArgument, l.diagnostics.str(), p->string());
        }
      }
      if (!c.def) {
        if (!why)
          why = make_error(ErrorCode::NotFound, "EL " + std::to_string(ia.el_id) + ": no definition for '" + ia.filename + "'",
                           "Action " + a.def->name);
        if (!first_error) first_error = why;
        continue;
      }
    } else if (!c.def) {
      if (const proto::ElDef* d = el_book_.def(c.task, c.el)) c.def = *d;  // so an undo can start it again
    }
    cmds.push_back(std::move(c));
  }
  if (cmds.empty()) {
    all_done(first_error ? Status(*first_error) : Status{});
    return;
  }
  struct Pending {
    std::size_t left = 0;
    std::optional<proto::Error> error;
    std::function<void(Status)> done;
  };
  auto pending = std::make_shared<Pending>(Pending{cmds.size(), first_error, std::move(all_done)});
  std::weak_ptr<bool> alive = alive_;
  for (auto& c : cmds) {
    applied.push_back(c);
    el_apply(c, {}, [pending, alive](Status s) {
      if (auto l = alive.lock(); !l || !*l) return;
      if (!s.ok() && !pending->error) pending->error = s.error();
      if (--pending->left == 0) pending->done(pending->error ? Status(*pending->error) : Status{});
    });
  }
}

void PoolImpl::undo_interactions(const std::vector<ElCommand>& applied) {
  if (!els_) return;
  for (auto it = applied.rbegin(); it != applied.rend(); ++it) {
    ElCommand c = *it;
    if (c.kind == ElCommand::Kind::Start) {
      if (!el_book_.running(c.task, c.el)) continue;  // already stopped (its Task ended, removeEL)
      c.kind = ElCommand::Kind::Stop;
    } else {
      if (!c.def) continue;  // an EL this pool never saw started cannot be restarted
      c.kind = ElCommand::Kind::Start;
    }
    el_apply(c, "undo ELstart");
  }
}

void PoolImpl::stop_task_els(TaskState& task) {
  const std::vector<int> els = el_book_.of(task.id);
  for (int el : els) {
    ElCommand c;
    c.kind = ElCommand::Kind::Stop;
    c.pool = config_.name;
    c.task = task.id;
    c.el = el;
    el_apply(c, "Task ended");
  }
}

}  // namespace actionpool::engine::detail
