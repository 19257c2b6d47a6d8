#include "plan_graph.hpp"

#include <algorithm>
#include <cctype>
#include <map>

namespace actionpool::engine::detail {

namespace {

using proto::Severity;
using proto::ValueType;
using Names = std::set<std::string, std::less<>>;

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string list_names(const std::vector<hal::UTaskParam>& params) {
  std::string out;
  for (const auto& p : params) out += (out.empty() ? "" : ", ") + p.name;
  return out.empty() ? "none" : out;
}

std::string list_names(const std::vector<VariableDecl>& decls) {
  std::string out;
  for (const auto& d : decls) out += (out.empty() ? "" : ", ") + d.name;
  return out.empty() ? "none" : out;
}

CompiledNode::Kind classify(const proto::PlanNode& node) {
  if (iequals(node.name, "STARTSTATE")) return CompiledNode::Kind::Start;
  if (iequals(node.name, "FINALSTATE")) return CompiledNode::Kind::Final;
  if (iequals(node.name, "IF")) return CompiledNode::Kind::If;
  if (iequals(node.category, "WorkTask")) return CompiledNode::Kind::WorkTask;
  return CompiledNode::Kind::UTask;
}

std::string node_label(CompiledNode::Kind kind, const proto::PlanNode& node) {
  const std::string id = " (node " + std::to_string(node.id) + ")";
  switch (kind) {
    case CompiledNode::Kind::UTask: return "uTask " + node.name + id;
    case CompiledNode::Kind::WorkTask: return "workTask " + node.name + id;
    default: return node.name + id;
  }
}

// Compiles one Plan level; workTasks recurse through it.
class Compiler {
 public:
  Compiler(const hal::UTaskRegistry& utasks, const WorkTaskSource* worktasks, CompileLimits limits,
           std::vector<proto::Error>& errors)
      : utasks_(utasks), worktasks_(worktasks), limits_(limits), errors_(errors) {}

  // `path`: source prefix naming the enclosing workTask nodes; `stack`: workTask names being
  // compiled, to refuse recursion.
  std::shared_ptr<CompiledPlan> compile(const proto::Plan& plan, const std::string& name, const Names& extra,
                                        const std::string& path, std::vector<std::string>& stack) {
    auto out = std::make_shared<CompiledPlan>();
    out->name = name;
    path_ = path;
    const std::string where = name.empty() ? std::string("aPlan") : "workTask " + name;
    plan_source_ = path.empty() ? where : path;

    declare_variables(plan, *out, extra);

    std::map<int, int> index;                 // node id -> index
    std::vector<const proto::PlanNode*> defs;  // index -> definition
    for (const auto& node : plan.nodes) {
      auto [it, fresh] = index.emplace(node.id, static_cast<int>(out->nodes.size()));
      if (!fresh) {
        error(plan_source_, "node id " + std::to_string(node.id) + " is used by more than one node (" +
                                out->nodes[static_cast<std::size_t>(it->second)].name + " and " + node.name + ")" +
                                at_line(node.line));
        continue;
      }
      CompiledNode n;
      n.kind = classify(node);
      n.id = node.id;
      n.name = node.name;
      n.category = node.category;
      n.label = node_label(n.kind, node);
      out->nodes.push_back(std::move(n));
      defs.push_back(&node);
    }

    // Every variable name a node may read: the declared ones, the caller's, and every variable
    // some node writes.
    Names variables = extra;
    for (const auto& v : out->variables) variables.insert(v.name);
    for (const auto& node : plan.nodes)
      for (const auto& rv : node.return_values) variables.insert(rv.value.empty() ? rv.name : rv.value);
    for (std::size_t i = 0; i < defs.size(); ++i) compile_node(*defs[i], out->nodes[i], variables, stack);
    // Outputs may create variables that no Parameter declared.
    for (const auto& n : out->nodes)
      for (const auto& o : n.outputs)
        if (std::none_of(out->variables.begin(), out->variables.end(), [&](const auto& v) { return v.name == o.variable; }))
          out->variables.push_back({o.variable, ValueType::Unknown, {}});

    connect(plan, *out, index);
    return out;
  }

 private:
  const hal::UTaskRegistry& utasks_;
  const WorkTaskSource* worktasks_;
  CompileLimits limits_;
  std::vector<proto::Error>& errors_;
  std::string path_;
  std::string plan_source_;

  static std::string at_line(int line) { return line > 0 ? " at line " + std::to_string(line) : ""; }

  void error(std::string source, std::string message, Severity severity = Severity::Fatal) {
    errors_.push_back({std::move(message), severity, std::move(source)});
  }

