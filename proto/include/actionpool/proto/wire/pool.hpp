#pragma once
// Messages of an Action pool service (one per Resource, node "pool.<resource>"; SPEC §1.2–1.7,
// engine/action_pool.hpp): control of Tasks and Actions, queries, the `pool.state` snapshot,
// EL responses from the listener, and remote Actions between pools (thesis §5.6.1). Events go on
// stream "pool.<resource>", topic "pool.<resource>.<kind>" (e.g. pool.base.selected). Action and
// Task definitions travel as the thesis' XML text (proto/XML.md), the one format for them.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/wire/common.hpp"

namespace actionpool::proto::wire::pool {

// Names the engine uses (engine/names.cpp); a pool refuses anything else.
inline constexpr std::array<std::string_view, 3> kPolicies{"greedy", "roulette", "exploratory"};
inline constexpr std::array<std::string_view, 6> kTaskStatuses{"active", "paused", "idle", "completed", "failed", "removed"};
inline constexpr std::array<std::string_view, 8> kActionStatuses{"waiting", "reserving", "el_start", "running",
                                                                 "el_final", "sending", "remote_pending", "placeholder"};
inline constexpr std::array<std::string_view, 25> kEventKinds{
    "task_added", "task_completed", "task_failed", "task_removed", "task_paused", "task_resumed", "task_restarted",
    "priority_changed", "added", "selected", "reserving", "reserved", "started", "interrupted", "completed",
    "failed", "removed", "remote_sent", "remote_done", "paused", "resumed", "policy_changed", "el_started",
    "el_stopped", "error"};
inline constexpr std::array<std::string_view, 10> kResponseCommands{
    "addAction", "removeAction", "restartAction", "addTask", "removeTask", "pauseTask", "resumeTask",
    "addEL", "removeEL", "setPriority"};
inline constexpr std::array<std::string_view, 5> kNoticeKinds{"started", "interrupted", "completed", "failed", "removed"};

inline constexpr Limits kPolicy = one_of(kPolicies);
inline constexpr std::size_t kMaxXmlBytes = std::size_t{1} << 20;
inline constexpr Limits kXml = length(1, kMaxXmlBytes);

// Either a library file by name or posted XML text: exactly one.
template <class T>
std::optional<FieldError> exactly_one_source(const T& m) {
  if (m.name.has_value() == m.xml.has_value()) return FieldError{"", "give exactly one of name or xml"};
  return std::nullopt;
}
inline Json one_source_rule() {
  return {{"oneOf", Json::array({{{"required", {"name"}}}, {{"required", {"xml"}}}})}};
}

// ---- control (SPEC §1.6) --------------------------------------------------------------------

struct AddTask {
  static constexpr std::string_view kType = "pool.add_task";
  using Reply = TaskRef;
  std::optional<std::string> name;   // Task file of the library (".xml" optional)
  std::optional<std::string> xml;    // or the Task itself
  std::optional<double> priority;    // overrides the Task's
  ValueMap params;                   // override same-named Task/Action/aPlan parameters
  std::vector<TargetInfo> targets;
  static constexpr auto fields() {
    return std::tuple{field("name", &AddTask::name, kName), field("xml", &AddTask::xml, kXml),
                      field("priority", &AddTask::priority), defaulted("params", &AddTask::params),
                      defaulted("targets", &AddTask::targets)};
  }
  std::optional<FieldError> validate() const { return exactly_one_source(*this); }
  static Json schema_rules() { return one_source_rule(); }
  friend bool operator==(const AddTask&, const AddTask&) = default;
};

// A single Action (a one-Action placeholder Task is made for it), or one added to `task`.
struct AddAction {
  static constexpr std::string_view kType = "pool.add_action";
  using Reply = ActionRef;
  std::optional<std::string> name;   // Action file of the library
  std::optional<std::string> xml;
  std::optional<Id> task;            // add to this Task instead of a new placeholder Task
  std::optional<double> priority;
  ValueMap params;
  static constexpr auto fields() {
    return std::tuple{field("name", &AddAction::name, kName), field("xml", &AddAction::xml, kXml),
                      field("task", &AddAction::task, kIdLimits), field("priority", &AddAction::priority),
                      defaulted("params", &AddAction::params)};
  }
  std::optional<FieldError> validate() const { return exactly_one_source(*this); }
  static Json schema_rules() { return one_source_rule(); }
  friend bool operator==(const AddAction&, const AddAction&) = default;
};

template <class Self, class Answer>
struct TaskCommand {
  using Reply = Answer;
  Id task = 0;
  static constexpr auto fields() { return std::tuple{field("task", &Self::task, kIdLimits)}; }
  friend bool operator==(const TaskCommand&, const TaskCommand&) = default;
};
template <class Self, class Answer>
struct ActionCommand {
  using Reply = Answer;
  Id action = 0;
  static constexpr auto fields() { return std::tuple{field("action", &Self::action, kIdLimits)}; }
  friend bool operator==(const ActionCommand&, const ActionCommand&) = default;
};

struct RemoveTask : TaskCommand<RemoveTask, Empty> { static constexpr std::string_view kType = "pool.remove_task"; };
struct PauseTask : TaskCommand<PauseTask, Empty> { static constexpr std::string_view kType = "pool.pause_task"; };
struct ResumeTask : TaskCommand<ResumeTask, Empty> { static constexpr std::string_view kType = "pool.resume_task"; };
struct RemoveAction : ActionCommand<RemoveAction, Empty> { static constexpr std::string_view kType = "pool.remove_action"; };
struct RestartAction : ActionCommand<RestartAction, Empty> { static constexpr std::string_view kType = "pool.restart_action"; };

struct SetPriority {
  static constexpr std::string_view kType = "pool.set_priority";
  using Reply = Empty;
  Id task = 0;
  double priority = 0;
  static constexpr auto fields() {
    return std::tuple{field("task", &SetPriority::task, kIdLimits), field("priority", &SetPriority::priority)};
  }
  friend bool operator==(const SetPriority&, const SetPriority&) = default;
};

// The whole pool: the running aPlan is paused (not aborted); resume continues it.
struct Pause {
  static constexpr std::string_view kType = "pool.pause";
  using Reply = Empty;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const Pause&, const Pause&) = default;
};
struct Resume {
  static constexpr std::string_view kType = "pool.resume";
  using Reply = Empty;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const Resume&, const Resume&) = default;
};

