#pragma once
// The checks the engine applies before it runs an Action or a Task, in one place, so that
// `actionpool validate` applies exactly these (issue 7 point 10): a file that validates loads and
// starts, and what the engine would refuse is reported with file and line before it gets there.
// The aPlan checks are the interpreter's own (Interpreter::validate, the same compilation start()
// does), run with the values the pool would pass the plan.
#include <string>
#include <vector>

#include "actionpool/engine/worktask_source.hpp"
#include "actionpool/hal/utask.hpp"
#include "actionpool/proto/error.hpp"
#include "actionpool/proto/model.hpp"
#include "actionpool/proto/value.hpp"

namespace actionpool::engine {

struct CheckContext {
  const hal::UTaskRegistry& utasks;             // the uTasks the robot registers
  const WorkTaskSource* worktasks = nullptr;    // the library's workTasks (null: none)
  int max_worktask_depth = 16;                  // as InterpreterOptions
};

struct Problem {
  std::string file;   // the Task's or the Action's source_file
  int line = 0;       // in that file; 0 when unknown
  proto::Error error; // message, severity; source names the node path for aPlan problems
};

// The value the pool passes for a Task or entry Parameter (its type when it parses as one, else
// its text): the same conversion the pool makes.
proto::Value parameter_value(const proto::Parameter& p);

// What the pool passes an entry's aPlan when it starts it from the Task's file, most specific
// last: the Task's Parameters, the entry's, the Task's named Targets (as their ids). (A start of
// the Task may add its own values on top.)
proto::ValueMap plan_values(const proto::Task& task, const proto::TaskEntry& entry);

// An Action's aPlan as the pool starts it, given these values (Task and entry parameters, target
// names, start() values): every aPlan problem the interpreter refuses it for, and given values
// that do not fit their variable's type or what a uTask takes (a negative sleepTime).
std::vector<Problem> check_action(const proto::Action& action, const proto::ValueMap& given, const CheckContext& ctx);

// A Task: entries with a negative order; entry Parameters that override no plan variable of the
// entry's Action; two Targets with one id; an EL_ID added twice by one Action's ELstart or ELfinal;
// and every resolved Action (TaskEntry::action) through check_action with what the pool would
// pass it.
std::vector<Problem> check_task(const proto::Task& task, const CheckContext& ctx);

}  // namespace actionpool::engine
