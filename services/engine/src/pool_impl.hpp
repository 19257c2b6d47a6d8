#pragma once
// The private implementation of ActionPool (action_pool.hpp shows only the public contract). One
// PoolImpl per pool; ActionPool forwards every call to it. The code is split by job:
//   action_pool.cpp   construction, the facade, Tasks and the tPlan, control, queries
//   pool_selection.cpp  selection (eq. 5.1)
//   pool_execution.cpp  running one Action: reservation → ELstart → aPlan → ELfinal, end(), errors
//   el_book.cpp       which ELs are running, per Task; the ELstart/ELfinal interactions
//   pool_remote.cpp   remote Actions, outbound and inbound (SPEC §1.4)
//   el_response.cpp   EL responses (SPEC §1.5)
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <string_view>
#include <vector>

#include "actionpool/engine/action_pool.hpp"
#include "el_book.hpp"

namespace actionpool::engine::detail {

class PoolImpl {
 public:  // private to the engine: only ActionPool and the src/ files see it
  PoolImpl(PoolConfig config, hal::EventLoop& loop, hal::Resource& resource, PlanRunner& runner,
             StatsStore& stats, ElPort* els = nullptr, RemotePort* remote = nullptr);
  ~PoolImpl();
  PoolImpl(const PoolImpl&) = delete;
  PoolImpl& operator=(const PoolImpl&) = delete;

  const std::string& name() const { return config_.name; }
  hal::EventLoop& loop() { return loop_; }
  void add_observer(PoolObserver* observer);
  void remove_observer(PoolObserver* observer);

  // ---- control (SPEC §1.6) ----
  // The Task's entries must be resolved (TaskEntry::action set), as proto::resolve does.
  proto::Result<Id> add_task(proto::Task task, const TaskStart& start = {});
  // Load <name> (".xml" optional) from the library's task folders, resolve it and add it.
  proto::Result<Id> add_task_file(const std::string& name, const TaskStart& start = {});
  // A single Action: a one-Action placeholder Task is created for it (thesis §5.7.1).
  proto::Result<Id> add_action(proto::Action action, std::optional<double> priority = {},
                        proto::ValueMap parameters = {});
  // An Action added to an existing Task outside its tPlan (an EL's addAction).
  proto::Result<Id> add_action_to_task(Id task, proto::Action action, std::optional<double> priority = {});
  // A placeholder Action in a Task: never selected; holds the Task until removed.
  proto::Result<Id> add_placeholder(Id task, std::string name);
  proto::Status remove_task(Id task);
  proto::Status remove_action(Id action);
  proto::Status restart_action(Id action);   // undo it (if running) and put it back, unchanged
  proto::Status pause_task(Id task);
  proto::Status resume_task(Id task);        // also clears a recoverable error
  proto::Status set_priority(Id task, double priority);
  void pause();                       // the running aPlan / reservation is paused, not aborted
  void resume();
  bool paused() const { return paused_; }
  void set_policy(SelectionPolicy policy);
  SelectionPolicy policy() const { return config_.policy; }

  // ---- Event Listeners ----
  // Apply one command of a triggered EL's response (addAction, removeAction, restartAction,
  // addTask, removeTask, pauseTask, resumeTask, addEL, removeEL, setPriority).
  proto::Status apply_response(const proto::Response& response, const ElContext& from);
  // An error an EL reports: recoverable pauses the EL's Task, fatal fails it.
  void report_el_error(const ElContext& from, proto::Error error);

  // ---- remote Actions, inbound (called by a RemotePort implementation on this pool's loop) ----
  proto::Result<Id> accept_remote(const RemoteRequest& request);
  void remote_remove(Id action);
  void remote_notice(const RemoteNotice& notice);