struct SetPolicy {
  static constexpr std::string_view kType = "pool.set_policy";
  using Reply = Empty;
  std::string policy;
  static constexpr auto fields() { return std::tuple{field("policy", &SetPolicy::policy, kPolicy)}; }
  friend bool operator==(const SetPolicy&, const SetPolicy&) = default;
};

// ---- queries ----------------------------------------------------------------------------------

// The terms of thesis eq. 5.1 for one candidate of one selection (engine CandidateTerms).
struct Terms {
  Id action = 0;
  Id task = 0;
  double p = 0, t_p = 0, v_p = 0, t_r = 0, v_r = 0, t_w = 0, v_w = 0, t_ave = 0, t = 0;
  double lambda = 0;
  double score = 0;
  bool running = false;
  bool reachable = true;
  static constexpr auto fields() {
    return std::tuple{field("action", &Terms::action, kIdLimits), field("task", &Terms::task, kIdLimits),
                      field("p", &Terms::p), field("t_p", &Terms::t_p, kNonNegative),
                      field("v_p", &Terms::v_p, kNonNegative), field("t_r", &Terms::t_r, kNonNegative),
                      field("v_r", &Terms::v_r, kNonNegative), field("t_w", &Terms::t_w, kNonNegative),
                      field("v_w", &Terms::v_w, kNonNegative), field("t_ave", &Terms::t_ave, kNonNegative),
                      field("t", &Terms::t, kNonNegative), field("lambda", &Terms::lambda),
                      field("score", &Terms::score), defaulted("running", &Terms::running),
                      defaulted("reachable", &Terms::reachable)};
  }
  friend bool operator==(const Terms&, const Terms&) = default;
};

inline constexpr Limits kActionStatus = one_of(kActionStatuses);
inline constexpr Limits kTaskStatus = one_of(kTaskStatuses);

