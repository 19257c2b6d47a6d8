#include "pool_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "actionpool/proto/xml.hpp"

namespace actionpool::engine::detail {

using proto::ErrorCode;
using proto::make_error;
using proto::Result;
using proto::Status;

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
  // A configuration with bad numbers is reported and its bad fields replaced by the defaults
  // (issue 12, point 10); check() lets a caller refuse it first.
  if (auto bad = config_problems(config_, true); !bad.empty())
    errors_.push_back({loop_.now(), 0, 0,
                       proto::make_error(ErrorCode::InvalidArgument, "pool '" + config_.name + "': bad configuration (" + bad +
                                                                         "); the defaults are used for them",
                                         "pool " + config_.name)});
  if (auto s = stats_.reservation_time(config_.name)) {
    reservation_stat_ = *s;
  } else {
    reservation_stat_.mean = config_.t_ave_initial;
  }
}

PoolImpl::~PoolImpl() {
  *alive_ = false;
  if (selection_scheduled_) loop_.cancel(selection_timer_);
  if (recheck_scheduled_) loop_.cancel(recheck_timer_);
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

// ---- bad numbers (issue 12, point 10) --------------------------------------------------------

namespace {
bool finite(double v) { return std::isfinite(v); }
std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

// The fields of `c` that are not usable, as "name = value (why)", joined; with fix, each is reset
// to its default.
std::string PoolImpl::config_problems(PoolConfig& c, bool fix) {
  const PoolConfig d;
  std::string out;
  auto bad = [&](const char* name, double& field, double def, bool ok, const char* rule) {
    if (ok) return;
    if (!out.empty()) out += "; ";
    out += std::string(name) + " = " + text(field) + " (" + rule + ")";
    if (fix) field = def;
  };
  bad("t_ave_min", c.t_ave_min, d.t_ave_min, finite(c.t_ave_min) && c.t_ave_min > 0, "must be a finite number > 0");
  bad("t_ave_initial", c.t_ave_initial, d.t_ave_initial, finite(c.t_ave_initial) && c.t_ave_initial >= 0,
      "must be a finite number >= 0");
  bad("reservation_lambda", c.reservation_lambda, d.reservation_lambda,
      finite(c.reservation_lambda) && c.reservation_lambda > 0 && c.reservation_lambda <= 1, "must be in (0, 1]");
  bad("focus_bonus", c.focus_bonus, d.focus_bonus, finite(c.focus_bonus), "must be finite");
  bad("aging_rate", c.aging_rate, d.aging_rate, finite(c.aging_rate) && c.aging_rate >= 0, "must be a finite number >= 0");
  bad("exploration_weight", c.exploration_weight, d.exploration_weight, finite(c.exploration_weight), "must be finite");
  bad("static_wind_down", c.static_wind_down, d.static_wind_down, finite(c.static_wind_down) && c.static_wind_down >= 0,
      "must be a finite number >= 0");
  bad("static_wind_down_var", c.static_wind_down_var, d.static_wind_down_var,
      finite(c.static_wind_down_var) && c.static_wind_down_var >= 0, "must be a finite number >= 0");
  bad("recheck_interval", c.recheck_interval, d.recheck_interval, finite(c.recheck_interval) && c.recheck_interval > 0,
      "must be a finite number > 0");
  bad("zero_time_yield", c.zero_time_yield, d.zero_time_yield, finite(c.zero_time_yield) && c.zero_time_yield > 0,
      "must be a finite number > 0");
  double budget = c.zero_time_budget, retries = c.retry_limit;
  bad("zero_time_budget", budget, d.zero_time_budget, c.zero_time_budget > 0, "must be > 0");
  bad("retry_limit", retries, d.retry_limit, c.retry_limit >= 0, "must be >= 0");
  c.zero_time_budget = static_cast<int>(budget);
  c.retry_limit = static_cast<int>(retries);
  return out;
}

Status PoolImpl::check(const PoolConfig& config) {
  PoolConfig c = config;
  if (auto bad = config_problems(c, false); !bad.empty())
    return make_error(ErrorCode::InvalidArgument, "pool '" + config.name + "': bad configuration: " + bad, "pool " + config.name);
  return {};
}

Status PoolImpl::check_priority(double p, const std::string& what) {
  if (finite(p)) return {};
  return make_error(ErrorCode::InvalidArgument, what + ": priority " + text(p) + " is not a finite number");
}

// What an Action definition must hold before it enters a pool: a finite, non-negative time prior
// and variance, a learning weight in (0, 1], a finite location and tolerances, a finite priority.
Status PoolImpl::check_action(const proto::Action& def) {
  const std::string where = def.source_file.empty() ? "Action '" + def.name + "'" : def.source_file;
  auto refuse = [&](std::string msg) -> Status {
    return make_error(ErrorCode::InvalidArgument, "Action '" + def.name + "': " + std::move(msg), where);
  };
  if (!finite(def.time_mean) || def.time_mean < 0)
    return refuse("time mean " + text(def.time_mean) + " must be a finite number >= 0");
  if (!finite(def.time_var) || def.time_var < 0)
    return refuse("time variance " + text(def.time_var) + " must be a finite number >= 0");
  if (!finite(def.lambda) || def.lambda <= 0 || def.lambda > 1)
    return refuse("learning weight lambda " + text(def.lambda) + " must be in (0, 1]");
  for (double v : def.location)
    if (!finite(v)) return refuse("location coordinate " + text(v) + " is not a finite number");
  for (double v : def.sigma)
    if (!finite(v) || v < 0) return refuse("location tolerance (sigma) " + text(v) + " must be a finite number >= 0");
  if (def.priority && !finite(*def.priority)) return refuse("priority " + text(*def.priority) + " is not a finite number");
  return {};
}

Status PoolImpl::check_task(const proto::Task& task, const TaskStart& start) const {
  if (auto s = check_priority(task.priority, "Task '" + task.name + "'"); !s.ok()) return s;
  if (start.priority)
    if (auto s = check_priority(*start.priority, "start of Task '" + task.name + "'"); !s.ok()) return s;
  for (const auto& e : task.entries) {
    if (!e.action) continue;
    if (auto s = check_action(*e.action); !s.ok()) {
      proto::Error err = s.error();
      err.message = "Task '" + task.name + "', entry '" + e.filename + "' (line " + std::to_string(e.line) + "): " + err.message;
      return err;
    }
  }
  return {};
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
  if (auto s = check_task(task, start); !s.ok()) return s.error();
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
  h.direct = sent_directly(*a);
  if (h.direct) ++direct_count_;
  hot_.push_back(h);
  actions_.push_back(std::move(a));
  ++task.live;
  emit(EventKind::ActionAdded, task.id, id, def->name);
  schedule_selection();
  return id;
}

void PoolImpl::add_next_sets(TaskState& task) {
  // An added placeholder holds the Task at its next wall (thesis §5.2 "on hold", SPEC §1.4).
  while (!task.finished() && task.set_pending == 0 && task.holding == 0) {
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
  if (status == TaskStatus::Failed) {
    Id remote_id = 0;
    for (const auto& a : actions_)
      if (a->task == &task) remote_id = a->id;
    notify_origin(task, RemoteNotice::Kind::Failed, remote_id, task.error);  // no Removed notice after it
  }
  // Its running Action first (by its abort stage), then the rest of its Actions and its ELs.
  if (exec_) {
    if (auto* r = find(exec_->action); r && r->task == &task) interrupt_running("task " + std::string(to_string(status)), true);
  }
  std::vector<Id> ids;
  for (const auto& a : actions_)
    if (a->task == &task && !is_running(a->id)) ids.push_back(a->id);
  for (Id id : ids) erase_action(id, EventKind::Removed, "task " + std::string(to_string(status)));
  stop_task_els(task);
  const EventKind kind = status == TaskStatus::Completed ? EventKind::TaskCompleted
                         : status == TaskStatus::Failed  ? EventKind::TaskFailed
                                                         : EventKind::TaskRemoved;
  emit(kind, task.id, 0, task.def->name, {}, task.error);
  forget_finished(task.id);
  schedule_selection();
}

// Finished Tasks are kept for queries, the newest finished_tasks_kept of them (at least the one
// that just finished); history belongs to the execution log (issue 12, point 12). A Task whose
// last Action is still finishing its stage is kept until a later round.
void PoolImpl::forget_finished(Id id) {
  const std::size_t keep = std::max<std::size_t>(config_.finished_tasks_kept, 1);
  for (auto it = finished_.begin(); it != finished_.end() && finished_.size() >= keep;) {
    auto t = tasks_.find(*it);
    if (t == tasks_.end() || t->second->live == 0) {
      if (t != tasks_.end()) tasks_.erase(t);
      it = finished_.erase(it);
    } else {
      ++it;
    }
  }
  finished_.push_back(id);
}

bool PoolImpl::is_running(Id action) const { return exec_ && exec_->action == action; }

void PoolImpl::remove(Id id, const std::string& why) {
  if (is_running(id)) {
    interrupt_running(why, true);  // by its abort stage; it may finish that stage first
  } else {
    erase_action(id, EventKind::Removed, why);
  }
}

void PoolImpl::erase_action(Id id, EventKind why, const std::string& detail) {
  auto it = index_.find(id);
  if (it == index_.end()) return;
  // Never leave an execution without its Action (issue 12, point 1): callers go through remove(),
  // which uses the abort stages; this is the last guard.
  if (is_running(id) && why != EventKind::Completed) undo_running(detail.empty() ? "removed" : detail);
  clear_unreachable(id);
  it = index_.find(id);
  const std::size_t pos = it->second;
  if (hot_[pos].direct) --direct_count_;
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
  if (why == EventKind::Removed) notify_origin(task, RemoteNotice::Kind::Removed, id);
  emit(why, task.id, id, a->def->name, detail);
  --task.live;
  if (a->set_gen >= 0 && a->set_gen == task.set_gen) --task.set_pending;
  if (a->holds) --task.holding;
  after_action_gone(task);
  schedule_selection();
}

// ---- control (SPEC §1.6) ----------------------------------------------------------------------

Result<Id> PoolImpl::add_action(proto::Action action, std::optional<double> priority, proto::ValueMap parameters) {
  if (priority)
    if (auto s = check_priority(*priority, "Action '" + action.name + "'"); !s.ok()) return s.error();
  if (auto s = check_action(action); !s.ok()) return s.error();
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
  if (priority)
    if (auto s = check_priority(*priority, "Action '" + action.name + "'"); !s.ok()) return s.error();
  if (auto s = check_action(action); !s.ok()) return s.error();
  if (task->status == TaskStatus::Idle) task->status = TaskStatus::Active;
  return insert_action(*task, std::make_shared<const proto::Action>(std::move(action)), nullptr, -1, priority);
}

Result<Id> PoolImpl::add_placeholder(Id task_id, std::string name) {
  TaskState* task = find_task(task_id);
  if (!task || task->finished()) return no_such("Task", task_id, config_.name);
  proto::Action a;
  a.name = std::move(name);
  auto r = insert_action(*task, std::make_shared<const proto::Action>(std::move(a)), nullptr, -1, std::nullopt);
  if (r.ok()) {  // it holds the Task at its next wall until it is removed (issue 12, point 3)
    find(r.value())->holds = true;
    ++task->holding;
  }
  return r;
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
  remove(id, "removed");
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
  // Its monitored Actions in other pools are aborted there too, to run again on resume (issue 12,
  // point 4); a mutual one is the running Action above, and ending it takes its remote one back.
  std::vector<Id> remote;
  for (const auto& a : actions_)
    if (a->task == task && a->remote == proto::RemoteKind::Monitored && a->status == ActionStatus::RemotePending)
      remote.push_back(a->id);
  for (Id r : remote)
    if (PoolAction* a = find(r)) take_back(*a, "task paused");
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
  if (auto s = check_priority(priority, "Task '" + task->def->name + "'"); !s.ok()) return s;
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
  info.els = el_book_.of(t.id);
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
proto::Status ActionPool::check(const PoolConfig& config) { return detail::PoolImpl::check(config); }
bool ActionPool::is_me(const std::string& pool) const { return impl_->is_me(pool); }

}  // namespace actionpool::engine
