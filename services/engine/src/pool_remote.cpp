// Remote Actions (thesis §5.6.1, SPEC §1.4): sending, and what a pool receives from others.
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

// ---- remote Actions (SPEC §1.4) ---------------------------------------------------------------

bool PoolImpl::sent_directly(const PoolAction& a) {
  return a.remote == proto::RemoteKind::Unmonitored || a.remote == proto::RemoteKind::Monitored;
}

RemoteRequest PoolImpl::make_request(const PoolAction& a) const {
  RemoteRequest req;
  req.from_pool = config_.name;
  req.to_pool = a.remote_pool;
  req.kind = a.remote;
  req.origin_task = a.task->id;
  req.origin_action = a.id;
  req.action = *a.def;
  // The definition keeps its own `pool`: when it names yet another pool, the receiving pool
  // sends it on (a chain of mutual Actions, SPEC §1.4); naming the receiving pool it runs there.
  if (req.action.pool && *req.action.pool == a.remote_pool) req.action.pool.reset();
  req.priority = a.own_priority ? *a.own_priority : a.task->priority(config_.focus_bonus);
  req.parameters = a.params;
  return req;
}

void PoolImpl::notify_origin(TaskState& task, RemoteNotice::Kind kind, Id action, std::optional<proto::Error> error) {
  if (!task.origin || task.origin->kind == proto::RemoteKind::Unmonitored || !remote_) return;
  remote_->notify({kind, config_.name, task.origin->pool, task.origin->action, action, std::move(error)});
  // After its end the origin hears nothing more of it.
  if (kind == RemoteNotice::Kind::Completed || kind == RemoteNotice::Kind::Failed || kind == RemoteNotice::Kind::Removed)
    task.origin->kind = proto::RemoteKind::Unmonitored;
}

// Unmonitored and monitored Actions of unpaused Tasks go out as soon as they are in the pool (their
// set opened, or they were added on their own), and again after a retry or a resume.
void PoolImpl::dispatch_sends() {
  if (paused_ || direct_count_ == 0) return;
  std::vector<Id> ids;
  for (const Hot& h : hot_)
    if (h.direct && h.status == ActionStatus::Waiting && !h.task->paused) ids.push_back(h.id);
  for (Id id : ids) {
    PoolAction* a = find(id);  // an earlier send's error may have removed it
    if (a && a->status == ActionStatus::Waiting && !a->task->paused && !a->task->finished()) send_direct(*a);
  }
}

// Sends a's remote Action. When the other pool answers: if `wanted` says the Action no longer
// waits for it (removed, interrupted), an accepted one is taken back there if take_back_unwanted;
// a refusal is the Action's error; else its remote id is kept and `accepted` goes on.
void PoolImpl::send(PoolAction& a, std::function<bool(const PoolAction*)> wanted, bool take_back_unwanted,
                    std::function<void(PoolAction&)> accepted) {
  if (!remote_) {
    handle_error(a.id, make_error(ErrorCode::Unavailable,
                                  "no remote port: cannot send Action '" + a.def->name + "' to pool '" + a.remote_pool + "'",
                                  "pool " + config_.name));
    return;
  }
  const Id id = a.id;
  const std::string pool = a.remote_pool;
  std::weak_ptr<bool> alive = alive_;
  remote_->send(make_request(a), [this, id, pool, alive, wanted = std::move(wanted), take_back_unwanted,
                                  accepted = std::move(accepted)](Result<Id> r) {
    if (auto l = alive.lock(); !l || !*l) return;
    PoolAction* sa = find(id);
    if (!wanted(sa)) {
      if (r.ok() && remote_ && take_back_unwanted) remote_->remove(pool, r.value());
      return;
    }
    if (!r.ok()) {
      handle_error(id, r.error());
      return;
    }
    sa->remote_id = r.value();
    emit(EventKind::RemoteSent, sa->task->id, id, sa->def->name, "to pool " + pool + " as Action " + std::to_string(sa->remote_id));
    accepted(*sa);
  });
}

void PoolImpl::send_direct(PoolAction& a) {
  TaskState& task = *a.task;
  if (!task.focused) {  // sending is starting it (thesis §5.2 focus)
    task.focused = true;
    if (config_.focus_bonus != 0)
      emit(EventKind::PriorityChanged, task.id, 0, task.def->name, number(task.priority(config_.focus_bonus)));
  }
  set_status(a, ActionStatus::Sending);
  const bool monitored = a.remote == proto::RemoteKind::Monitored;
  // Removed meanwhile: a monitored one is taken back, an unmonitored one stays there (forgotten).
  send(a, [](const PoolAction* sa) { return sa && sa->status == ActionStatus::Sending; }, monitored,
       [this, monitored](PoolAction& sa) {
         if (!monitored) {
           // Sent and forgotten: an accepted send is done, even if its Task was paused meanwhile
           // (issue 12, point 2); it is never sent again.
           finish_completed(sa.id);
         } else if (sa.task->paused) {  // paused while being sent: taken back, sent again on resume
           take_back(sa, "task paused");
         } else {
           // A placeholder stays until the remote Action completes; it holds the wall but does
           // not compete for this resource.
           set_status(sa, ActionStatus::RemotePending);
         }
       });
}