struct ActionInfo {
  Id id = 0;
  Id task = 0;
  std::string name;
  std::string status = "waiting";
  double priority = 0;
  std::optional<Terms> terms;        // from the latest selection it took part in
  std::int64_t failures = 0;
  std::string remote_pool;           // remote Actions: where they go
  RemoteKind remote = RemoteKind::None;
  static constexpr auto fields() {
    return std::tuple{field("id", &ActionInfo::id, kIdLimits), field("task", &ActionInfo::task, kIdLimits),
                      field("name", &ActionInfo::name), field("status", &ActionInfo::status, kActionStatus),
                      field("priority", &ActionInfo::priority), field("terms", &ActionInfo::terms),
                      defaulted("failures", &ActionInfo::failures, kNonNegative),
                      defaulted("remote_pool", &ActionInfo::remote_pool), defaulted("remote", &ActionInfo::remote)};
  }
  friend bool operator==(const ActionInfo&, const ActionInfo&) = default;
};

struct TaskInfo {
  Id id = 0;
  std::string name;
  std::string status = "active";
  double priority = 0;               // incl. the focus bonus
  bool focused = false;
  std::int64_t set = 0;              // index of the tPlan's current set
  std::int64_t cycles = 0;           // completed replays of a periodic Task
  std::vector<Id> actions;           // its Actions in this pool
  std::vector<std::int64_t> els;     // EL_IDs of its running ELs
  std::optional<ErrorInfo> error;    // why it is paused or failed
  bool placeholder = false;          // made for a single added Action
  static constexpr auto fields() {
    return std::tuple{field("id", &TaskInfo::id, kIdLimits), field("name", &TaskInfo::name),
                      field("status", &TaskInfo::status, kTaskStatus), field("priority", &TaskInfo::priority),
                      defaulted("focused", &TaskInfo::focused), defaulted("set", &TaskInfo::set, kNonNegative),
                      defaulted("cycles", &TaskInfo::cycles, kNonNegative), defaulted("actions", &TaskInfo::actions, kIdLimits),
                      defaulted("els", &TaskInfo::els, kNonNegative), field("error", &TaskInfo::error),
                      defaulted("placeholder", &TaskInfo::placeholder)};
  }
  friend bool operator==(const TaskInfo&, const TaskInfo&) = default;
};

struct ErrorRecord {
  double time = 0;
  Id task = 0;
  Id action = 0;
  ErrorInfo error;
  static constexpr auto fields() {
    return std::tuple{field("time", &ErrorRecord::time), defaulted("task", &ErrorRecord::task, kNonNegative),
                      defaulted("action", &ErrorRecord::action, kNonNegative), field("error", &ErrorRecord::error)};
  }
  friend bool operator==(const ErrorRecord&, const ErrorRecord&) = default;
};

struct ListTasks {
  static constexpr std::string_view kType = "pool.list_tasks";
  struct Reply {
    std::vector<TaskInfo> tasks;
    static constexpr auto fields() { return std::tuple{field("tasks", &Reply::tasks)}; }
    friend bool operator==(const Reply&, const Reply&) = default;
  };
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const ListTasks&, const ListTasks&) = default;
};
struct GetTask : TaskCommand<GetTask, TaskInfo> { static constexpr std::string_view kType = "pool.get_task"; };

struct ListActions {
  static constexpr std::string_view kType = "pool.list_actions";
  struct Reply {
    std::vector<ActionInfo> actions;
    static constexpr auto fields() { return std::tuple{field("actions", &Reply::actions)}; }
    friend bool operator==(const Reply&, const Reply&) = default;
  };
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const ListActions&, const ListActions&) = default;
};
struct GetAction : ActionCommand<GetAction, ActionInfo> { static constexpr std::string_view kType = "pool.get_action"; };

// Learned statistics of one Action definition (SPEC §1.7).
struct PlanStat {
  std::string action;   // definition key (file name, else name)
  double mean = 0, var = 0;
  std::int64_t count = 0;
  static constexpr auto fields() {
    return std::tuple{field("action", &PlanStat::action), field("mean", &PlanStat::mean, kNonNegative),
                      field("var", &PlanStat::var, kNonNegative), field("count", &PlanStat::count, kNonNegative)};
  }
  friend bool operator==(const PlanStat&, const PlanStat&) = default;
};

