#pragma once
// In-memory model of the thesis' XML formats: Task (Table 6.2, sampleTask of §6.2.1), Action and
// Event Listener (Table 6.3, Appendix B) and aPlan (Table 6.4). Plain data; parsing and saving live
// in xml.hpp, behaviour in the engine. Our additions are marked "(ours)" and are optional in files.
// operator== compares every field, `line` and `source_file` included.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/value.hpp"

namespace actionpool::proto {

using Id = std::int64_t;  // Task, Action, EL and world-model object ids; unset = std::nullopt

// ---- aPlan (Table 6.4) ----------------------------------------------------------------------

// Graphical representation of a node; kept only so files round-trip.
struct Block {
  std::string ui_block_type;  // Action, Start, MicroTask, If, Final, ...
  double ui_pos_x = 0;
  double ui_pos_y = 0;
  std::string init_text, exe_text, end_text, error_text;
  friend bool operator==(const Block&, const Block&) = default;
};

// A node of the aPlan graph: STARTSTATE, FINALSTATE, IF (category FlowControl), a uTask named
// <RESOURCE>_uTask<Name> (category = resource, e.g. "PS"), or a workTask (category "WorkTask").
struct PlanNode {
  int id = 0;
  std::string name;
  std::string category;
  std::string priority;      // "Not used in this context" (Table 6.4); kept for round-trip
  std::string description;
  std::vector<Parameter> parameters;     // value: a literal, or the name of a plan variable
  std::vector<Parameter> return_values;  // value: the plan variable that receives the result
  std::optional<Block> block;
  int line = 0;
  friend bool operator==(const PlanNode&, const PlanNode&) = default;
};

// From/FromPos -> To/ToPos. Ordinary nodes leave by FromPos 3; IF leaves by 2 (true) or 3 (false).
struct Connection {
  int from = 0, from_pos = 3, to = 0, to_pos = 1;
  int line = 0;
  friend bool operator==(const Connection&, const Connection&) = default;
};

struct Plan {
  std::vector<Parameter> parameters;     // plan variables with their initial values
  std::vector<Parameter> return_values;  // the aPlan's results
  std::optional<Block> block;
  std::vector<PlanNode> nodes;
  std::vector<Connection> connections;
  friend bool operator==(const Plan&, const Plan&) = default;
};

// ---- Event Listener (Table 6.3) -------------------------------------------------------------

// One command of an EL's response: addAction, removeAction, restartAction, addTask, removeTask,
// pauseTask, resumeTask, addEL, removeEL, setPriority.
struct Response {
  std::string command;
  std::string filename;               // what is added (Action, Task or EL file)
  std::string pool;                   // which Action pool the command applies to
  std::optional<Id> action_id;        // for removeAction / restartAction
  std::optional<Id> task_id;          // (ours) for removeTask / pauseTask / resumeTask
  std::optional<int> el_id;           // (ours) for removeEL
  std::optional<double> priority;     // (ours) for setPriority, or priority of what is added
  int line = 0;
  friend bool operator==(const Response&, const Response&) = default;
};

enum class TriggerType { Above, Below };  // (ours) fire when the value crosses threshold upwards / downwards

// ELheader: an EL's definition. exeFilename names a registered C++ EL kind (its basename without
// extension, e.g. "human_too_close.py" -> human_too_close).
struct ElDef {
  double threshold = 0;
  std::optional<Id> object_id;
  std::string exe_filename;
  std::string description;
  TriggerType type = TriggerType::Above;   // (ours) attribute `type="above|below"`
  std::optional<double> rate_hz;           // (ours) upper bound on evaluations per second
  std::vector<Response> responses;
  std::string source_file;                 // file the definition came from, if any
  int line = 0;
  friend bool operator==(const ElDef&, const ElDef&) = default;
};

// ADD or RM inside ELstart / ELfinal. IDs left empty are filled from the Action ("IDs will get
// actions IDs"); 0 makes the EL independent of any Task.
struct ElInteraction {
  enum class Kind { Add, Remove } kind = Kind::Add;
  std::optional<Id> task_id;
  std::optional<Id> action_id;
  int el_id = 0;
  std::string filename;           // EL file, when no inline ELheader is given
  std::optional<ElDef> header;    // inline definition
  int line = 0;
  friend bool operator==(const ElInteraction&, const ElInteraction&) = default;
};

// ---- Action (Table 6.3, Appendix B) ---------------------------------------------------------

struct Action {
  std::string name;
  std::optional<Id> object_id;       // target object in the world model (1 = the robot: no reservation)
  std::optional<Id> id;              // assigned by the pool
  std::optional<Id> task_id;         // assigned by the pool
  std::optional<double> priority;    // inherited from the Task when unset
  std::vector<double> location;      // target state when objectID is not given
  std::vector<double> sigma;         // how accurately the location must be reached
  double lambda = 0.1;               // weight of the newest observation in the learned time statistics
  double time_mean = 0;              // prior of the aPlan execution time [s]  (time="mean, var")
  double time_var = 0;
  std::string description;
  std::string version;
  std::optional<std::string> pool;   // (ours) resource whose pool runs it
  std::vector<ElInteraction> el_start;
  std::vector<ElInteraction> el_final;
  Plan plan;
  std::string source_file;
  int line = 0;
  friend bool operator==(const Action&, const Action&) = default;
};

// ---- Task (Table 6.2, sampleTask listing) ---------------------------------------------------

struct TargetRef {
  Id id = 0;
  std::string name;         // optional variable name
  std::string description;
  int line = 0;
  friend bool operator==(const TargetRef&, const TargetRef&) = default;
};

enum class RemoteKind { None, Unmonitored, Monitored, Mutual };  // (ours) `remote=` on an entry

// One <Action> entry of the tPlan. Entries with wall="1" separate the sets; entries with the same
// order number are alternatives (OR). last="1" ends the Task.
struct TaskEntry {
  std::string filename;                 // Action file; empty for pure wall/last markers
  int order = 0;
  bool wall = false;
  bool last = false;
  std::vector<Parameter> parameters;    // override same-named Action/aPlan parameters
  std::optional<std::string> pool;      // (ours) pool the Action runs in, if not the Task's pool
  RemoteKind remote = RemoteKind::None; // (ours)
  std::optional<Action> action;         // resolved Action definition (filled by the loader)
  int line = 0;
  friend bool operator==(const TaskEntry&, const TaskEntry&) = default;
};

struct Task {
  std::string name;
  std::optional<Id> id;
  double priority = 0;
  bool permanent = false;
  bool replay = false;
  std::string description;
  std::vector<TargetRef> targets;
  std::vector<Parameter> parameters;    // task-level parameters (apply to every Action)
  std::vector<TaskEntry> entries;
  std::string source_file;
  int line = 0;
  friend bool operator==(const Task&, const Task&) = default;
};

}  // namespace actionpool::proto
