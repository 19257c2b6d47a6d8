// Running one Action: reservation → ELstart → aPlan → ELfinal, the abort stages and errors (SPEC §1.6).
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

// ---- execution ------------------------------------------------------------------------------

void PoolImpl::start(PoolAction& a) {
  const double now = loop_.now();
  exec_ = std::make_unique<Execution>();
  exec_->action = a.id;
  exec_->gen = ++exec_gen_;
  exec_->started_at = exec_->stage_started_at = now;
  exec_->t_p = a.stats->plan.mean;
  exec_->v_p = a.stats->plan.var;
  if (const Hot& h = hot_[index_.at(a.id)]; h.terms_selection == selection_count_ && h.terms_index < terms_.size()) {
    exec_->expected_tr = terms_[h.terms_index].t_r;
    exec_->expected_vr = terms_[h.terms_index].v_r;
  }
  ++a.stats->selected;
  TaskState& task = *a.task;
  if (!task.focused) {  // focus: stick to what was started (thesis §5.2)
    task.focused = true;
    if (config_.focus_bonus != 0)
      emit(EventKind::PriorityChanged, task.id, 0, task.def->name, number(task.priority(config_.focus_bonus)));
  }
  if (task.origin && task.origin->kind != proto::RemoteKind::Unmonitored && remote_)
    remote_->notify({RemoteNotice::Kind::Started, config_.name, task.origin->pool, task.origin->action, a.id, {}});
  if (a.remote == proto::RemoteKind::Unmonitored || a.remote == proto::RemoteKind::Monitored) {
    enter_stage(a, Stage::Sending, ActionStatus::Sending);
    send_remote(a);
    return;
  }
  enter_stage(a, Stage::Reserving, ActionStatus::Reserving);
  emit(EventKind::Reserving, task.id, a.id, a.def->name);
  if (a.target.is_self() || a.remote == proto::RemoteKind::Mutual) {
    // objectID=1: no reservation. A mutual original keeps the resource where it is (SPEC §1.4).
    emit(EventKind::Reserved, task.id, a.id, a.def->name, "no reservation needed");
    begin_el_start();
    return;
  }
  const std::uint64_t gen = exec_->gen;
  std::weak_ptr<bool> alive = alive_;
  // The continuation is posted so a resource that answers inside reserve() sees a consistent pool.
  auto res = resource_.reserve(a.target, [this, gen, alive](proto::Status err) {
    loop_.post([this, gen, alive, err] {
      if (auto l = alive.lock(); !l || !*l) return;
      if (!exec_ || exec_->gen != gen || exec_->stage != Stage::Reserving) return;
      PoolAction* ra = find(exec_->action);
      if (!ra) return;
      exec_->reservation.reset();
      if (!err.ok()) {
        handle_error(ra->id, err.error());
        return;
      }
      const double took = loop_.now() - exec_->stage_started_at - exec_->stage_paused_total;
      reservation_stat_.add(took, config_.reservation_lambda);
      stats_.put_reservation_time(config_.name, reservation_stat_);
      emit(EventKind::Reserved, ra->task->id, ra->id, ra->def->name);
      begin_el_start();
    });
  });
  if (exec_ && exec_->gen == gen) exec_->reservation = std::move(res);
}

// Each stage's time (a reservation's, an aPlan's) is measured from its start, less paused time.
void PoolImpl::enter_stage(PoolAction& a, Stage stage, ActionStatus status) {
  exec_->stage = stage;
  exec_->stage_started_at = loop_.now();
  exec_->stage_paused_total = 0;
  set_status(a, status);
}