// The snapshot (Clone pattern): the pool as of event `position.seq` of stream "pool.<name>".
struct PoolState {
  StreamPosition position;
  std::string name;
  bool paused = false;
  std::string policy = "greedy";
  double t_ave = 0;
  std::optional<Id> running;
  std::vector<TaskInfo> tasks;
  std::vector<ActionInfo> actions;
  std::vector<ErrorRecord> errors;
  std::vector<PlanStat> stats;
  static constexpr auto fields() {
    return std::tuple{field("position", &PoolState::position), field("name", &PoolState::name, kName),
                      field("paused", &PoolState::paused), field("policy", &PoolState::policy, kPolicy),
                      field("t_ave", &PoolState::t_ave, kNonNegative), field("running", &PoolState::running, kIdLimits),
                      field("tasks", &PoolState::tasks), field("actions", &PoolState::actions),
                      defaulted("errors", &PoolState::errors), defaulted("stats", &PoolState::stats)};
  }
  friend bool operator==(const PoolState&, const PoolState&) = default;
};

struct State {
  static constexpr std::string_view kType = "pool.state";
  using Reply = PoolState;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const State&, const State&) = default;
};

// ---- from the listener: EL responses and errors (thesis §5.3) --------------------------------

// Which EL speaks: its Task (0 = independent), the Action that started it, its EL_ID.
struct ElSource {
  Id task = 0;
  Id action = 0;
  std::int64_t el = 0;
  static constexpr auto fields() {
    return std::tuple{field("task", &ElSource::task, kNonNegative), defaulted("action", &ElSource::action, kNonNegative),
                      field("el", &ElSource::el, kNonNegative)};
  }
  friend bool operator==(const ElSource&, const ElSource&) = default;
};

inline constexpr Limits kResponseCommand = one_of(kResponseCommands);

// One command of an EL's RESPONSE (proto::Response; Table 6.3).
struct ResponseCommand {
  std::string command;
  std::string filename;
  std::string pool;
  std::optional<Id> action;
  std::optional<Id> task;
  std::optional<std::int64_t> el;
  std::optional<double> priority;
  static constexpr auto fields() {
    return std::tuple{field("command", &ResponseCommand::command, kResponseCommand),
                      defaulted("filename", &ResponseCommand::filename), defaulted("pool", &ResponseCommand::pool),
                      field("action", &ResponseCommand::action, kNonNegative), field("task", &ResponseCommand::task, kNonNegative),
                      field("el", &ResponseCommand::el, kNonNegative), field("priority", &ResponseCommand::priority)};
  }
  static ResponseCommand from(const Response& r) {
    return {r.command, r.filename, r.pool, r.action_id, r.task_id,
            r.el_id ? std::optional<std::int64_t>(*r.el_id) : std::nullopt, r.priority};
  }
  Response to_response() const {
    Response r;
    r.command = command;
    r.filename = filename;
    r.pool = pool;
    r.action_id = action;
    r.task_id = task;
    if (el) r.el_id = static_cast<int>(*el);
    r.priority = priority;
    return r;
  }
  friend bool operator==(const ResponseCommand&, const ResponseCommand&) = default;
};

struct ApplyResponse {
  static constexpr std::string_view kType = "pool.apply_response";
  using Reply = Empty;
  ResponseCommand response;
  ElSource el;
  static constexpr auto fields() {
    return std::tuple{field("response", &ApplyResponse::response), field("el", &ApplyResponse::el)};
  }
  friend bool operator==(const ApplyResponse&, const ApplyResponse&) = default;
};

struct ElError {
  static constexpr std::string_view kType = "pool.el_error";
  using Reply = Empty;
  ElSource el;
  ErrorInfo error;
  static constexpr auto fields() { return std::tuple{field("el", &ElError::el), field("error", &ElError::error)}; }
  friend bool operator==(const ElError&, const ElError&) = default;
};

// ---- remote Actions between pools (thesis §5.6.1, engine/remote_port.hpp) --------------------