  // ---- queries (for the REST layer) ----
  std::vector<TaskInfo> tasks() const;
  std::optional<TaskInfo> task(Id id) const;
  std::vector<ActionInfo> actions() const;
  std::optional<ActionInfo> action(Id id) const;
  std::optional<ActionInfo> running() const;
  const std::vector<ErrorRecord>& errors() const { return errors_; }
  // Learned statistics (SPEC §1.7); key = Action definition key (its file name, else its name).
  std::optional<RunningStat> plan_stats(const std::string& action_key) const;
  double t_ave() const;
  std::size_t size() const { return actions_.size(); }

  // Run one selection now (normally scheduled on the loop after each change). For benchmarks.
  void select_now();
  static std::string definition_key(const proto::Action& action);
  static proto::Status check(const PoolConfig& config);
  bool is_me(const std::string& pool) const;  // its name or one of its aliases

  // ---- internals ----
  struct DefStats {
    RunningStat plan;
    double lambda = 0.1;
    std::int64_t selected = 0;  // exploratory policy
  };
  struct TaskState;
  struct PoolAction;
  // What selection reads of each Action, in one contiguous array parallel to actions_.
  struct Hot {
    Id id = 0;
    TaskState* task = nullptr;
    DefStats* stats = nullptr;
    const hal::Target* target = nullptr;
    double added_at = 0;
    std::optional<double> own_priority;
    ActionStatus status = ActionStatus::Waiting;
    bool no_estimate = false;
    bool direct = false;                 // sent when its set opens, never a candidate
    bool unreachable_noted = false;      // its "waits for object" error is in errors_
    std::uint32_t terms_index = 0;       // its row in terms_ ...
    std::uint64_t terms_selection = 0;   // ... if it was a candidate of selection number this
  };
  struct Execution;
  enum class Stage { Reserving, ElStart, Plan, ElFinal };

  // tasks and tPlan (action_pool.cpp)
  proto::Result<Id> create_task(std::shared_ptr<proto::Task> def, const TaskStart& start, bool placeholder);
  void add_next_sets(TaskState& task);
  void after_action_gone(TaskState& task);
  void finish_task(TaskState& task, TaskStatus status, std::optional<proto::Error> error = {});
  void forget_finished(Id task);  // keep the last finished_tasks_kept finished Tasks
  proto::Result<Id> insert_action(TaskState& task, std::shared_ptr<const proto::Action> def,
                           const proto::TaskEntry* entry, int set_gen, std::optional<double> priority);
  // Takes an Action out of the pool. Never the running one: remove() goes through its abort stage.
  void erase_action(Id action, EventKind why, const std::string& detail = {});
  // Removes an Action now, the running one by its abort stage (it may finish its stage first).
  void remove(Id action, const std::string& why);
  PoolAction* find(Id action);
  const PoolAction* find(Id action) const;
  TaskState* find_task(Id task);
  bool is_running(Id action) const;
  double effective_priority(const PoolAction& a, double now) const;
  double effective_priority(const Hot& h, double now) const;
  void set_status(PoolAction& a, ActionStatus status);
  DefStats& def_stats(const proto::Action& def);
  // Bad numbers (issue 12, point 10): refused before anything changes.
  static std::string config_problems(PoolConfig& config, bool fix);
  static proto::Status check_priority(double p, const std::string& what);
  static proto::Status check_action(const proto::Action& def);
  proto::Status check_task(const proto::Task& task, const TaskStart& start) const;

  // selection (pool_selection.cpp)
  void schedule_selection();
  void select();
  // The wind-down terms of eq. 5.1 (see ACTION_POOL.md): the running Action's t_p becomes its
  // remaining expected time; every other candidate pays the running Action's full expected time.
  void wind_down(double now, double& running_t_p_left, double& t_w, double& v_w) const;
  void note_unreachable(const Hot& h, bool reachable);
  void clear_unreachable(Id action);