void PoolImpl::begin_el_start() {
  PoolAction* a = find(exec_->action);
  enter_stage(*a, Stage::ElStart, ActionStatus::ElStart);
  const std::uint64_t gen = exec_->gen;
  run_interactions(a->def->el_start, *a, exec_->applied_start, [this, gen] {
    if (!exec_ || exec_->gen != gen) return;
    if (exec_->abort_requested) {  // ELstart blocks; an abort takes effect now, as an aPlan abort
      const bool remove = exec_->remove_after;
      const Id id = exec_->action;
      undo_running(exec_->abort_reason + " (stage ELstart)");
      if (remove) erase_action(id, EventKind::Removed, "removed");
      schedule_selection();
      return;
    }
    if (paused_) {
      exec_->plan_deferred = true;
      return;
    }
    begin_plan();
  });
}

void PoolImpl::begin_plan() {
  PoolAction* a = find(exec_->action);
  enter_stage(*a, Stage::Plan, ActionStatus::Running);
  emit(EventKind::Started, a->task->id, a->id, a->def->name);
  if (a->remote == proto::RemoteKind::Mutual) {
    send_remote(*a);  // the "aPlan" holds the resource until the remote Action ends
    return;
  }
  const std::uint64_t gen = exec_->gen;
  std::weak_ptr<bool> alive = alive_;
  if (a->def->plan.nodes.empty()) {
    loop_.post([this, gen, alive] {
      if (auto l = alive.lock(); !l || !*l) return;
      if (exec_ && exec_->gen == gen && exec_->stage == Stage::Plan) plan_done({});
    });
    return;
  }
  auto run = runner_.start(a->def->plan, a->params, [this, gen, alive](PlanResult r) {
    loop_.post([this, gen, alive, r = std::move(r)]() mutable {
      if (auto l = alive.lock(); !l || !*l) return;
      if (exec_ && exec_->gen == gen && exec_->stage == Stage::Plan) plan_done(std::move(r));
    });
  });
  if (exec_ && exec_->gen == gen) exec_->run = std::move(run);
}

void PoolImpl::plan_done(PlanResult result) {
  PoolAction* a = find(exec_->action);
  exec_->run.reset();
  if (result.error) {
    handle_error(a->id, *result.error);
    return;
  }
  if (a->remote != proto::RemoteKind::Mutual) {
    const double took = loop_.now() - exec_->stage_started_at - exec_->stage_paused_total;
    a->stats->plan.add(took, a->stats->lambda);
    stats_.put_plan_time(definition_key(*a->def), a->stats->plan);
  }
  begin_el_final();
}

void PoolImpl::begin_el_final() {
  PoolAction* a = find(exec_->action);
  enter_stage(*a, Stage::ElFinal, ActionStatus::ElFinal);
  const std::uint64_t gen = exec_->gen;
  std::vector<ElCommand> applied;  // ELfinal is the Action's effect; it is not undone
  run_interactions(a->def->el_final, *a, applied, [this, gen] {
    if (!exec_ || exec_->gen != gen) return;
    complete_running();
  });
}

void PoolImpl::complete_running() {
  const Id id = exec_->action;
  exec_.reset();
  ++exec_gen_;
  finish_completed(id);
}

void PoolImpl::finish_completed(Id id) {
  PoolAction* a = find(id);
  if (!a) return;
  set_status(*a, ActionStatus::Waiting);  // no longer running; erased below
  TaskState& task = *a->task;
  if (task.origin && task.origin->kind != proto::RemoteKind::Unmonitored && remote_)
    remote_->notify({RemoteNotice::Kind::Completed, config_.name, task.origin->pool, task.origin->action, id, {}});
  // OR alternatives of the same set go with it (thesis §5.6).
  std::vector<Id> alternatives;
  if (a->set_gen >= 0) {
    for (const auto& o : actions_)
      if (o->id != id && o->task == &task && o->set_gen == a->set_gen && o->order == a->order) alternatives.push_back(o->id);
  }
  const bool task_alive = !task.finished();
  erase_action(id, EventKind::Completed);
  if (task_alive) {
    for (Id alt : alternatives) erase_action(alt, EventKind::Removed, "alternative of Action " + std::to_string(id) + " completed");
  }
  schedule_selection();
}