  std::string node_source(const CompiledNode& n) const { return path_.empty() ? n.label : path_ + " > " + n.label; }
  static std::string node_ref(const CompiledNode& n) { return "node " + std::to_string(n.id) + " (" + n.name + ")"; }

  void declare_variables(const proto::Plan& plan, CompiledPlan& out, const Names& extra) {
    auto declare = [&](const proto::Parameter& p, const char* what, bool is_return) {
      proto::Value initial;
      if (!p.value.empty()) {
        auto v = proto::Value::parse(p.type, p.value);
        if (!v) {
          error(plan_source_, std::string(what) + " " + p.name + ": " + in_quotes(p.value) + " is not " +
                                  a_type(p.type) + at_line(p.line));
        } else {
          initial = *v;
        }
      }
      auto same = std::find_if(out.variables.begin(), out.variables.end(), [&](const auto& v) { return v.name == p.name; });
      if (same == out.variables.end()) {
        out.variables.push_back({p.name, p.type, initial});
      } else if (!is_return) {
        error(plan_source_, std::string(what) + " " + p.name + " is declared twice" + at_line(p.line));
      } else if (same->type != ValueType::Unknown && p.type != ValueType::Unknown && same->type != p.type) {
        error(plan_source_, "aPlan ReturnValue " + p.name + " is declared " + type_name(p.type) +
                                " but the Parameter of that name is " + type_name(same->type) + at_line(p.line));
      }
      if (is_return) {
        if (std::any_of(out.returns.begin(), out.returns.end(), [&](const auto& r) { return r.name == p.name; }))
          error(plan_source_, "aPlan ReturnValue " + p.name + " is declared twice" + at_line(p.line));
        else
          out.returns.push_back({p.name, p.type, initial});
      }
    };
    for (const auto& p : plan.parameters) declare(p, "aPlan Parameter", false);
    for (const auto& r : plan.return_values) declare(r, "aPlan ReturnValue", true);
    for (const auto& name : extra)
      if (std::none_of(out.variables.begin(), out.variables.end(), [&](const auto& v) { return v.name == name; }))
        out.variables.push_back({name, ValueType::Unknown, {}});
  }

  // `expected`: what the uTask or sub-plan takes, by name; `strict`: unknown names are errors.
  void compile_arguments(const proto::PlanNode& node, CompiledNode& n, const Names& variables,
                         const std::vector<VariableDecl>& expected, bool strict, const std::string& takes) {
    Names seen;
    for (const auto& p : node.parameters) {
      if (!seen.insert(p.name).second) {
        error(node_source(n), node_ref(n) + ": parameter " + p.name + " is given twice" + at_line(p.line));
        continue;
      }
      Argument a;
      a.name = p.name;
      a.type = p.type;
      auto decl = std::find_if(expected.begin(), expected.end(), [&](const auto& e) { return e.name == p.name; });
      if (decl == expected.end()) {
        if (strict) {
          error(node_source(n), node_ref(n) + ": unknown parameter " + p.name + "; it takes " + takes + at_line(p.line));
          continue;
        }
      } else {
        a.expected = decl->type;
      }
      if (variables.count(p.value)) {
        a.variable = p.value;
      } else {
        auto literal = proto::Value::parse(p.type, p.value);
        if (!literal) {
          error(node_source(n), node_ref(n) + ": parameter " + p.name + ": " + in_quotes(p.value) +
                                    " is neither a plan variable nor " + a_type(p.type) + at_line(p.line));
          continue;
        }
        if (!convert(*literal, a.expected)) {
          error(node_source(n), node_ref(n) + ": parameter " + p.name + ": " + in_quotes(p.value) + " (" +
                                    type_name(p.type) + ") cannot be read as the " + type_name(a.expected) +
                                    " it needs" + at_line(p.line));
          continue;
        }
        a.literal = *literal;
      }
      n.arguments.push_back(std::move(a));
    }
  }

  void compile_outputs(const proto::PlanNode& node, CompiledNode& n, const std::vector<VariableDecl>& expected,
                       bool strict, const std::string& gives) {
    for (const auto& rv : node.return_values) {
      if (strict && std::none_of(expected.begin(), expected.end(), [&](const auto& e) { return e.name == rv.name; })) {
        error(node_source(n), node_ref(n) + ": unknown ReturnValue " + rv.name + "; it returns " + gives +
                                  at_line(rv.line));
        continue;
      }
      n.outputs.push_back({rv.name, rv.type, rv.value.empty() ? rv.name : rv.value});
    }
  }

  static std::vector<VariableDecl> decls(const std::vector<hal::UTaskParam>& params) {
    std::vector<VariableDecl> out;
    for (const auto& p : params) out.push_back({p.name, p.type, {}});
    return out;
  }