  // execution (pool_execution.cpp)
  void start(PoolAction& a);
  void enter_stage(PoolAction& a, Stage stage, ActionStatus status);
  void begin_el_start();
  void begin_plan();
  void plan_done(PlanResult result);
  void begin_el_final();
  void complete_running();
  void finish_completed(Id action);
  // Interrupt the running Action by its abort stage; true if it is gone now, false if the stage
  // finishes first (then the pool continues by itself).
  bool interrupt_running(const std::string& why, bool remove_after);
  void undo_running(const std::string& why);
  // The one end of an execution: the reservation is cancelled, the aPlan aborted, a mutual
  // Action's remote one taken back, the generation bumped (late callbacks are ignored) and, unless
  // it completed, its ELstart interactions undone. The Action is Waiting afterwards.
  enum class End { Completed, Undone };
  Id end(End how);
  void handle_error(Id action, proto::Error error);
  void count_zero_time_end();

  // Event Listeners (el_book.cpp): every start and stop goes through the book
  void el_apply(ElCommand c, const std::string& note, ElDone done = {});
  void run_interactions(const std::vector<proto::ElInteraction>& list, const PoolAction& a,
                        std::vector<ElCommand>& applied, std::function<void(proto::Status)> all_done);
  void undo_interactions(const std::vector<ElCommand>& applied);
  void stop_task_els(TaskState& task);

  // remote Actions (pool_remote.cpp)
  static bool sent_directly(const PoolAction& a);  // unmonitored / monitored: sent when their set opens
  void dispatch_sends();
  void send(PoolAction& a, std::function<bool(const PoolAction*)> wanted, bool take_back_unwanted,
            std::function<void(PoolAction&)> accepted);
  void send_direct(PoolAction& a);
  RemoteRequest make_request(const PoolAction& a) const;
  void send_mutual(PoolAction& a);
  void take_back(PoolAction& a, const std::string& why);  // a monitored Action of a paused Task
  void notify_origin(TaskState& task, RemoteNotice::Kind kind, Id action, std::optional<proto::Error> error = {});

  // errors and events
  void record_error(Id task, Id action, proto::Error error);
  void emit(EventKind kind, Id task, Id action, std::string name, std::string detail = {},
            std::optional<proto::Error> error = {});
  std::optional<proto::Action> load_action_file(const std::string& filename, proto::Error& err) const;

  PoolConfig config_;
  hal::EventLoop& loop_;
  hal::Resource& resource_;
  PlanRunner& runner_;
  StatsStore& stats_;
  ElPort* els_;
  RemotePort* remote_;
  std::vector<PoolObserver*> observers_;

