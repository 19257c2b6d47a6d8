#include "plan_graph.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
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
           std::vector<proto::Error>& errors, std::vector<int>& lines, const proto::ValueMap* given)
      : utasks_(utasks), worktasks_(worktasks), limits_(limits), errors_(errors), lines_(lines), given_(given) {}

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
    if (depth_ == 0) check_given(plan, *out);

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
      n.line = node.line;
      out->nodes.push_back(std::move(n));
      defs.push_back(&node);
    }

    // Every variable name a node may read: the declared ones, the caller's, and every variable
    // some node writes (outputs create the variables no Parameter declared, as Unknown).
    Names written;
    for (const auto& node : plan.nodes)
      for (const auto& rv : node.return_values) written.insert(rv.value.empty() ? rv.name : rv.value);
    for (const auto& w : written) out->declare({w, ValueType::Unknown, {}});
    if (depth_ == 0) {
      written_ = &written;
      top_ = out.get();
    }
    for (std::size_t i = 0; i < defs.size(); ++i) {
      if (depth_ == 0) node_line_ = defs[i]->line;
      compile_node(*defs[i], out->nodes[i], *out, stack);
    }
    for (const auto& n : out->nodes)
      if (n.worktask) out->height = std::max(out->height, 1 + n.worktask->height);
    if (depth_ == 0) written_ = nullptr;

    connect(plan, *out, index);
    return out;
  }

 private:
  const hal::UTaskRegistry& utasks_;
  const WorkTaskSource* worktasks_;
  CompileLimits limits_;
  std::vector<proto::Error>& errors_;
  std::vector<int>& lines_;
  const proto::ValueMap* given_;
  int depth_ = 0;       // workTask levels below the top plan being compiled now
  int call_line_ = 0;   // the line of the top-level workTask node whose sub-plan is compiled now
  int node_line_ = 0;   // the line of the top-level node being compiled or connected now
  const Names* written_ = nullptr;         // the top plan's variables that some node writes
  const CompiledPlan* top_ = nullptr;      // the top plan, while its nodes are compiled

  // The value a top-plan variable starts with and keeps (no node writes it), to check it against
  // what a uTask takes before the plan runs; a workTask's come from its caller, so it has none.
  std::optional<proto::Value> constant(std::string_view var) const {
    if (depth_ != 0 || !written_ || written_->count(var)) return std::nullopt;
    if (given_)
      if (auto it = given_->find(var); it != given_->end()) return it->second;
    if (const auto* d = top_->variable(var); d && !d->initial.is_unknown()) return d->initial;
    return std::nullopt;
  }
  std::string path_;
  std::string plan_source_;
  // Every workTask is compiled once, the first time a node calls it; later calls reuse it (its
  // errors were reported at that first call). Without this, four calls per level at depth 10 cost
  // a million compilations.
  struct Compiled {
    std::shared_ptr<const proto::Plan> source;
    std::shared_ptr<const CompiledPlan> plan;
  };
  std::map<std::string, Compiled, std::less<>> compiled_;
  // The depth limit was hit: the plan is refused, so no further workTask is compiled (a compile
  // that hit the limit depends on where it was called from, so it is not kept either).
  bool too_deep_ = false;

  static std::string at_line(int line) { return line > 0 ? " at line " + std::to_string(line) : ""; }

  void error(std::string source, std::string message, Severity severity = Severity::Fatal) {
    lines_.push_back(depth_ > 0 ? call_line_ : line_in(message, node_line_));
    errors_.push_back({std::move(message), severity, std::move(source)});
  }

  // The N of a message ending in " at line N" (at_line), else `otherwise`.
  static int line_in(std::string_view message, int otherwise) {
    const auto at = message.rfind(" at line ");
    if (at == std::string_view::npos) return otherwise;
    int line = 0;
    const char* first = message.data() + at + 9;
    const char* last = message.data() + message.size();
    auto [p, ec] = std::from_chars(first, last, line);
    return ec == std::errc() && p == last ? line : otherwise;
  }

  // What start() is given must fit the declared types (as Execution::begin converts it).
  void check_given(const proto::Plan&, const CompiledPlan& out) {
    if (!given_) return;
    for (const auto& [name, value] : *given_) {
      const auto* decl = out.variable(name);
      if (!decl || convert(value, decl->type)) continue;
      error(plan_source_, "parameter " + name + ": " +
                              (value.is_unknown() ? std::string("no value") : in_quotes(value.as_string())) +
                              " is not " + a_type(decl->type),
            Severity::Recoverable);
    }
  }

  // A number below what the uTask takes (a negative sleepTime), known before the plan runs.
  bool below_minimum(const CompiledNode& n, const proto::Parameter& p, const VariableDecl& decl,
                     const proto::Value& value, const std::string& what) {
    if (!decl.minimum) return false;
    auto d = value.as_double();
    if (!d || *d >= *decl.minimum) return false;
    error(node_source(n), node_ref(n) + ": parameter " + p.name + ": " + what + in_quotes(value.as_string()) +
                              ", below the least value " + proto::Value(*decl.minimum).as_string() + " it takes" +
                              at_line(p.line),
          Severity::Recoverable);  // as the uTask itself would say when it starts
    return true;
  }

  std::string node_source(const CompiledNode& n) const { return path_.empty() ? n.label : path_ + " > " + n.label; }
  static std::string node_ref(const CompiledNode& n) { return "node " + std::to_string(n.id) + " (" + n.name + ")"; }

  void declare_variables(const proto::Plan& plan, CompiledPlan& out, const Names& extra) {
    Names returns;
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
      if (out.variable(p.name)) {
        // One name, one declaration: the loader's rule too (a Parameter and a ReturnValue of one
        // name are refused there).
        if (is_return && !returns.count(p.name))
          error(plan_source_, "plan variable '" + p.name + "' is declared twice (a Parameter and a ReturnValue)" +
                                  at_line(p.line));
        else
          error(plan_source_, std::string(what) + " " + p.name + " is declared twice" + at_line(p.line));
        return;
      }
      out.declare({p.name, p.type, initial});
      if (is_return) {
        returns.insert(p.name);
        out.returns.push_back({p.name, p.type, initial});
      }
    };
    for (const auto& p : plan.parameters) declare(p, "aPlan Parameter", false);
    for (const auto& r : plan.return_values) declare(r, "aPlan ReturnValue", true);
    for (const auto& name : extra) out.declare({name, ValueType::Unknown, {}});
  }

  // "var_a, var_b, ..." (at most eight names), for messages.
  static std::string some_names(const CompiledPlan& plan) {
    std::string out;
    int shown = 0;
    for (const auto& [n, pos] : plan.index) {
      if (shown++ == 8) return out + ", ...";
      out += (out.empty() ? "" : ", ") + n;
    }
    return out.empty() ? "none" : out;
  }

  // `expected`: what the uTask or sub-plan takes, by name; `strict`: unknown names are errors.
  void compile_arguments(const proto::PlanNode& node, CompiledNode& n, const CompiledPlan& variables,
                         const std::vector<VariableDecl>& expected, bool strict, const std::string& takes) {
    Names seen;
    // A workTask may take many Parameters: look them up by name.
    std::map<std::string_view, std::size_t> expected_index;
    if (expected.size() > 8)
      for (std::size_t i = 0; i < expected.size(); ++i) expected_index.emplace(expected[i].name, i);
    auto find_in = [&](const std::map<std::string_view, std::size_t>& idx, std::string_view name) {
      auto it = idx.find(name);
      return it == idx.end() ? expected.end() : expected.begin() + static_cast<std::ptrdiff_t>(it->second);
    };
    for (const auto& p : node.parameters) {
      if (!seen.insert(p.name).second) {
        error(node_source(n), node_ref(n) + ": parameter " + p.name + " is given twice" + at_line(p.line));
        continue;
      }
      Argument a;
      a.name = p.name;
      a.type = p.type;
      auto decl = expected.size() > 8 ? find_in(expected_index, p.name)
                                      : std::find_if(expected.begin(), expected.end(), [&](const auto& e) { return e.name == p.name; });
      if (decl == expected.end()) {
        if (strict) {
          error(node_source(n), node_ref(n) + ": unknown parameter " + p.name + "; it takes " + takes + at_line(p.line));
          continue;
        }
      } else {
        a.expected = decl->type;
      }
      const VariableDecl* takes_decl = decl == expected.end() ? nullptr : &*decl;
      if (variables.variable(p.value)) {
        a.variable = p.value;
        if (auto c = takes_decl && takes_decl->minimum ? constant(p.value) : std::nullopt;
            c && below_minimum(n, p, *takes_decl, *c, "plan variable " + p.value + " is "))
          continue;
      } else {
        // The thesis names plan variables var_<Name>; a String or Unknown literal of that form is a
        // misspelt variable (IF would take the text as true), not text.
        if ((p.type == ValueType::String || p.type == ValueType::Unknown) && p.value.rfind("var_", 0) == 0) {
          error(node_source(n), node_ref(n) + ": parameter " + p.name + ": " + in_quotes(p.value) +
                                    " names no plan variable (variables: " + some_names(variables) + ")" +
                                    at_line(p.line));
          continue;
        }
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
        if (takes_decl && below_minimum(n, p, *takes_decl, *literal, "")) continue;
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
    for (const auto& p : params) out.push_back({p.name, p.type, {}, p.minimum});
    return out;
  }

  void compile_node(const proto::PlanNode& node, CompiledNode& n, const CompiledPlan& variables,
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

  void compile_worktask(const proto::PlanNode& node, CompiledNode& n, const CompiledPlan& variables,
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
    const auto too_deep = [&] {
      too_deep_ = true;
      error(source, node_ref(n) + ": workTasks nested deeper than " + std::to_string(limits_.max_worktask_depth) +
                        at_line(node.line));
    };
    Compiled sub;
    if (auto it = compiled_.find(node.name); it != compiled_.end()) {
      sub = it->second;
      if (!sub.source) return;  // it could not be had; said at its first call
      if (static_cast<int>(stack.size()) + sub.plan->height > limits_.max_worktask_depth) return too_deep();
    } else {
      if (too_deep_) return;
      if (static_cast<int>(stack.size()) >= limits_.max_worktask_depth) return too_deep();
      auto found = worktasks_->find(node.name);
      if (!found.ok()) {
        error(source, node_ref(n) + ": " + found.error().message + at_line(node.line), found.error().severity);
        compiled_.emplace(node.name, Compiled{});
        return;
      }
      sub.source = found.value();
      if (!sub.source) {
        error(source, node_ref(n) + ": workTask " + node.name + " not found" + at_line(node.line));
        compiled_.emplace(node.name, Compiled{});
        return;
      }
      stack.push_back(node.name);
      const std::string saved_path = path_, saved_source = plan_source_;
      if (depth_++ == 0) call_line_ = node.line;
      sub.plan = compile(*sub.source, node.name, {}, source, stack);
      --depth_;
      path_ = saved_path;
      plan_source_ = saved_source;
      stack.pop_back();
      if (!too_deep_) compiled_.emplace(node.name, sub);
    }

    std::vector<VariableDecl> params;
    for (const auto& p : sub.source->parameters) params.push_back({p.name, p.type, {}});
    compile_arguments(node, n, variables, params, true, list_names(params));
    compile_outputs(node, n, sub.plan->returns, true, list_names(sub.plan->returns));
    n.worktask = std::move(sub.plan);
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
      if (depth_ == 0) node_line_ = n.line;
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
    if (depth_ == 0) node_line_ = 0;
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
    if (!final_reached) {
      error(plan_source_, "no FINALSTATE can be reached from STARTSTATE");
      return;
    }
    // And from every node that can be reached, a FINALSTATE must be reachable: a loop with no way
    // out beside a branch that ends would spin for ever once entered.
    std::vector<std::vector<int>> into(out.nodes.size());
    std::vector<int> finals;
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
      const auto& n = out.nodes[i];
      if (n.kind == Kind::Final) finals.push_back(static_cast<int>(i));
      for (int to : {n.next, n.next_false})
        if (to >= 0) into[static_cast<std::size_t>(to)].push_back(static_cast<int>(i));
    }
    std::vector<bool> ends(out.nodes.size(), false);
    while (!finals.empty()) {
      const int i = finals.back();
      finals.pop_back();
      if (ends[static_cast<std::size_t>(i)]) continue;
      ends[static_cast<std::size_t>(i)] = true;
      for (int from : into[static_cast<std::size_t>(i)]) finals.push_back(from);
    }
    constexpr int shown = 5;
    int stuck = 0;
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
      if (!seen[i] || ends[i]) continue;
      if (depth_ == 0) node_line_ = out.nodes[i].line;
      if (stuck++ < shown)
        error(node_source(out.nodes[i]), node_ref(out.nodes[i]) + " cannot reach a FINALSTATE (a loop with no way out)");
    }
    if (depth_ == 0) node_line_ = 0;
    if (stuck > shown)
      error(plan_source_, "and " + std::to_string(stuck - shown) + " more nodes cannot reach a FINALSTATE");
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
      if (auto d = value.as_double(); d && std::isfinite(*d)) return proto::Value(*d);
      return std::nullopt;  // a Double plan value is finite, as a Double literal must be
    case ValueType::String: return proto::Value(value.as_string());
    case ValueType::Unknown: break;
  }
  return value;
}

CompileResult compile_plan(const proto::Plan& plan, const Names& extra_variables, const hal::UTaskRegistry& utasks,
                           const WorkTaskSource* worktasks, CompileLimits limits, const proto::ValueMap* given) {
  CompileResult result;
  std::vector<std::string> stack;
  Compiler compiler(utasks, worktasks, limits, result.errors, result.lines, given);
  auto compiled = compiler.compile(plan, "", extra_variables, "", stack);
  if (result.errors.empty()) result.plan = std::move(compiled);
  return result;
}

}  // namespace actionpool::engine::detail