inline constexpr Limits kNoticeKind = one_of(kNoticeKinds);

// From the originating pool: run this Action here.
struct RemoteAdd {
  static constexpr std::string_view kType = "pool.remote_add";
  using Reply = ActionRef;
  std::string from_pool;
  RemoteKind kind = RemoteKind::Monitored;
  Id origin_task = 0;
  Id origin_action = 0;
  std::string action_xml;     // the Action definition (proto::save_action)
  double priority = 0;
  ValueMap params;            // merged Task/entry parameters
  static constexpr auto fields() {
    return std::tuple{field("from_pool", &RemoteAdd::from_pool, kName), field("kind", &RemoteAdd::kind),
                      field("origin_task", &RemoteAdd::origin_task, kIdLimits),
                      field("origin_action", &RemoteAdd::origin_action, kIdLimits),
                      field("action_xml", &RemoteAdd::action_xml, kXml), field("priority", &RemoteAdd::priority),
                      defaulted("params", &RemoteAdd::params)};
  }
  std::optional<FieldError> validate() const {
    if (kind == RemoteKind::None) return FieldError{"/kind", "a remote Action needs kind unmonitored, monitored or mutual"};
    return std::nullopt;
  }
  static Json schema_rules() { return {{"properties", {{"kind", {{"not", {{"const", "none"}}}}}}}}; }
  friend bool operator==(const RemoteAdd&, const RemoteAdd&) = default;
};

struct RemoteRemove : ActionCommand<RemoteRemove, Empty> { static constexpr std::string_view kType = "pool.remote_remove"; };

// From the executing pool back to the origin (monitored and mutual Actions).
struct RemoteNotice {
  static constexpr std::string_view kType = "pool.remote_notice";
  using Reply = Empty;
  std::string kind;            // started | interrupted | completed | failed | removed
  std::string from_pool;       // executing pool
  Id origin_action = 0;
  Id remote_action = 0;
  std::optional<ErrorInfo> error;
  static constexpr auto fields() {
    return std::tuple{field("kind", &RemoteNotice::kind, kNoticeKind), field("from_pool", &RemoteNotice::from_pool, kName),
                      field("origin_action", &RemoteNotice::origin_action, kIdLimits),
                      field("remote_action", &RemoteNotice::remote_action, kIdLimits), field("error", &RemoteNotice::error)};
  }
  friend bool operator==(const RemoteNotice&, const RemoteNotice&) = default;
};

// ---- events: one per engine PoolEvent (engine/pool_event.hpp) --------------------------------

inline constexpr Limits kEventKind = one_of(kEventKinds);

// Body of every pool event; the topic is "pool.<pool>.<kind>". Selected carries every
// candidate's λ terms and the chosen Action, so a dashboard can show why it won.
struct PoolEventBody {
  std::string kind;
  double time = 0;
  std::string pool;
  Id task = 0;
  Id action = 0;
  std::string name;
  std::string detail;
  std::optional<ErrorInfo> error;
  std::vector<Terms> candidates;
  std::optional<Id> chosen;
  static constexpr auto fields() {
    return std::tuple{field("kind", &PoolEventBody::kind, kEventKind), field("time", &PoolEventBody::time),
                      field("pool", &PoolEventBody::pool, kName), defaulted("task", &PoolEventBody::task, kNonNegative),
                      defaulted("action", &PoolEventBody::action, kNonNegative), defaulted("name", &PoolEventBody::name),
                      defaulted("detail", &PoolEventBody::detail), field("error", &PoolEventBody::error),
                      defaulted("candidates", &PoolEventBody::candidates), field("chosen", &PoolEventBody::chosen, kIdLimits)};
  }
  friend bool operator==(const PoolEventBody&, const PoolEventBody&) = default;
};

// The event types: "pool.<kind>" for every kind; all share PoolEventBody.
inline std::string event_type(std::string_view kind) { return "pool." + std::string(kind); }
inline std::string stream_of(std::string_view resource) { return "pool." + std::string(resource); }
inline std::string node_of(std::string_view resource) { return "pool." + std::string(resource); }

}  // namespace actionpool::proto::wire::pool