  void compile_node(const proto::PlanNode& node, CompiledNode& n, const Names& variables,
                    std::vector<std::string>& stack) {
    using Kind = CompiledNode::Kind;
    switch (n.kind) {
      case Kind::Start:
      case Kind::Final:
        if (!node.parameters.empty() || !node.return_values.empty())
          error(node_source(n), node_ref(n) + " takes no Parameters or ReturnValues" + at_line(node.line));
        return;
      case Kind::If: {
        const std::vector<VariableDecl> ifinput{{"IFINPUT", ValueType::Unknown, {}}};
        compile_arguments(node, n, variables, ifinput, true, "IFINPUT only");
        if (!node.return_values.empty())
          error(node_source(n), node_ref(n) + ": IF has no ReturnValues" + at_line(node.line));
        if (std::none_of(node.parameters.begin(), node.parameters.end(), [](const auto& p) { return p.name == "IFINPUT"; }))
          error(node_source(n), node_ref(n) + ": IF needs a Parameter IFINPUT (its condition)" + at_line(node.line));
        return;
      }
      case Kind::UTask: {
        const hal::UTaskInfo* info = utasks_.info(node.name);
        if (!info) {
          auto split = hal::UTaskRegistry::split_name(node.name);
          std::string why = split ? "no uTask " + in_quotes(split->second) + " is registered for category " +
                                        in_quotes(split->first) + " or for any category"
                                  : "the name is not <CATEGORY>_uTask<Name>, a workTask (category WorkTask), "
                                    "STARTSTATE, FINALSTATE or IF";
          error(node_source(n), node_ref(n) + ": unknown uTask: " + why + at_line(node.line));
          return;
        }
        const auto params = decls(info->params);
        compile_arguments(node, n, variables, params, !info->params.empty(), list_names(info->params));
        for (const auto& p : info->params)
          if (p.required &&
              std::none_of(node.parameters.begin(), node.parameters.end(), [&](const auto& q) { return q.name == p.name; }))
            error(node_source(n), node_ref(n) + ": missing parameter " + p.name + " (" + type_name(p.type) + ")" +
                                      at_line(node.line),
                  Severity::Recoverable);
        compile_outputs(node, n, decls(info->returns), !info->returns.empty(), list_names(info->returns));
        return;
      }
      case Kind::WorkTask: compile_worktask(node, n, variables, stack); return;
    }
  }

  void compile_worktask(const proto::PlanNode& node, CompiledNode& n, const Names& variables,
                        std::vector<std::string>& stack) {
    const std::string source = node_source(n);
    if (!worktasks_) {
      error(source, node_ref(n) + ": no workTask library is configured, so workTask " + node.name +
                        " cannot be found" + at_line(node.line));
      return;
    }
    if (std::find(stack.begin(), stack.end(), node.name) != stack.end()) {
      std::string chain;
      for (const auto& s : stack) chain += s + " > ";
      error(source, node_ref(n) + ": workTask recursion " + chain + node.name + at_line(node.line));
      return;
    }
    if (static_cast<int>(stack.size()) >= limits_.max_worktask_depth) {
      error(source, node_ref(n) + ": workTasks nested deeper than " + std::to_string(limits_.max_worktask_depth) +
                        at_line(node.line));
      return;
    }
    auto found = worktasks_->find(node.name);
    if (!found.ok()) {
      error(source, node_ref(n) + ": " + found.error().message + at_line(node.line), found.error().severity);
      return;
    }
    const auto& sub_plan = found.value();
    if (!sub_plan) {
      error(source, node_ref(n) + ": workTask " + node.name + " not found" + at_line(node.line));
      return;
    }
    stack.push_back(node.name);
    const std::string saved_path = path_, saved_source = plan_source_;
    auto sub = compile(*sub_plan, node.name, {}, source, stack);
    path_ = saved_path;
    plan_source_ = saved_source;
    stack.pop_back();

    std::vector<VariableDecl> params;
    for (const auto& p : sub_plan->parameters) params.push_back({p.name, p.type, {}});
    compile_arguments(node, n, variables, params, true, list_names(params));
    compile_outputs(node, n, sub->returns, true, list_names(sub->returns));
    n.worktask = std::move(sub);
  }