  Id next_task_id_ = 1;
  Id next_action_id_ = 1;
  std::map<Id, std::unique_ptr<TaskState>> tasks_;
  // Dense storage so selection walks contiguous memory; index_ maps id → position.
  std::vector<std::unique_ptr<PoolAction>> actions_;
  std::vector<Hot> hot_;
  std::uint64_t selection_count_ = 0;
  std::unordered_map<Id, std::size_t> index_;
  std::map<std::string, std::unique_ptr<DefStats>> def_stats_;
  RunningStat reservation_stat_;
  std::unique_ptr<Execution> exec_;
  std::uint64_t exec_gen_ = 0;
  bool paused_ = false;
  bool selection_scheduled_ = false;
  hal::EventLoop::TimerId selection_timer_ = 0;
  std::mt19937_64 rng_;
  std::vector<ErrorRecord> errors_;
  ElBook el_book_;                    // running ELs by (Task, EL_ID)
  std::size_t direct_count_ = 0;      // Actions with Hot::direct: dispatch_sends skips its pass at 0
  std::deque<Id> finished_;           // finished Tasks still kept, oldest first
  int zero_time_ends_ = 0;            // Action ends in a row without robot time passing
  double last_end_at_ = -1;
  bool recheck_scheduled_ = false;    // a re-selection for unreachable targets is due
  hal::EventLoop::TimerId recheck_timer_ = 0;
  // selection buffers, reused: no per-Action allocation while selecting
  std::vector<std::uint32_t> cand_;       // rows of hot_ that are candidates
  std::vector<const hal::Target*> cand_targets_;
  std::vector<std::uint32_t> est_slot_;   // each candidate's slot in estimates_, or kNoSlot
  std::vector<hal::Estimate> estimates_;
  std::vector<CandidateTerms> terms_;
  std::shared_ptr<bool> alive_;
};

// ---- internal state ----

struct RemoteOrigin {
  std::string pool;
  Id action = 0;
  proto::RemoteKind kind = proto::RemoteKind::Monitored;
};

struct PoolImpl::TaskState {
  Id id = 0;
  std::shared_ptr<proto::Task> def;
  TaskStart start;
  double base_priority = 0;
  bool focused = false;
  TaskStatus status = TaskStatus::Active;  // Active / Idle / Completed / Failed / Removed
  bool paused = false;
  std::optional<proto::Error> error;
  bool placeholder = false;
  std::vector<std::vector<std::size_t>> sets;  // entry indices of each set of the tPlan
  std::size_t next_set = 0;
  int set_gen = 0;       // generation of the current set (grows with replays)
  int set_pending = 0;   // Actions of the current set still in the pool
  int live = 0;          // all Actions of the Task in the pool
  int cycles = 0;
  bool added_this_cycle = false;
  int holding = 0;       // placeholders added to it: it does not pass its next wall (SPEC §1.4)
  std::optional<RemoteOrigin> origin;  // a remote Action received from another pool

  double priority(double focus_bonus) const { return base_priority + (focused ? focus_bonus : 0.0); }
  bool finished() const {
    return status == TaskStatus::Completed || status == TaskStatus::Failed || status == TaskStatus::Removed;
  }
};

struct PoolImpl::PoolAction {
  Id id = 0;
  TaskState* task = nullptr;
  std::shared_ptr<const proto::Action> def;
  proto::ValueMap params;
  hal::Target target;
  ActionStatus status = ActionStatus::Waiting;
  std::optional<double> own_priority;
  double added_at = 0;
  int set_gen = -1;  // -1: not part of a tPlan set (EL-added, placeholder)
  int order = 0;
  DefStats* stats = nullptr;
  int failures = 0;
  proto::RemoteKind remote = proto::RemoteKind::None;
  std::string remote_pool;
  Id remote_id = 0;
  bool holds = false;               // an added placeholder: holds its Task at the next wall
};

struct PoolImpl::Execution {
  Id action = 0;
  Stage stage = Stage::Reserving;
  std::uint64_t gen = 0;
  std::unique_ptr<hal::Reservation> reservation;
  std::unique_ptr<PlanRun> run;
  double started_at = 0;
  double stage_started_at = 0;
  double expected_tr = 0, expected_vr = 0;
  double t_p = 0, v_p = 0;
  double paused_total = 0;        // time spent paused, whole execution
  double stage_paused_total = 0;  // time spent paused in the current stage
  double paused_at = -1;
  bool plan_deferred = false;     // ELstart ended while the pool was paused
  std::vector<ElCommand> applied_start;
  bool abort_requested = false;   // stage must finish first (ELstart)
  bool remove_after = false;
  std::string abort_reason;
};

// ---- small helpers shared by the src/ files ----

inline constexpr std::uint32_t kNoSlot = std::numeric_limits<std::uint32_t>::max();

inline proto::Error no_such(std::string_view what, Id id, const std::string& pool) {
  return proto::make_error(proto::ErrorCode::NotFound,
                           "no " + std::string(what) + " " + std::to_string(id) + " in pool '" + pool + "'", "pool " + pool);
}

inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

inline proto::Value param_value(const proto::Parameter& p) {
  if (p.type != proto::ValueType::Unknown) {
    if (auto v = proto::Value::parse(p.type, p.value)) return *v;
  }
  return proto::Value(p.value);
}

}  // namespace actionpool::engine::detail
