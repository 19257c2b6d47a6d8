#include "pool_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "actionpool/proto/xml.hpp"

namespace actionpool::engine::detail {

namespace {

constexpr std::uint32_t kNoSlot = std::numeric_limits<std::uint32_t>::max();

using proto::ErrorCode;
using proto::make_error;
using proto::Result;
using proto::Status;

proto::Error no_such(std::string_view what, Id id, const std::string& pool) {
  return make_error(ErrorCode::NotFound, "no " + std::string(what) + " " + std::to_string(id) + " in pool '" + pool + "'",
                    "pool " + pool);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

proto::Value param_value(const proto::Parameter& p) {
  if (p.type != proto::ValueType::Unknown) {
    if (auto v = proto::Value::parse(p.type, p.value)) return *v;
  }
  return proto::Value(p.value);
}

}  // namespace

// ---- construction ---------------------------------------------------------------------------

PoolImpl::PoolImpl(PoolConfig config, hal::EventLoop& loop, hal::Resource& resource, PlanRunner& runner,
                       StatsStore& stats, ElPort* els, RemotePort* remote)
    : config_(std::move(config)),
      loop_(loop),
      resource_(resource),
      runner_(runner),
      stats_(stats),
      els_(els),
      remote_(remote),
      rng_(config_.seed),
      alive_(std::make_shared<bool>(true)) {
  if (auto s = stats_.reservation_time(config_.name)) {
    reservation_stat_ = *s;
  } else {
    reservation_stat_.mean = config_.t_ave_initial;
  }
}

PoolImpl::~PoolImpl() {
  *alive_ = false;
  if (selection_scheduled_) loop_.cancel(selection_timer_);
  if (exec_) {
    if (exec_->reservation) exec_->reservation->cancel();
    if (exec_->run) exec_->run->abort();
  }
}

void PoolImpl::add_observer(PoolObserver* observer) {
  if (observer) observers_.push_back(observer);
}
void PoolImpl::remove_observer(PoolObserver* observer) {
  observers_.erase(std::remove(observers_.begin(), observers_.end(), observer), observers_.end());
}

bool PoolImpl::is_me(const std::string& pool) const {
  return pool == config_.name || std::find(config_.aliases.begin(), config_.aliases.end(), pool) != config_.aliases.end();
}

std::string PoolImpl::definition_key(const proto::Action& action) {
  if (!action.source_file.empty()) return std::filesystem::path(action.source_file).filename().string();
  return action.name;
}

PoolImpl::DefStats& PoolImpl::def_stats(const proto::Action& def) {
  const std::string key = definition_key(def);
  auto it = def_stats_.find(key);
  if (it != def_stats_.end()) return *it->second;
  auto s = std::make_unique<DefStats>();
  if (auto stored = stats_.plan_time(key)) {
    s->plan = *stored;
  } else {
    s->plan.mean = def.time_mean;  // the XML time="mean, var" is the prior
    s->plan.var = def.time_var;
  }
  s->lambda = def.lambda;
  return *def_stats_.emplace(key, std::move(s)).first->second;
}

PoolImpl::PoolAction* PoolImpl::find(Id action) {
  auto it = index_.find(action);
  return it == index_.end() ? nullptr : actions_[it->second].get();
}
const PoolImpl::PoolAction* PoolImpl::find(Id action) const {
  auto it = index_.find(action);
  return it == index_.end() ? nullptr : actions_[it->second].get();
}
PoolImpl::TaskState* PoolImpl::find_task(Id task) {
  auto it = tasks_.find(task);
  return it == tasks_.end() ? nullptr : it->second.get();
}

void PoolImpl::set_status(PoolAction& a, ActionStatus status) {
  a.status = status;
  hot_[index_.at(a.id)].status = status;
}

double PoolImpl::effective_priority(const Hot& h, double now) const {
  const double base = h.own_priority ? *h.own_priority : h.task->priority(config_.focus_bonus);
  return base + config_.aging_rate * std::max(0.0, now - h.added_at);
}

double PoolImpl::effective_priority(const PoolAction& a, double now) const {
  const double base = a.own_priority ? *a.own_priority : a.task->priority(config_.focus_bonus);
  // Aging counts from when the Action entered the pool, also while it runs and across
  // interruptions: the running Action then never falls behind younger ones by aging alone, so
  // aging cannot make the pool thrash.
  return base + config_.aging_rate * std::max(0.0, now - a.added_at);
}

double PoolImpl::t_ave() const { return std::max(reservation_stat_.mean, config_.t_ave_min); }

std::optional<RunningStat> PoolImpl::plan_stats(const std::string& key) const {
  auto it = def_stats_.find(key);
  if (it != def_stats_.end()) return it->second->plan;
  return stats_.plan_time(key);
}

// ---- events and errors ----------------------------------------------------------------------

void PoolImpl::emit(EventKind kind, Id task, Id action, std::string name, std::string detail,
                      std::optional<proto::Error> error) {
  if (observers_.empty()) return;
  PoolEvent e;
  e.kind = kind;
  e.time = loop_.now();
  e.pool = config_.name;
  e.task = task;
  e.action = action;
  e.name = std::move(name);
  e.detail = std::move(detail);
  e.error = std::move(error);
  for (auto* o : observers_) o->on_event(e);
}

void PoolImpl::record_error(Id task, Id action, proto::Error error) {
  errors_.push_back({loop_.now(), task, action, error});
  std::string name;
  if (auto* a = find(action)) name = a->def->name;
  emit(EventKind::Error, task, action, std::move(name), std::string(proto::to_string(error.severity)), error);
}

// ---- Tasks and the tPlan (SPEC §1.3) ----------------------------------------------------------

Result<Id> PoolImpl::add_task(proto::Task task, const TaskStart& start) {
  // Refuse a Task whose entries are not resolved, before changing anything.
  for (const auto& e : task.entries) {
    if (!e.filename.empty() && !e.action) {
      return make_error(ErrorCode::InvalidArgument, "Task '" + task.name + "': entry '" + e.filename + "' (line " +
                            std::to_string(e.line) + ") has no resolved Action definition",
                        "pool " + config_.name);
    }
  }
  return create_task(std::make_shared<proto::Task>(std::move(task)), start, false);
}

Result<Id> PoolImpl::add_task_file(const std::string& name, const TaskStart& start) {
  if (!config_.library) return make_error(ErrorCode::Conflict, "pool '" + config_.name + "' has no task library configured", "pool " + config_.name);
  std::string file = name;
  if (file.size() < 4 || file.substr(file.size() - 4) != ".xml") file += ".xml";
  auto path = config_.library->find(config_.library->task_dirs, file);
  if (!path) return make_error(ErrorCode::NotFound, "no Task file '" + file + "' in the task library", "pool " + config_.name);
  auto loaded = proto::load_task(*path);
  if (!loaded) return make_error(ErrorCode::InvalidArgument, loaded.diagnostics.str(), path->string());
  proto::Diagnostics diags;
  proto::resolve(*loaded.value, *config_.library, diags);
  if (diags.has_errors()) return make_error(ErrorCode::InvalidArgument, diags.str(), path->string());
  return add_task(std::move(*loaded.value), start);
}

Result<Id> PoolImpl::create_task(std::shared_ptr<proto::Task> def, const TaskStart& start, bool placeholder) {
  auto t = std::make_unique<TaskState>();
  t->id = next_task_id_++;
  def->id = t->id;
  t->def = def;
  t->start = start;
  t->base_priority = start.priority.value_or(def->priority);
  t->placeholder = placeholder;
  // Sets of the tPlan: a wall entry closes the current set (a wall entry that also names an
  // Action file opens the next set with it); entries after last="1" are not part of the plan.
  std::vector<std::size_t> current;
  for (std::size_t i = 0; i < def->entries.size(); ++i) {
    const auto& e = def->entries[i];
    if (e.wall) {
      t->sets.push_back(std::move(current));
      current.clear();
    }
    if (!e.filename.empty() || e.action) current.push_back(i);
    if (e.last) break;
  }
  t->sets.push_back(std::move(current));
  TaskState& ref = *t;
  tasks_.emplace(ref.id, std::move(t));
  emit(EventKind::TaskAdded, ref.id, 0, def->name);
  if (!placeholder) add_next_sets(ref);
  return ref.id;
}

Result<Id> PoolImpl::insert_action(TaskState& task, std::shared_ptr<const proto::Action> def,
                                     const proto::TaskEntry* entry, int set_gen, std::optional<double> priority) {
  auto a = std::make_unique<PoolAction>();
  a->id = next_action_id_++;
  a->task = &task;
  a->def = def;
  a->own_priority = priority;
  a->added_at = loop_.now();
  a->set_gen = set_gen;
  a->stats = &def_stats(*def);
  // Parameters, most specific last: Task parameters, the entry's, the Task's targets, then what
  // this start of the Task gave (thesis Table 6.2: Task parameters override the Action's).
  for (const auto& p : task.def->parameters) a->params[p.name] = param_value(p);
  if (entry) {
    a->order = entry->order;
    for (const auto& p : entry->parameters) a->params[p.name] = param_value(p);
  }
  for (const auto& tr : task.def->targets)
    if (!tr.name.empty()) a->params[tr.name] = proto::Value(static_cast<std::int64_t>(tr.id));
  for (const auto& tr : task.start.targets)
    if (!tr.name.empty()) a->params[tr.name] = proto::Value(static_cast<std::int64_t>(tr.id));
  for (const auto& [k, v] : task.start.parameters) a->params[k] = v;
  a->target.object_id = def->object_id;
  a->target.location = def->location;
  a->target.sigma = def->sigma;
  // A parameter or Target named objectID retargets the Action to that world-model object.
  if (auto it = a->params.find("objectID"); it != a->params.end()) {
    if (auto id = it->second.as_int()) {
      a->target.object_id = *id;
      a->target.location.clear();
    }
  }
  const std::optional<std::string> pool = entry && entry->pool ? entry->pool : def->pool;
  if (pool && !pool->empty() && !is_me(*pool)) {
    a->remote_pool = *pool;
    a->remote = entry && entry->remote != proto::RemoteKind::None ? entry->remote : config_.default_remote;
  }
  // An Action with nothing to do and nowhere to go only holds its Task (thesis §5.2).
  if (def->plan.nodes.empty() && def->location.empty() && !def->object_id && a->remote == proto::RemoteKind::None)
    a->status = ActionStatus::Placeholder;  // before its hot row exists
  const Id id = a->id;
  index_[id] = actions_.size();
  Hot h;
  h.id = id;
  h.task = &task;
  h.stats = a->stats;
  h.target = &a->target;
  h.added_at = a->added_at;
  h.own_priority = a->own_priority;
  h.status = a->status;
  // Unmonitored/monitored remote Actions do not use this resource and a mutual original holds it
  // where it is; objectID=1 never needs a context switch.
  h.no_estimate = a->target.is_self() || a->remote != proto::RemoteKind::None;
  hot_.push_back(h);
  actions_.push_back(std::move(a));
  ++task.live;
  emit(EventKind::ActionAdded, task.id, id, def->name);
  schedule_selection();
  return id;
}

void PoolImpl::add_next_sets(TaskState& task) {
  while (!task.finished() && task.set_pending == 0) {
    if (task.next_set < task.sets.size()) {
      const auto& set = task.sets[task.next_set++];
      const int gen = ++task.set_gen;
      for (std::size_t idx : set) {
        const auto& entry = task.def->entries[idx];
        if (!entry.action) continue;  // refused at add_task
        auto def = std::make_shared<const proto::Action>(*entry.action);
        if (insert_action(task, def, &entry, gen, std::nullopt).ok()) {
          ++task.set_pending;
          task.added_this_cycle = true;
        }
      }
      continue;
    }
    if (task.live > 0) return;  // Actions its ELs added are still in the pool
    if (task.def->replay && task.added_this_cycle) {  // periodic: start over
      ++task.cycles;
      task.next_set = 0;
      task.added_this_cycle = false;
      emit(EventKind::TaskRestarted, task.id, 0, task.def->name, "cycle " + std::to_string(task.cycles));
      continue;
    }
    if (task.def->permanent || task.def->replay) {  // permanent (or an empty periodic Task): stays with its ELs
      if (task.status != TaskStatus::Idle) {
        task.status = TaskStatus::Idle;
        emit(EventKind::TaskCompleted, task.id, 0, task.def->name, "idle (permanent)");
      }
      return;
    }
    finish_task(task, TaskStatus::Completed);
    return;
  }
}

void PoolImpl::after_action_gone(TaskState& task) {
  if (task.finished()) return;
  if (task.placeholder && task.live == 0) {
    finish_task(task, TaskStatus::Completed);
    return;
  }
  if (!task.placeholder) add_next_sets(task);
}

void PoolImpl::finish_task(TaskState& task, TaskStatus status, std::optional<proto::Error> error) {
  if (task.finished()) return;
  task.status = status;
  if (error) task.error = error;
  // A remote Action that failed here is reported to its origin once, before it is removed.
  if (task.origin && task.origin->kind != proto::RemoteKind::Unmonitored && remote_ && status == TaskStatus::Failed) {
    Id remote_id = 0;
    for (const auto& a : actions_)
      if (a->task == &task) remote_id = a->id;
    remote_->notify({RemoteNotice::Kind::Failed, config_.name, task.origin->pool, task.origin->action, remote_id, task.error});
    task.origin->kind = proto::RemoteKind::Unmonitored;  // no Removed notice after the failure
  }
  // Its running Action first (by its abort stage), then the rest of its Actions and its ELs.
  if (exec_) {
    if (auto* r = find(exec_->action); r && r->task == &task) interrupt_running("task " + std::string(to_string(status)), true);
  }
  std::vector<Id> ids;
  for (const auto& a : actions_)
    if (a->task == &task && !(exec_ && exec_->action == a->id)) ids.push_back(a->id);
  for (Id id : ids) erase_action(id, EventKind::Removed, "task " + std::string(to_string(status)));
  stop_task_els(task);
  const EventKind kind = status == TaskStatus::Completed ? EventKind::TaskCompleted
                         : status == TaskStatus::Failed  ? EventKind::TaskFailed
                                                         : EventKind::TaskRemoved;
  emit(kind, task.id, 0, task.def->name, {}, task.error);
  schedule_selection();
}

void PoolImpl::erase_action(Id id, EventKind why, const std::string& detail) {
  auto it = index_.find(id);
  if (it == index_.end()) return;
  const std::size_t pos = it->second;
  std::unique_ptr<PoolAction> a = std::move(actions_[pos]);
  if (pos + 1 != actions_.size()) {
    actions_[pos] = std::move(actions_.back());
    hot_[pos] = hot_.back();
    index_[actions_[pos]->id] = pos;
  }
  actions_.pop_back();
  hot_.pop_back();
  index_.erase(id);
  TaskState& task = *a->task;
  // A monitored placeholder or a mutual original takes its remote Action with it (thesis §5.6.1).
  if (why != EventKind::Completed && a->remote_id && remote_ &&
      (a->remote == proto::RemoteKind::Monitored || a->remote == proto::RemoteKind::Mutual)) {
    remote_->remove(a->remote_pool, a->remote_id);
  }
  if (why != EventKind::Completed && task.origin && task.origin->kind != proto::RemoteKind::Unmonitored && remote_ &&
      why == EventKind::Removed) {
    remote_->notify({RemoteNotice::Kind::Removed, config_.name, task.origin->pool, task.origin->action, id, {}});
  }
  emit(why, task.id, id, a->def->name, detail);
  --task.live;
  if (a->set_gen >= 0 && a->set_gen == task.set_gen) --task.set_pending;
  after_action_gone(task);
  schedule_selection();
}

// ---- control (SPEC §1.6) ----------------------------------------------------------------------

Result<Id> PoolImpl::add_action(proto::Action action, std::optional<double> priority, proto::ValueMap parameters) {
  auto def = std::make_shared<proto::Task>();
  def->name = action.name;
  def->priority = priority.value_or(action.priority.value_or(0.0));
  def->description = "placeholder Task for a single Action";
  TaskStart start;
  start.parameters = std::move(parameters);
  auto t = create_task(def, start, true);
  TaskState* task = find_task(t.value());
  auto r = insert_action(*task, std::make_shared<const proto::Action>(std::move(action)), nullptr, -1, std::nullopt);
  return r;
}

Result<Id> PoolImpl::add_action_to_task(Id task_id, proto::Action action, std::optional<double> priority) {
  TaskState* task = find_task(task_id);
  if (!task || task->finished()) return no_such("Task", task_id, config_.name);
  if (task->status == TaskStatus::Idle) task->status = TaskStatus::Active;
  return insert_action(*task, std::make_shared<const proto::Action>(std::move(action)), nullptr, -1, priority);
}

Result<Id> PoolImpl::add_placeholder(Id task_id, std::string name) {
  TaskState* task = find_task(task_id);
  if (!task || task->finished()) return no_such("Task", task_id, config_.name);
  proto::Action a;
  a.name = std::move(name);
  return insert_action(*task, std::make_shared<const proto::Action>(std::move(a)), nullptr, -1, std::nullopt);
}

Status PoolImpl::remove_task(Id id) {
  TaskState* task = find_task(id);
  if (!task || task->finished()) return no_such("Task", id, config_.name);
  finish_task(*task, TaskStatus::Removed);
  return {};
}

Status PoolImpl::remove_action(Id id) {
  PoolAction* a = find(id);
  if (!a) return no_such("Action", id, config_.name);
  if (exec_ && exec_->action == id) {
    interrupt_running("removed", true);
  } else {
    erase_action(id, EventKind::Removed, "removed");
  }
  schedule_selection();
  return {};
}

Status PoolImpl::restart_action(Id id) {
  PoolAction* a = find(id);
  if (!a) return no_such("Action", id, config_.name);
  if (exec_ && exec_->action == id) interrupt_running("restarted", false);
  schedule_selection();
  return {};
}

Status PoolImpl::pause_task(Id id) {
  TaskState* task = find_task(id);
  if (!task || task->finished()) return no_such("Task", id, config_.name);
  if (task->paused) return {};
  task->paused = true;
  emit(EventKind::TaskPaused, id, 0, task->def->name, {}, task->error);
  if (exec_) {
    if (auto* r = find(exec_->action); r && r->task == task) interrupt_running("task paused", false);
  }
  schedule_selection();
  return {};
}

Status PoolImpl::resume_task(Id id) {
  TaskState* task = find_task(id);
  if (!task || task->finished()) return no_such("Task", id, config_.name);
  if (!task->paused) return {};
  task->paused = false;
  task->error.reset();
  emit(EventKind::TaskResumed, id, 0, task->def->name);
  schedule_selection();
  return {};
}

Status PoolImpl::set_priority(Id id, double priority) {
  TaskState* task = find_task(id);
  if (!task || task->finished()) return no_such("Task", id, config_.name);
  task->base_priority = priority;
  emit(EventKind::PriorityChanged, id, 0, task->def->name, number(task->priority(config_.focus_bonus)));
  schedule_selection();
  return {};
}

void PoolImpl::pause() {
  if (paused_) return;
  paused_ = true;
  if (exec_) {
    exec_->paused_at = loop_.now();
    if (exec_->stage == Stage::Reserving && exec_->reservation) exec_->reservation->pause();
    if (exec_->stage == Stage::Plan && exec_->run) exec_->run->pause();
  }
  emit(EventKind::PoolPaused, 0, 0, config_.name);
}

void PoolImpl::resume() {
  if (!paused_) return;
  paused_ = false;
  emit(EventKind::PoolResumed, 0, 0, config_.name);
  if (exec_) {
    if (exec_->paused_at >= 0) {
      const double d = loop_.now() - exec_->paused_at;
      exec_->paused_total += d;
      exec_->stage_paused_total += d;
      exec_->paused_at = -1;
    }
    if (exec_->stage == Stage::Reserving && exec_->reservation) exec_->reservation->resume();
    if (exec_->stage == Stage::Plan && exec_->run) exec_->run->resume();
    if (exec_->plan_deferred) {
      exec_->plan_deferred = false;
      begin_plan();
    }
  }
  schedule_selection();
}

void PoolImpl::set_policy(SelectionPolicy policy) {
  config_.policy = policy;
  emit(EventKind::PolicyChanged, 0, 0, config_.name, std::string(to_string(policy)));
  schedule_selection();
}

// ---- selection (thesis eq. 5.1, SPEC §1.2) ----------------------------------------------------

void PoolImpl::schedule_selection() {
  if (selection_scheduled_) return;
  selection_scheduled_ = true;
  std::weak_ptr<bool> alive = alive_;
  selection_timer_ = loop_.post([this, alive] {
    if (auto a = alive.lock(); !a || !*a) return;
    selection_scheduled_ = false;
    select();
  });
}

void PoolImpl::select_now() {
  if (selection_scheduled_) {
    loop_.cancel(selection_timer_);
    selection_scheduled_ = false;
  }
  select();
}

void PoolImpl::select() {
  if (paused_) return;  // resume() selects again
  // Stages that must finish first; the pool selects again when they do.
  if (exec_ && (exec_->stage == Stage::ElFinal || exec_->stage == Stage::Sending || exec_->abort_requested ||
                exec_->plan_deferred))
    return;
  const double now = loop_.now();
  const Id running_id = exec_ ? exec_->action : 0;
  cand_.clear();
  cand_targets_.clear();
  est_slot_.clear();
  // One pass over the contiguous hot rows; PoolAction itself is not touched while selecting.
  ++selection_count_;
  for (std::size_t i = 0; i < hot_.size(); ++i) {
    const Hot& h = hot_[i];
    const bool running = h.id == running_id;
    if (!running && h.status != ActionStatus::Waiting) continue;
    if (h.task->paused) continue;
    cand_.push_back(static_cast<std::uint32_t>(i));
    // The running Action needs no more context switch once reserved.
    if (h.no_estimate || (running && exec_->stage != Stage::Reserving)) {
      est_slot_.push_back(kNoSlot);
    } else {
      est_slot_.push_back(static_cast<std::uint32_t>(cand_targets_.size()));
      cand_targets_.push_back(h.target);
    }
  }
  if (cand_.empty()) return;
  estimates_.assign(cand_targets_.size(), hal::Estimate{});
  if (!cand_targets_.empty()) resource_.estimate_batch(resource_.state(), cand_targets_, estimates_);

  const double tave = t_ave();
  // Wind-down of the running Action: its remaining expected time (thesis §5.2 future work);
  // the static per-pool value when it has no expected time at all.
  double t_w = 0, v_w = 0;
  if (exec_) {
    const double expected = exec_->expected_tr + exec_->t_p;
    if (expected > 0) {
      double paused = exec_->paused_total;
      if (exec_->paused_at >= 0) paused += now - exec_->paused_at;
      t_w = std::max(0.0, expected - (now - exec_->started_at - paused));
      v_w = exec_->v_p + (exec_->stage == Stage::Reserving ? exec_->expected_vr : 0.0);
    } else {
      t_w = config_.static_wind_down;
      v_w = config_.static_wind_down_var;
    }
  }
  terms_.resize(cand_.size());
  const bool exploratory = config_.policy == SelectionPolicy::Exploratory;
  constexpr std::size_t kNoBest = std::numeric_limits<std::size_t>::max();
  std::size_t best = kNoBest;
  for (std::size_t k = 0; k < cand_.size(); ++k) {
    Hot& a = hot_[cand_[k]];
    CandidateTerms& T = terms_[k];
    T.action = a.id;
    T.task = a.task->id;
    T.running = a.id == running_id;
    T.p = effective_priority(a, now);
    T.t_p = a.stats->plan.mean;
    T.v_p = a.stats->plan.var;
    T.reachable = true;
    if (est_slot_[k] == kNoSlot) {
      T.t_r = T.v_r = 0;
    } else {
      const hal::Estimate& e = estimates_[est_slot_[k]];
      T.t_r = e.time;
      T.v_r = e.variance;
      T.reachable = e.reachable;
    }
    T.t_ave = tave;
    if (T.running) {
      T.t_w = T.v_w = 0;
      T.t = T.t_p + T.t_r + std::sqrt(T.v_p + T.v_r);                          // thesis eq. 5.1
    } else {
      T.t_w = t_w;
      T.v_w = v_w;
      T.t = T.t_p + T.t_r + T.t_w + std::sqrt(T.v_p + T.v_r + T.v_w);          // thesis eq. 5.1
    }
    T.lambda = T.p + std::exp(-T.t / tave);                                   // thesis eq. 5.1
    T.score = exploratory ? T.lambda - config_.exploration_weight * std::log1p(static_cast<double>(a.stats->selected))
                          : T.lambda;
    a.terms_selection = selection_count_;
    a.terms_index = static_cast<std::uint32_t>(k);
    if (!T.reachable) continue;
    if (best == kNoBest) {
      best = k;
      continue;
    }
    const CandidateTerms& B = terms_[best];
    if (T.score > B.score) {
      best = k;
    } else if (T.score == B.score) {
      const Hot& b = hot_[cand_[best]];
      if (a.added_at < b.added_at || (a.added_at == b.added_at && a.id < b.id)) best = k;
    }
  }
  if (best == kNoBest) return;  // nothing reachable
  if (config_.policy == SelectionPolicy::Roulette) {
    double sum = 0;
    for (const auto& T : terms_)
      if (T.reachable) sum += std::max(0.0, T.score);
    if (sum > 0) {
      double r = std::uniform_real_distribution<double>(0.0, sum)(rng_);
      for (std::size_t k = 0; k < terms_.size(); ++k) {
        if (!terms_[k].reachable) continue;
        const double w = std::max(0.0, terms_[k].score);
        if (w <= 0) continue;
        best = k;
        if (r < w) break;
        r -= w;
      }
    }
  }
  const Id chosen = terms_[best].action;
  if (!observers_.empty()) {
    PoolEvent e;
    e.kind = EventKind::Selected;
    e.time = now;
    e.pool = config_.name;
    e.task = terms_[best].task;
    e.action = chosen;
    e.name = actions_[cand_[best]]->def->name;
    e.candidates = std::span<const CandidateTerms>(terms_.data(), terms_.size());
    e.chosen = &terms_[best];
    for (auto* o : observers_) o->on_event(e);
  }
  if (chosen == running_id) return;
  if (exec_ && !interrupt_running("preempted by Action " + std::to_string(chosen), false)) return;
  if (PoolAction* a = find(chosen); a && a->status == ActionStatus::Waiting && !paused_) start(*a);
}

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
      if (TaskState* t = find_task(task)) t->els.push_back(cmd.el);
      el_defs_.emplace_back(std::make_pair(task, cmd.el), *cmd.def);
    } else {
      cmd.kind = ElCommand::Kind::Stop;
      if (TaskState* t = find_task(task)) t->els.erase(std::remove(t->els.begin(), t->els.end(), cmd.el), t->els.end());
    }
    emit(cmd.kind == ElCommand::Kind::Start ? EventKind::ElStarted : EventKind::ElStopped, task, action,
         cmd.def ? cmd.def->exe_filename : r.filename, "EL " + std::to_string(cmd.el));
    els_->apply(cmd, [](const Status&) {});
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

// ---- queries --------------------------------------------------------------------------------

std::optional<TaskInfo> PoolImpl::task(Id id) const {
  auto it = tasks_.find(id);
  if (it == tasks_.end()) return std::nullopt;
  const TaskState& t = *it->second;
  TaskInfo info;
  info.id = t.id;
  info.name = t.def->name;
  info.status = t.paused && !t.finished() ? TaskStatus::Paused : t.status;
  info.priority = t.priority(config_.focus_bonus);
  info.focused = t.focused;
  info.set = static_cast<int>(t.next_set) - 1;
  info.cycles = t.cycles;
  for (const auto& a : actions_)
    if (a->task == &t) info.actions.push_back(a->id);
  std::sort(info.actions.begin(), info.actions.end());
  info.els = t.els;
  info.error = t.error;
  info.placeholder = t.placeholder;
  return info;
}

std::vector<TaskInfo> PoolImpl::tasks() const {
  std::vector<TaskInfo> out;
  for (const auto& [id, t] : tasks_) out.push_back(*task(id));
  return out;
}

std::optional<ActionInfo> PoolImpl::action(Id id) const {
  const PoolAction* a = find(id);
  if (!a) return std::nullopt;
  ActionInfo info;
  info.id = a->id;
  info.task = a->task->id;
  info.name = a->def->name;
  info.status = a->status;
  info.priority = effective_priority(*a, loop_.now());
  if (const Hot& h = hot_[index_.at(id)]; h.terms_selection == selection_count_ && h.terms_index < terms_.size())
    info.last_terms = terms_[h.terms_index];
  info.failures = a->failures;
  info.remote_pool = a->remote_pool;
  info.remote = a->remote;
  return info;
}

std::vector<ActionInfo> PoolImpl::actions() const {
  std::vector<Id> ids;
  for (const auto& a : actions_) ids.push_back(a->id);
  std::sort(ids.begin(), ids.end());
  std::vector<ActionInfo> out;
  for (Id id : ids) out.push_back(*action(id));
  return out;
}

std::optional<ActionInfo> PoolImpl::running() const {
  if (!exec_) return std::nullopt;
  return action(exec_->action);
}

}  // namespace actionpool::engine::detail

