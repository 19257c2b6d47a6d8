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
  notify_origin(task, RemoteNotice::Kind::Started, a.id);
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
  run_interactions(a->def->el_start, *a, exec_->applied_start, [this, gen](Status s) {
    if (!exec_ || exec_->gen != gen) return;
    if (!s.ok()) {
      // The listener refused an EL that guards the aPlan (issue 12, point 7): the aPlan must not
      // run unguarded. The Action is undone and its Task paused with the error.
      proto::Error e = s.error();
      e.severity = proto::Severity::Recoverable;
      e.message = "ELstart of Action '" + find(exec_->action)->def->name + "' refused: " + e.message;
      handle_error(exec_->action, std::move(e));
      return;
    }
    if (exec_->abort_requested) {  // ELstart blocks; an abort takes effect now, as an aPlan abort
      const bool remove_after = exec_->remove_after;
      const Id id = exec_->action;
      const std::string why = exec_->abort_reason;
      undo_running(why + " (stage ELstart)");
      if (remove_after) erase_action(id, EventKind::Removed, why);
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
    send_mutual(*a);  // the "aPlan" holds the resource until the remote Action ends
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
  run_interactions(a->def->el_final, *a, applied, [this, gen](const Status& s) {
    if (!exec_ || exec_->gen != gen) return;
    if (!s.ok()) record_error(find(exec_->action)->task->id, exec_->action, s.error());  // the effect is there
    complete_running();
  });
}

void PoolImpl::complete_running() {
  const Id id = end(End::Completed);
  finish_completed(id);
}

void PoolImpl::finish_completed(Id id) {
  PoolAction* a = find(id);
  if (!a) return;
  set_status(*a, ActionStatus::Waiting);  // no longer running; erased below
  count_zero_time_end();
  TaskState& task = *a->task;
  notify_origin(task, RemoteNotice::Kind::Completed, id);
  // OR alternatives of the same set go with it (thesis §5.6), the running one by its abort stage.
  std::vector<Id> alternatives;
  if (a->set_gen >= 0) {
    for (const auto& o : actions_)
      if (o->id != id && o->task == &task && o->set_gen == a->set_gen && o->order == a->order) alternatives.push_back(o->id);
  }
  const bool task_alive = !task.finished();
  erase_action(id, EventKind::Completed);
  if (task_alive) {
    for (Id alt : alternatives)
      if (find(alt)) remove(alt, "alternative of Action " + std::to_string(id) + " completed");
  }
  schedule_selection();
}

bool PoolImpl::interrupt_running(const std::string& why, bool remove_after) {
  if (!exec_) return true;
  const Id id = exec_->action;
  switch (exec_->stage) {
    case Stage::Reserving:  // stop the motion (end() cancels the reservation)
      undo_running(why + " (stage reservation)");
      break;
    case Stage::ElStart:  // blocking: finish it, then treat as an aPlan abort
      if (exec_->plan_deferred) {  // ELstart already finished while the pool was paused
        undo_running(why + " (stage ELstart)");
        break;
      }
      exec_->abort_requested = true;
      exec_->remove_after = exec_->remove_after || remove_after;
      exec_->abort_reason = why;
      return false;
    case Stage::Plan:  // the aPlan's interruption routine, and ELstart undone
      undo_running(why + " (stage aPlan)");
      break;
    case Stage::ElFinal:  // the effect is there: not aborted, ELfinal runs to the end
      return false;
  }
  if (remove_after) erase_action(id, EventKind::Removed, why);
  return true;
}

Id PoolImpl::end(End how) {
  Execution& x = *exec_;
  const Id id = x.action;
  std::vector<ElCommand> applied = std::move(x.applied_start);
  if (x.reservation) x.reservation->cancel();
  if (x.run) x.run->abort();
  PoolAction* a = find(id);
  if (a && how != End::Completed && a->remote == proto::RemoteKind::Mutual && a->remote_id && remote_)
    remote_->remove(a->remote_pool, a->remote_id);
  if (a && a->remote == proto::RemoteKind::Mutual) a->remote_id = 0;
  exec_.reset();
  ++exec_gen_;
  if (how != End::Completed) undo_interactions(applied);
  if (a) set_status(*a, ActionStatus::Waiting);
  return id;
}

// Issue 7, point 9: Actions that take no time and need no travel (or unmonitored sends) would let
// a periodic Task loop at one instant forever. After zero_time_budget completions in a row without
// robot time passing, the next selection waits zero_time_yield seconds (schedule_selection reads
// zero_time_ends_), as the interpreter yields after 256 zero-time transitions.
void PoolImpl::count_zero_time_end() {
  const double now = loop_.now();
  if (now == last_end_at_) {
    ++zero_time_ends_;
  } else {
    zero_time_ends_ = 0;
    last_end_at_ = now;
  }
}

void PoolImpl::undo_running(const std::string& why) {
  const Id id = end(End::Undone);
  PoolAction* a = find(id);
  if (!a) return;
  // back in the pool, unchanged: restarts from its reservation
  emit(EventKind::Interrupted, a->task->id, id, a->def->name, why);
  notify_origin(*a->task, RemoteNotice::Kind::Interrupted, id);
}

void PoolImpl::handle_error(Id id, proto::Error error) {
  PoolAction* a = find(id);
  if (!a) return;
  const Id task_id = a->task->id;
  record_error(task_id, id, error);
  if (is_running(id)) {
    end(End::Undone);
  } else {  // a remote Action sent from here: take back what is left of it
    if (a->remote_id && remote_ && a->remote == proto::RemoteKind::Mutual) remote_->remove(a->remote_pool, a->remote_id);
    a->remote_id = 0;
    set_status(*a, ActionStatus::Waiting);
  }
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
    if (a->failures > config_.retry_limit) {
      // Past its retry limit. An OR alternative that failed leaves the others their chance
      // (issue 12, point 8): the Task fails only when no alternative of it is left.
      bool alternative_left = false;
      if (a->set_gen >= 0)
        for (const auto& o : actions_)
          if (o->id != id && o->task == &task && o->set_gen == a->set_gen && o->order == a->order) alternative_left = true;
      if (alternative_left) {
        erase_action(id, EventKind::Removed, "failed past its retry limit; its alternatives remain");
      } else {
        finish_task(task, TaskStatus::Failed, error);
      }
    }
  }
  schedule_selection();
}

}  // namespace actionpool::engine::detail