bool PoolImpl::interrupt_running(const std::string& why, bool remove_after) {
  if (!exec_) return true;
  const Id id = exec_->action;
  switch (exec_->stage) {
    case Stage::Reserving:  // stop the motion (undo_running cancels the reservation)
      undo_running(why + " (stage reservation)");
      break;
    case Stage::ElStart:  // blocking: finish it, then treat as an aPlan abort
      if (exec_->plan_deferred) {  // ELstart already finished while the pool was paused
        undo_running(why + " (stage ELstart)");
        break;
      }
      [[fallthrough]];
    case Stage::Sending:
      exec_->abort_requested = true;
      exec_->remove_after = exec_->remove_after || remove_after;
      exec_->abort_reason = why;
      return false;
    case Stage::Plan:  // the aPlan's interruption routine, and ELstart undone
      if (exec_->run) exec_->run->abort();
      exec_->run.reset();
      if (PoolAction* a = find(id); a && a->remote == proto::RemoteKind::Mutual && a->remote_id && remote_) {
        remote_->remove(a->remote_pool, a->remote_id);
        a->remote_id = 0;
      }
      undo_running(why + " (stage aPlan)");
      break;
    case Stage::ElFinal:  // the effect is there: not aborted, ELfinal runs to the end
      return false;
  }
  if (remove_after) erase_action(id, EventKind::Removed, why);
  return true;
}

void PoolImpl::undo_running(const std::string& why) {
  const Id id = exec_->action;
  std::vector<ElCommand> applied = std::move(exec_->applied_start);
  if (exec_->reservation) exec_->reservation->cancel();
  if (exec_->run) exec_->run->abort();
  exec_.reset();
  ++exec_gen_;
  undo_interactions(applied);
  PoolAction* a = find(id);
  if (!a) return;
  set_status(*a, ActionStatus::Waiting);  // back in the pool, unchanged: restarts from its reservation
  a->remote_id = 0;
  emit(EventKind::Interrupted, a->task->id, id, a->def->name, why);
  if (a->task->origin && a->task->origin->kind != proto::RemoteKind::Unmonitored && remote_)
    remote_->notify({RemoteNotice::Kind::Interrupted, config_.name, a->task->origin->pool, a->task->origin->action, id, {}});
}

void PoolImpl::handle_error(Id id, proto::Error error) {
  PoolAction* a = find(id);
  if (!a) return;
  const Id task_id = a->task->id;
  record_error(task_id, id, error);
  if (exec_ && exec_->action == id) {
    std::vector<ElCommand> applied = std::move(exec_->applied_start);
    if (exec_->reservation) exec_->reservation->cancel();
    if (exec_->run) exec_->run->abort();
    exec_.reset();
    ++exec_gen_;
    undo_interactions(applied);
  }
  if (a->remote_id && remote_ && a->remote == proto::RemoteKind::Mutual) remote_->remove(a->remote_pool, a->remote_id);
  a->remote_id = 0;
  set_status(*a, ActionStatus::Waiting);
  TaskState& task = *a->task;
  if (error.severity == proto::Severity::Recoverable) {
    // Recoverable: the Task is paused with its error until a user fixes it and resumes.
    emit(EventKind::Interrupted, task_id, id, a->def->name, "recoverable error: " + error.message, error);
    task.error = error;
    if (!task.paused) {
      task.paused = true;
      emit(EventKind::TaskPaused, task_id, 0, task.def->name, error.message, error);
    }
  } else {
    ++a->failures;
    emit(EventKind::Failed, task_id, id, a->def->name,
         "failure " + std::to_string(a->failures) + " of " + std::to_string(config_.retry_limit + 1), error);
    if (a->failures > config_.retry_limit) finish_task(task, TaskStatus::Failed, error);
  }
  schedule_selection();
}

void PoolImpl::fail_running(proto::Error error) {
  if (exec_) handle_error(exec_->action, std::move(error));
}

}  // namespace actionpool::engine::detail