// A monitored Action of a Task that is paused: aborted in the other pool (removed there, so its
// interruption routine runs) and sent again when the Task resumes (issue 12, point 4).
void PoolImpl::take_back(PoolAction& a, const std::string& why) {
  if (a.remote_id && remote_) remote_->remove(a.remote_pool, a.remote_id);
  a.remote_id = 0;
  set_status(a, ActionStatus::Waiting);
  emit(EventKind::Interrupted, a.task->id, a.id, a.def->name, why + " (aborted in pool " + a.remote_pool + ")");
}

// A mutual original sends its remote Action once it holds this resource; it stays running until
// the remote one ends. Interrupted or removed meanwhile, the remote one is taken back.
void PoolImpl::send_mutual(PoolAction& a) {
  const std::uint64_t gen = exec_->gen;
  const Id id = a.id;
  send(a, [this, gen, id](const PoolAction* sa) { return sa && exec_ && exec_->gen == gen && exec_->action == id; }, true,
       [](PoolAction&) {});
}

Result<Id> PoolImpl::accept_remote(const RemoteRequest& req) {
  if (auto s = check_priority(req.priority, "remote Action '" + req.action.name + "' from pool " + req.from_pool); !s.ok())
    return s.error();
  if (auto s = check_action(req.action); !s.ok()) return s.error();
  auto def = std::make_shared<proto::Task>();
  def->name = req.action.name;
  def->priority = req.priority;
  def->description = "remote Action from pool " + req.from_pool;
  TaskStart start;
  start.parameters = req.parameters;
  auto t = create_task(def, start, true);
  TaskState* task = find_task(t.value());
  task->origin = RemoteOrigin{req.from_pool, req.origin_action, req.kind};
  auto r = insert_action(*task, std::make_shared<const proto::Action>(req.action), nullptr, -1, std::nullopt);
  // A link of a mutual chain stays mutual: it holds this resource too until the next one ends.
  if (r.ok() && req.kind == proto::RemoteKind::Mutual)
    if (PoolAction* a = find(r.value()); a && a->remote != proto::RemoteKind::None) {
      a->remote = proto::RemoteKind::Mutual;
      if (Hot& h = hot_[index_.at(a->id)]; h.direct) {  // selected and held here like any mutual original
        h.direct = false;
        --direct_count_;
      }
    }
  return r;
}

void PoolImpl::remote_remove(Id id) {
  PoolAction* a = find(id);
  if (!a) return;
  if (a->task->origin) a->task->origin->kind = proto::RemoteKind::Unmonitored;  // the origin asked: no notice back
  static_cast<void>(remove_action(id));  // cannot fail: the Action was just found
}

void PoolImpl::remote_notice(const RemoteNotice& n) {
  // A notice counts only for an outstanding remote Action of this pool, from the pool it was sent
  // to, about the Action it runs there (issue 12, point 11); anything else is stale or forged.
  PoolAction* a = find(n.origin_action);
  if (!a || a->remote == proto::RemoteKind::None || n.remote_action == 0 || a->remote_id != n.remote_action ||
      a->remote_pool != n.from_pool || (!n.to_pool.empty() && !is_me(n.to_pool)))
    return;
  const bool running = is_running(a->id);
  switch (n.kind) {
    case RemoteNotice::Kind::Started:
      return;
    case RemoteNotice::Kind::Completed:
      emit(EventKind::RemoteDone, a->task->id, a->id, a->def->name, "completed in pool " + n.from_pool);
      if (a->remote == proto::RemoteKind::Mutual && running && exec_->stage == Stage::Plan) {
        plan_done({});  // mutual: the original's aPlan ends with the remote one
      } else if (a->remote == proto::RemoteKind::Monitored && a->status == ActionStatus::RemotePending) {
        a->remote_id = 0;
        finish_completed(a->id);  // counts as completed in its set; OR alternatives go
      }
      return;
    case RemoteNotice::Kind::Failed: {
      proto::Error err = n.error.value_or(make_error(ErrorCode::Failed, "remote Action failed", "pool " + n.from_pool));
      a->remote_id = 0;
      if (running || a->status == ActionStatus::RemotePending) handle_error(a->id, err);
      return;
    }
    case RemoteNotice::Kind::Interrupted:
      // Monitored: treated like any Action there. Mutual: the original is restarted.
      if (running && a->remote == proto::RemoteKind::Mutual && exec_->stage == Stage::Plan) {
        undo_running("remote Action interrupted in pool " + n.from_pool);  // end() takes the remote one back
        schedule_selection();
      }
      return;
    case RemoteNotice::Kind::Removed:
      a->remote_id = 0;
      remove(a->id, "remote Action removed in pool " + n.from_pool);
      schedule_selection();
      return;
  }
}

}  // namespace actionpool::engine::detail
