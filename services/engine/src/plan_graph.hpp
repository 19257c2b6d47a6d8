#pragma once
// A Plan checked and turned into an executable graph: nodes by index, their exits resolved,
// parameters split into plan-variable references and already parsed literals, workTasks compiled
// in. Built once per start(); the interpreter then never looks at the XML model again.
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/engine/worktask_source.hpp"
#include "actionpool/hal/utask.hpp"
#include "actionpool/proto/error.hpp"
#include "actionpool/proto/model.hpp"
#include "actionpool/proto/value.hpp"

namespace actionpool::engine::detail {

// A typed plan variable: a Plan Parameter or ReturnValue (its value is the initial value), a
// variable a node's ReturnValue writes, or a value the caller passed to start().
struct VariableDecl {
  std::string name;
  proto::ValueType type = proto::ValueType::Unknown;  // Unknown: whatever is written
  proto::Value initial;
  std::optional<double> minimum = std::nullopt;  // as a uTask declares it (hal::UTaskParam::minimum)
};

// A node Parameter: reads plan variable `variable` if set, else the literal.
struct Argument {
  std::string name;
  proto::ValueType type = proto::ValueType::Unknown;      // as declared on the node
  proto::ValueType expected = proto::ValueType::Unknown;  // as the uTask / sub-plan declares it
  std::optional<std::string> variable;
  proto::Value literal;
};

// A node ReturnValue: the output `name` goes to plan variable `variable`.
struct Output {
  std::string name;
  proto::ValueType type = proto::ValueType::Unknown;
  std::string variable;
};

struct CompiledPlan;

struct CompiledNode {
  enum class Kind { Start, Final, If, UTask, WorkTask } kind = Kind::UTask;
  int id = 0;
  std::string name;      // PS_uTaskSleep, IF, LookAround ...
  std::string category;  // the uTask's resource; "WorkTask"; "FlowControl"
  std::string label;     // "uTask PS_uTaskSleep (node 2)", used as error source
  std::vector<Argument> arguments;
  std::vector<Output> outputs;
  int line = 0;          // source line of the node, 0 if not from a file
  int next = -1;         // index of the node an ordinary node (or IF, when true) leads to
  int next_false = -1;   // IF's false exit
  std::shared_ptr<const CompiledPlan> worktask;
};

struct CompiledPlan {
  std::string name;  // workTask name; "" for an Action's aPlan
  std::vector<CompiledNode> nodes;
  int start = -1;
  std::vector<VariableDecl> variables;
  std::vector<VariableDecl> returns;  // the plan's ReturnValues (also among variables)
  std::map<std::string, std::size_t, std::less<>> index;  // variable name -> position in variables
  int height = 1;  // levels of plans this one runs: 1 without workTasks, 1 + the deepest one's

  const VariableDecl* variable(std::string_view var) const {
    auto it = index.find(var);
    return it == index.end() ? nullptr : &variables[it->second];
  }
  // Adds a variable unless one of that name exists; the one of that name either way.
  VariableDecl& declare(VariableDecl decl) {
    auto [it, fresh] = index.emplace(decl.name, variables.size());
    if (fresh) variables.push_back(std::move(decl));
    return variables[it->second];
  }
};

struct CompileLimits {
  int max_worktask_depth = 16;
};

struct CompileResult {
  std::shared_ptr<const CompiledPlan> plan;  // null when errors is not empty
  std::vector<proto::Error> errors;
  // Per error, the line of the plan's file it belongs to (0: unknown): the line it names, or the
  // node's; an error inside a workTask is reported at the top-level node that calls it.
  std::vector<int> lines;
};

// extra_variables: names the caller passes to start() besides the Plan's Parameters; given: their
// values when known (start() and the pre-start check), so that they are checked against the
// declared types and against what the uTasks take (a negative sleepTime) before anything runs.
CompileResult compile_plan(const proto::Plan& plan, const std::set<std::string, std::less<>>& extra_variables,
                           const hal::UTaskRegistry& utasks, const WorkTaskSource* worktasks,
                           CompileLimits limits, const proto::ValueMap* given = nullptr);

// "Integer"; "an Integer" (for messages).
std::string type_name(proto::ValueType type);
std::string a_type(proto::ValueType type);

// Convert a value to a declared type (Unknown: unchanged); nullopt if it cannot be read as it.
std::optional<proto::Value> convert(const proto::Value& value, proto::ValueType type);

}  // namespace actionpool::engine::detail
