#pragma once
// The Action pool of one Resource (thesis §5.2, §5.6, §5.7; SPEC §1.2–1.7): it holds the Actions of
// any number of Tasks, selects by eq. 5.1 whenever its content changes, runs at most one Action at a
// time (reservation → ELstart → aPlan → ELfinal), interrupts it by the abort stages, and executes
// the Tasks' tPlans. All state is owned by one hal::EventLoop: call every method on that loop's
// thread; reservations, EL interactions and aPlans are asynchronous steps driven by the loop.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/engine/el_port.hpp"
#include "actionpool/engine/plan_runner.hpp"
#include "actionpool/engine/pool_event.hpp"
#include "actionpool/engine/remote_port.hpp"
#include "actionpool/engine/selection_policy.hpp"
#include "actionpool/engine/stats_store.hpp"
#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/resource.hpp"
#include "actionpool/proto/model.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/xml.hpp"

namespace actionpool::engine {

struct PoolConfig {
  std::string name = "base";          // the resource's (and pool's) name
  std::vector<std::string> aliases;   // other names files use for it (the thesis' "PS" for the base)
  SelectionPolicy policy = SelectionPolicy::Greedy;
  std::uint64_t seed = 1;             // roulette RNG
  double focus_bonus = 0.1;           // added to a Task's priority once its first Action starts
  double aging_rate = 0.0;            // priority per second of waiting
  double exploration_weight = 0.2;    // exploratory: penalty w·ln(1 + times selected)
  double t_ave_initial = 5.0;         // prior of the mean reservation time [s]
  double t_ave_min = 0.1;             // floor, so exp(−t/t_ave) stays meaningful
  double reservation_lambda = 0.1;    // weight of the newest reservation time in t_ave
  // Wind-down of the running Action (t_w, v_w). The pool uses the running Action's remaining
  // expected time (the thesis' future-work suggestion); the static values are the fallback when
  // the running Action has no expected time at all (no prior, nothing learned).
  double static_wind_down = 1.0;
  double static_wind_down_var = 0.25;
  int retry_limit = 1;                // fatal failures of one Action retried before its Task fails
  // Remote kind of an entry with a foreign `pool=` but no `remote=`.
  proto::RemoteKind default_remote = proto::RemoteKind::Monitored;
  std::optional<proto::Library> library;  // resolves Task/Action/EL file names
  // Finished (completed, failed, removed) Tasks kept for queries, newest first; older ones are
  // forgotten (history belongs to the execution log).
  std::size_t finished_tasks_kept = 100;
  // While an Action waits for a target it cannot reach (an unknown world-model object), selection
  // runs again every recheck_interval seconds of robot time, so it moves once the object appears.
  double recheck_interval = 1.0;
  // Zero-time guard (issue 7): after zero_time_budget completions in a row without robot time
  // passing, the next selection waits zero_time_yield seconds, so the clock and other work move.
  int zero_time_budget = 256;
  double zero_time_yield = 1e-3;
};

// How a Task is started (SPEC §1.6): priority override, parameters and targets for this instance.
struct TaskStart {
  std::optional<double> priority;
  proto::ValueMap parameters;           // override same-named Task/Action/aPlan parameters
  std::vector<proto::TargetRef> targets;
};

enum class ActionStatus {
  Waiting,        // in the pool, selectable
  Reserving,      // running: context switch in progress
  ElStart,        // running: ELstart interactions in progress
  Running,        // running: aPlan (or, for a mutual remote Action, waiting for the remote one)
  ElFinal,        // running: after the aPlan, ELfinal in progress (no longer abortable)
  Sending,        // running: a remote Action being sent
  RemotePending,  // placeholder for a monitored remote Action
  Placeholder,    // never selectable; only an external event removes it
};
std::string_view to_string(ActionStatus status);

enum class TaskStatus { Active, Paused, Idle, Completed, Failed, Removed };
std::string_view to_string(TaskStatus status);

struct ActionInfo {
  Id id = 0;
  Id task = 0;
  std::string name;
  ActionStatus status = ActionStatus::Waiting;
  double priority = 0;
  std::optional<CandidateTerms> last_terms;  // from the latest selection, if it was a candidate
  int failures = 0;
  std::string remote_pool;                   // remote Actions: where they go
  proto::RemoteKind remote = proto::RemoteKind::None;
};

struct TaskInfo {
  Id id = 0;
  std::string name;
  TaskStatus status = TaskStatus::Active;
  double priority = 0;        // incl. focus bonus
  bool focused = false;
  int set = 0;                // index of the current set of the tPlan
  int cycles = 0;             // completed replays of a periodic Task
  std::vector<Id> actions;    // its Actions in this pool
  std::vector<int> els;       // EL_IDs of its running ELs
  std::optional<proto::Error> error;  // why it is paused / failed
  bool placeholder = false;   // created for a single added Action
};

struct ErrorRecord {
  double time = 0;
  Id task = 0;
  Id action = 0;
  proto::Error error;
};

namespace detail {
class PoolImpl;
}

class ActionPool {
 public:
  ActionPool(PoolConfig config, hal::EventLoop& loop, hal::Resource& resource, PlanRunner& runner,
             StatsStore& stats, ElPort* els = nullptr, RemotePort* remote = nullptr);
  ~ActionPool();
  ActionPool(const ActionPool&) = delete;
  ActionPool& operator=(const ActionPool&) = delete;

  const std::string& name() const;
  hal::EventLoop& loop();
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
  bool paused() const;
  void set_policy(SelectionPolicy policy);
  SelectionPolicy policy() const;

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
  const std::vector<ErrorRecord>& errors() const;
  // Learned statistics (SPEC §1.7); key = Action definition key (its file name, else its name).
  std::optional<RunningStat> plan_stats(const std::string& action_key) const;
  double t_ave() const;
  std::size_t size() const;

  // Run one selection now (normally scheduled on the loop after each change). For benchmarks.
  void select_now();
  static std::string definition_key(const proto::Action& action);
  // Whether a configuration is usable: finite numbers in range. The constructor records a config
  // that fails it in errors() and uses the defaults for the fields it names.
  static proto::Status check(const PoolConfig& config);
  bool is_me(const std::string& pool) const;  // its name or one of its aliases

 private:
  std::unique_ptr<detail::PoolImpl> impl_;  // everything else: src/pool_impl.hpp
};

}  // namespace actionpool::engine
