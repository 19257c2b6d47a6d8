#include "actionpool/engine/check.hpp"

#include <map>
#include <set>

#include "plan_graph.hpp"

namespace actionpool::engine {

namespace {

using proto::Severity;

std::string quote(std::string_view s) { return "'" + std::string(s) + "'"; }

// Drops the " at line N" an aPlan message ends with when the problem's line says the same.
std::string without_line(std::string message, int line) {
  const std::string suffix = " at line " + std::to_string(line);
  if (line > 0 && message.size() > suffix.size() &&
      message.compare(message.size() - suffix.size(), suffix.size(), suffix) == 0)
    message.resize(message.size() - suffix.size());
  return message;
}

// The variables a plan declares (Parameters and ReturnValues) and writes (node ReturnValues).
std::set<std::string, std::less<>> plan_variables(const proto::Plan& plan) {
  std::set<std::string, std::less<>> out;
  for (const auto& p : plan.parameters) out.insert(p.name);
  for (const auto& r : plan.return_values) out.insert(r.name);
  for (const auto& n : plan.nodes)
    for (const auto& rv : n.return_values) out.insert(rv.value.empty() ? rv.name : rv.value);
  return out;
}

void check_els(const proto::Action& action, std::vector<Problem>& out) {
  for (const auto* list : {&action.el_start, &action.el_final}) {
    const char* block = list == &action.el_start ? "ELstart" : "ELfinal";
    std::map<std::pair<std::optional<proto::Id>, int>, int> running;  // (taskID, EL_ID) -> line of its ADD
    for (const auto& in : *list) {
      const auto key = std::make_pair(in.task_id, in.el_id);
      if (in.kind == proto::ElInteraction::Kind::Remove) {
        running.erase(key);
        continue;
      }
      if (auto [it, fresh] = running.emplace(key, in.line); !fresh)
        out.push_back({action.source_file, in.line,
                       {std::string(block) + " adds EL_ID " + std::to_string(in.el_id) + " twice (first at line " +
                            std::to_string(it->second) + ")",
                        Severity::Fatal, "Action " + action.name}});
    }
  }
}

}  // namespace

proto::Value parameter_value(const proto::Parameter& p) {
  if (p.type != proto::ValueType::Unknown)
    if (auto v = proto::Value::parse(p.type, p.value)) return *v;
  return proto::Value(p.value);
}

proto::ValueMap plan_values(const proto::Task& task, const proto::TaskEntry& entry) {
  // As ActionPool::insert_action merges them.
  proto::ValueMap given;
  for (const auto& p : task.parameters) given[p.name] = parameter_value(p);
  for (const auto& p : entry.parameters) given[p.name] = parameter_value(p);
  for (const auto& t : task.targets)
    if (!t.name.empty()) given[t.name] = proto::Value(static_cast<std::int64_t>(t.id));
  return given;
}

std::vector<Problem> check_action(const proto::Action& action, const proto::ValueMap& given, const CheckContext& ctx) {
  std::vector<Problem> out;
  std::set<std::string, std::less<>> extra;
  for (const auto& [name, value] : given) extra.insert(name);
  auto compiled = detail::compile_plan(action.plan, extra, ctx.utasks, ctx.worktasks, {ctx.max_worktask_depth}, &given);
  for (std::size_t i = 0; i < compiled.errors.size(); ++i) {
    auto& e = compiled.errors[i];
    const int line = i < compiled.lines.size() && compiled.lines[i] > 0 ? compiled.lines[i] : action.line;
    e.message = without_line(std::move(e.message), line);
    out.push_back({action.source_file, line, std::move(e)});
  }
  check_els(action, out);
  return out;
}

std::vector<Problem> check_task(const proto::Task& task, const CheckContext& ctx) {
  std::vector<Problem> out;
  auto problem = [&](int line, std::string message) {
    out.push_back({task.source_file, line > 0 ? line : task.line, {std::move(message), Severity::Fatal, "Task " + task.name}});
  };
  std::map<proto::Id, int> targets;  // id -> line
  for (const auto& t : task.targets)
    if (auto [it, fresh] = targets.emplace(t.id, t.line); !fresh)
      problem(t.line, "<Target> id " + std::to_string(t.id) + " is given twice (first at line " +
                          std::to_string(it->second) + ")");
  std::set<std::string> checked;  // an Action named by several entries with the same values: once
  for (const auto& entry : task.entries) {
    if (entry.order < 0)
      problem(entry.line, "order " + std::to_string(entry.order) + " of <Action> is negative (orders count from 0)");
    if (!entry.action) continue;
    const proto::Action& action = *entry.action;
    const auto variables = plan_variables(action.plan);
    for (const auto& p : entry.parameters)
      if (!variables.count(p.name))
        problem(p.line, "<Parameter> " + quote(p.name) + " overrides no plan variable of Action " + action.name +
                            " (" + entry.filename + ")");
    const proto::ValueMap given = plan_values(task, entry);
    std::string key = entry.filename;
    for (const auto& [k, v] : given) key += "\n" + k + "=" + v.as_string();
    if (!checked.insert(key).second) continue;
    for (auto& p : check_action(action, given, ctx)) out.push_back(std::move(p));
  }
  return out;
}

}  // namespace actionpool::engine
