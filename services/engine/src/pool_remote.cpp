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

void PoolImpl::send_remote(PoolAction& a) {
  if (!remote_) {
    fail_running(make_error(ErrorCode::Unavailable, "no remote port: cannot send Action '" + a.def->name + "' to pool '" + a.remote_pool + "'",
                            "pool " + config_.name));
    return;
  }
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
  const std::uint64_t gen = exec_->gen;
  const Id id = a.id;
  std::weak_ptr<bool> alive = alive_;
  remote_->send(req, [this, gen, id, alive](Result<Id> r) {
    if (auto l = alive.lock(); !l || !*l) return;
    PoolAction* sa = find(id);
    const bool current = exec_ && exec_->gen == gen && exec_->action == id;
    if (!sa || !current) {  // interrupted or removed meanwhile: take the remote one back
      if (r.ok() && remote_ && (!sa || sa->remote != proto::RemoteKind::Unmonitored)) {
        std::string pool = sa ? sa->remote_pool : std::string();
        if (!pool.empty()) remote_->remove(pool, r.value());
      }
      return;
    }
    if (!r.ok()) {
      handle_error(id, r.error());
      return;
    }
    sa->remote_id = r.value();
    emit(EventKind::RemoteSent, sa->task->id, id, sa->def->name,
         "to pool " + sa->remote_pool + " as Action " + std::to_string(sa->remote_id));
    if (sa->remote == proto::RemoteKind::Mutual) return;  // stays running until the remote one ends
    if (exec_->abort_requested) {
      const bool remove = exec_->remove_after;
      const std::string why = exec_->abort_reason;
      if (sa->remote == proto::RemoteKind::Monitored) remote_->remove(sa->remote_pool, sa->remote_id);
      undo_running(why + " (stage sending)");
      if (remove) erase_action(id, EventKind::Removed, why);
      schedule_selection();
      return;
    }
    if (sa->remote == proto::RemoteKind::Unmonitored) {  // sent and forgotten: done here
      complete_running();
      return;
    }
    // Monitored: a placeholder stays until the remote Action completes; the resource is free.
    set_status(*sa, ActionStatus::RemotePending);
    exec_.reset();
    ++exec_gen_;
    schedule_selection();
  });
}

Result<Id> PoolImpl::accept_remote(const RemoteRequest& req) {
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
    if (PoolAction* a = find(r.value()); a && a->remote != proto::RemoteKind::None) a->remote = proto::RemoteKind::Mutual;
  return r;
}

void PoolImpl::remote_remove(Id id) {
  PoolAction* a = find(id);
  if (!a) return;
  if (a->task->origin) a->task->origin->kind = proto::RemoteKind::Unmonitored;  // the origin asked: no notice back
  static_cast<void>(remove_action(id));  // cannot fail: the Action was just found
}

void PoolImpl::remote_notice(const RemoteNotice& n) {
  PoolAction* a = find(n.origin_action);
  if (!a || a->remote_id != n.remote_action) return;  // stale: that send was taken back
  const bool running = exec_ && exec_->action == a->id;
  switch (n.kind) {
    case RemoteNotice::Kind::Started:
      return;
    case RemoteNotice::Kind::Completed:
      emit(EventKind::RemoteDone, a->task->id, a->id, a->def->name, "completed in pool " + n.from_pool);
      if (running && exec_->stage == Stage::Plan) {
        plan_done({});  // mutual: the original's aPlan ends with the remote one
      } else if (a->status == ActionStatus::RemotePending) {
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
        remote_->remove(a->remote_pool, a->remote_id);
        a->remote_id = 0;
        undo_running("remote Action interrupted in pool " + n.from_pool);
        schedule_selection();
      }
      return;
    case RemoteNotice::Kind::Removed:
      a->remote_id = 0;
      if (running) {
        interrupt_running("remote Action removed in pool " + n.from_pool, true);
      } else {
        erase_action(a->id, EventKind::Removed, "remote Action removed in pool " + n.from_pool);
      }
      schedule_selection();
      return;
  }
}

}  // namespace actionpool::engine::detail