  void connect(const proto::Plan& plan, CompiledPlan& out, const std::map<int, int>& index) {
    using Kind = CompiledNode::Kind;
    struct Exit {
      int pos, to, line;
    };
    const std::size_t errors_before = errors_.size();
    std::vector<std::vector<Exit>> exits(out.nodes.size());
    for (const auto& c : plan.connections) {
      auto from = index.find(c.from), to = index.find(c.to);
      if (from == index.end() || to == index.end()) {
        error(plan_source_, "connection " + std::to_string(c.from) + " -> " + std::to_string(c.to) +
                                " names no node " + std::to_string(from == index.end() ? c.from : c.to) + at_line(c.line));
        continue;
      }
      exits[static_cast<std::size_t>(from->second)].push_back({c.from_pos, to->second, c.line});
    }
    int starts = 0;
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
      auto& n = out.nodes[i];
      const auto& ex = exits[i];
      switch (n.kind) {
        case Kind::Final:
          if (!ex.empty()) error(node_source(n), node_ref(n) + ": FINALSTATE cannot have outgoing connections" + at_line(ex.front().line));
          break;
        case Kind::If: {
          for (const auto& e : ex) {
            if (e.pos != 2 && e.pos != 3) {
              error(node_source(n), node_ref(n) + ": IF leaves by FromPos 2 (true) or 3 (false), not " +
                                        std::to_string(e.pos) + at_line(e.line));
              continue;
            }
            int& slot = e.pos == 2 ? n.next : n.next_false;
            if (slot >= 0)
              error(node_source(n), node_ref(n) + ": more than one connection from FromPos " + std::to_string(e.pos) +
                                        at_line(e.line));
            else
              slot = e.to;
          }
          if (n.next < 0) error(node_source(n), node_ref(n) + ": IF has no true exit (FromPos 2)");
          if (n.next_false < 0) error(node_source(n), node_ref(n) + ": IF has no false exit (FromPos 3)");
          break;
        }
        case Kind::Start:
        case Kind::UTask:
        case Kind::WorkTask:
          if (n.kind == Kind::Start) {
            ++starts;
            out.start = static_cast<int>(i);
          }
          // Ordinary nodes leave by FromPos 3 by convention; FromPos is otherwise graphical
          // (Table 6.4), so a single exit is taken whatever its position.
          if (ex.empty())
            error(node_source(n), node_ref(n) + " has no outgoing connection");
          else if (ex.size() > 1)
            error(node_source(n), node_ref(n) + " has " + std::to_string(ex.size()) +
                                      " outgoing connections; only IF may branch" + at_line(ex[1].line));
          else
            n.next = ex.front().to;
          break;
      }
    }
    if (starts != 1) {
      error(plan_source_, starts == 0 ? "the plan has no STARTSTATE node" : "the plan has more than one STARTSTATE node");
      out.start = -1;
      return;
    }
    // FINALSTATE must be reachable, or the plan could only end by abort. (Not checked over broken
    // exits: that would only repeat the error above.)
    if (errors_.size() != errors_before) return;
    std::vector<bool> seen(out.nodes.size(), false);
    std::vector<int> todo{out.start};
    bool final_reached = false;
    while (!todo.empty()) {
      const int i = todo.back();
      todo.pop_back();
      if (i < 0 || seen[static_cast<std::size_t>(i)]) continue;
      seen[static_cast<std::size_t>(i)] = true;
      const auto& n = out.nodes[static_cast<std::size_t>(i)];
      if (n.kind == Kind::Final) final_reached = true;
      todo.push_back(n.next);
      todo.push_back(n.next_false);
    }
    if (!final_reached) error(plan_source_, "no FINALSTATE can be reached from STARTSTATE");
  }
};

}  // namespace

std::string type_name(ValueType type) { return std::string(proto::to_string(type)); }

std::string a_type(ValueType type) {
  return (type == ValueType::Integer || type == ValueType::Unknown ? "an " : "a ") + type_name(type);
}

std::optional<proto::Value> convert(const proto::Value& value, proto::ValueType type) {
  if (type == ValueType::Unknown) return value;
  if (value.is_unknown()) return std::nullopt;  // a variable that has no value yet
  switch (type) {
    case ValueType::Integer:
      if (auto i = value.as_int()) return proto::Value(*i);
      return std::nullopt;
    case ValueType::Double:
      if (auto d = value.as_double()) return proto::Value(*d);
      return std::nullopt;
    case ValueType::String: return proto::Value(value.as_string());
    case ValueType::Unknown: break;
  }
  return value;
}

CompileResult compile_plan(const proto::Plan& plan, const Names& extra_variables, const hal::UTaskRegistry& utasks,
                           const WorkTaskSource* worktasks, CompileLimits limits) {
  CompileResult result;
  std::vector<std::string> stack;
  Compiler compiler(utasks, worktasks, limits, result.errors);
  auto compiled = compiler.compile(plan, "", extra_variables, "", stack);
  if (result.errors.empty()) result.plan = std::move(compiled);
  return result;
}

}  // namespace actionpool::engine::detail