// ---- the public facade: every call goes to the private implementation ------------------------

namespace actionpool::engine {

ActionPool::ActionPool(PoolConfig config, hal::EventLoop& loop, hal::Resource& resource, PlanRunner& runner,
                       StatsStore& stats, ElPort* els, RemotePort* remote)
    : impl_(std::make_unique<detail::PoolImpl>(std::move(config), loop, resource, runner, stats, els, remote)) {}
ActionPool::~ActionPool() = default;

const std::string& ActionPool::name() const { return impl_->name(); }
hal::EventLoop& ActionPool::loop() { return impl_->loop(); }
void ActionPool::add_observer(PoolObserver* observer) { impl_->add_observer(observer); }
void ActionPool::remove_observer(PoolObserver* observer) { impl_->remove_observer(observer); }

proto::Result<Id> ActionPool::add_task(proto::Task task, const TaskStart& start) { return impl_->add_task(std::move(task), start); }
proto::Result<Id> ActionPool::add_task_file(const std::string& name, const TaskStart& start) {
  return impl_->add_task_file(name, start);
}
proto::Result<Id> ActionPool::add_action(proto::Action action, std::optional<double> priority, proto::ValueMap parameters) {
  return impl_->add_action(std::move(action), priority, std::move(parameters));
}
proto::Result<Id> ActionPool::add_action_to_task(Id task, proto::Action action, std::optional<double> priority) {
  return impl_->add_action_to_task(task, std::move(action), priority);
}
proto::Result<Id> ActionPool::add_placeholder(Id task, std::string name) { return impl_->add_placeholder(task, std::move(name)); }
proto::Status ActionPool::remove_task(Id task) { return impl_->remove_task(task); }
proto::Status ActionPool::remove_action(Id action) { return impl_->remove_action(action); }
proto::Status ActionPool::restart_action(Id action) { return impl_->restart_action(action); }
proto::Status ActionPool::pause_task(Id task) { return impl_->pause_task(task); }
proto::Status ActionPool::resume_task(Id task) { return impl_->resume_task(task); }
proto::Status ActionPool::set_priority(Id task, double priority) { return impl_->set_priority(task, priority); }
void ActionPool::pause() { impl_->pause(); }
void ActionPool::resume() { impl_->resume(); }
bool ActionPool::paused() const { return impl_->paused(); }
void ActionPool::set_policy(SelectionPolicy policy) { impl_->set_policy(policy); }
SelectionPolicy ActionPool::policy() const { return impl_->policy(); }

proto::Status ActionPool::apply_response(const proto::Response& response, const ElContext& from) {
  return impl_->apply_response(response, from);
}
void ActionPool::report_el_error(const ElContext& from, proto::Error error) { impl_->report_el_error(from, std::move(error)); }

proto::Result<Id> ActionPool::accept_remote(const RemoteRequest& request) { return impl_->accept_remote(request); }
void ActionPool::remote_remove(Id action) { impl_->remote_remove(action); }
void ActionPool::remote_notice(const RemoteNotice& notice) { impl_->remote_notice(notice); }

std::vector<TaskInfo> ActionPool::tasks() const { return impl_->tasks(); }
std::optional<TaskInfo> ActionPool::task(Id id) const { return impl_->task(id); }
std::vector<ActionInfo> ActionPool::actions() const { return impl_->actions(); }
std::optional<ActionInfo> ActionPool::action(Id id) const { return impl_->action(id); }
std::optional<ActionInfo> ActionPool::running() const { return impl_->running(); }
const std::vector<ErrorRecord>& ActionPool::errors() const { return impl_->errors(); }
std::optional<RunningStat> ActionPool::plan_stats(const std::string& action_key) const { return impl_->plan_stats(action_key); }
double ActionPool::t_ave() const { return impl_->t_ave(); }
std::size_t ActionPool::size() const { return impl_->size(); }
void ActionPool::select_now() { impl_->select_now(); }
std::string ActionPool::definition_key(const proto::Action& action) { return detail::PoolImpl::definition_key(action); }
bool ActionPool::is_me(const std::string& pool) const { return impl_->is_me(pool); }

}  // namespace actionpool::engine
