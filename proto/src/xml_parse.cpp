// Loading the thesis' XML formats into model.hpp: Task (Table 6.2), Action and EL (Table 6.3,
// Appendix B), aPlan (Table 6.4), plus our optional additions (SPEC §2, proto/XML.md).
#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cstring>
#include <map>
#include <set>

#include "xml_reader.hpp"

namespace actionpool::proto {
namespace xml_detail {

namespace {

constexpr std::array<std::string_view, 10> kResponseCommands = {
    "addAction", "removeAction", "restartAction", "addTask", "removeTask",
    "pauseTask", "resumeTask",   "addEL",         "removeEL", "setPriority"};  // SPEC §1.5

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool is_name(const pugi::xml_node node, const char* name) { return std::strcmp(node.name(), name) == 0; }

// A literal of a declared type (Task parameters, plan variables): must parse when given.
void check_literal(Sink& sink, const Parameter& p, const char* what) {
  if (p.value.empty() || p.type == ValueType::String || p.type == ValueType::Unknown) return;
  if (!Value::parse(p.type, p.value)) {
    sink.error(p.line, std::string("value ") + quote(p.value) + " of " + what + " '" + p.name +
                           "' is not " + (p.type == ValueType::Integer ? "an Integer" : "a Double"));
  }
}

std::string node_label(const PlanNode& n) { return "node " + std::to_string(n.id) + " (" + n.name + ")"; }

void check_plan(const Plan& plan, Sink& sink, int plan_line) {
  std::map<std::string, int> variables;  // plan variable -> line
  for (const auto* list : {&plan.parameters, &plan.return_values}) {
    for (const Parameter& p : *list) {
      if (auto [it, fresh] = variables.emplace(p.name, p.line); !fresh) {
        sink.error(p.line, "plan variable '" + p.name + "' is declared twice (first at line " +
                               std::to_string(it->second) + ")");
      }
    }
  }
  for (const Parameter& p : plan.parameters) check_literal(sink, p, "plan variable");

  std::map<int, const PlanNode*> by_id;
  const PlanNode* start = nullptr;
  int finals = 0;
  for (const PlanNode& n : plan.nodes) {
    if (auto [it, fresh] = by_id.emplace(n.id, &n); !fresh) {
      sink.error(n.line, "SingleTask id " + std::to_string(n.id) + " is used twice (first at line " +
                             std::to_string(it->second->line) + ")");
    }
    if (n.name == "STARTSTATE") {
      if (start) {
        sink.error(n.line, "second STARTSTATE (first at line " + std::to_string(start->line) +
                               "); an aPlan has exactly one");
      } else {
        start = &n;
      }
    }
    if (n.name == "FINALSTATE") ++finals;
    // A numeric uTask parameter that is not a number passes a plan variable by name (Table 6.4).
    for (const Parameter& p : n.parameters) {
      if (p.value.empty() || (p.type != ValueType::Integer && p.type != ValueType::Double)) continue;
      if (!Value::parse(p.type, p.value) && !variables.count(p.value)) {
        sink.error(p.line, "value " + quote(p.value) + " of Parameter '" + p.name + "' of " +
                               node_label(n) + " is neither " +
                               (p.type == ValueType::Integer ? "an Integer" : "a Double") +
                               " nor a plan variable");
      }
    }
    for (const Parameter& r : n.return_values) {
      if (!r.value.empty() && !variables.count(r.value)) {
        sink.warn(r.line, "ReturnValue '" + r.name + "' of " + node_label(n) +
                              " is stored in undeclared plan variable '" + r.value + "'");
      }
    }
  }
  if (!start) sink.error(plan_line, "aPlan has no STARTSTATE node");
  if (finals == 0) sink.error(plan_line, "aPlan has no FINALSTATE node");

  std::map<std::pair<int, int>, int> exits;  // (node, FromPos) -> line
  std::map<int, std::vector<int>> next;
  for (const Connection& c : plan.connections) {
    const auto from = by_id.find(c.from);
    const auto to = by_id.find(c.to);
    if (from == by_id.end()) {
      sink.error(c.line, "<Connect> From=\"" + std::to_string(c.from) + "\": no SingleTask has id " +
                             std::to_string(c.from));
    }
    if (to == by_id.end()) {
      sink.error(c.line, "<Connect> To=\"" + std::to_string(c.to) + "\": no SingleTask has id " +
                             std::to_string(c.to));
    }
    if (from == by_id.end() || to == by_id.end()) continue;
    if (auto [it, fresh] = exits.emplace(std::pair{c.from, c.from_pos}, c.line); !fresh) {
      sink.error(c.line, node_label(*from->second) + " has two connections leaving by FromPos " +
                             std::to_string(c.from_pos) + " (first at line " +
                             std::to_string(it->second) + ")");
    }
    next[c.from].push_back(c.to);
    const PlanNode& n = *from->second;
    if (n.name == "IF") {
      if (c.from_pos != 2 && c.from_pos != 3) {
        sink.error(c.line, node_label(n) + " leaves by FromPos 2 (true) or 3 (false), got " +
                               std::to_string(c.from_pos));
      }
    } else if (n.name == "FINALSTATE") {
      sink.warn(c.line, node_label(n) + " has an outgoing connection; it is never followed");
    } else if (c.from_pos != 3) {
      sink.warn(c.line, node_label(n) + " leaves by FromPos " + std::to_string(c.from_pos) +
                            "; only IF has more than one exit, ordinary nodes leave by 3");
    }
  }
  for (const PlanNode& n : plan.nodes) {
    if (n.name == "IF") {
      for (int pos : {2, 3}) {
        if (!exits.count({n.id, pos})) {
          sink.error(n.line, node_label(n) + " needs both exits, FromPos 2 (true) and FromPos 3 "
                             "(false); FromPos " + std::to_string(pos) + " is missing");
        }
      }
    } else if (n.name != "FINALSTATE" && !next.count(n.id)) {
      sink.warn(n.line, node_label(n) + " has no outgoing connection; the aPlan cannot go on from it");
    }
  }
  if (start) {  // unreachable nodes are dead code, most likely a missing <Connect>
    std::set<int> seen{start->id};
    std::vector<int> todo{start->id};
    while (!todo.empty()) {
      const int id = todo.back();
      todo.pop_back();
      for (int to : next[id]) {
        if (seen.insert(to).second) todo.push_back(to);
      }
    }
    for (const PlanNode& n : plan.nodes) {
      if (!seen.count(n.id)) sink.warn(n.line, node_label(n) + " is not reachable from STARTSTATE");
    }
  }
}

Connection read_connect(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  Connection c;
  c.line = e.line();
  c.from = e.integer("From", true).value_or(-1);
  c.from_pos = e.integer("FromPos").value_or(3);
  c.to = e.integer("To", true).value_or(-1);
  c.to_pos = e.integer("ToPos").value_or(1);
  e.children({});
  return c;
}

PlanNode read_node(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  PlanNode n;
  n.line = e.line();
  n.name = e.text("name", true);
  if (e.has("name") && n.name.empty()) e.error("name", "<SingleTask> needs a non-empty 'name'");
  n.category = e.text("category");
  n.id = e.integer("id", true).value_or(-1);
  n.priority = e.text("priority");
  n.description = e.text("description");
  for (pugi::xml_node child : e.children({"Parameter", "ReturnValue", "Block"})) {
    if (is_name(child, "Parameter")) {
      n.parameters.push_back(read_parameter(doc, sink, child));
    } else if (is_name(child, "ReturnValue")) {
      n.return_values.push_back(read_parameter(doc, sink, child));
    } else if (n.block) {
      sink.error(doc.line_of(child), "<SingleTask> has more than one <Block>");
    } else {
      n.block = read_block(doc, sink, child);
    }
  }
  return n;
}

Response read_response(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  Response r;
  r.line = e.line();
  r.command = e.text("command", true);
  r.filename = e.text("filename");
  r.pool = e.text("pool");
  r.action_id = e.id("actionID");
  r.task_id = e.id("taskID");
  r.el_id = e.integer("EL_ID");
  r.priority = e.number("priority");
  e.children({});
  if (e.has("command")) {
    if (std::find(kResponseCommands.begin(), kResponseCommands.end(), r.command) ==
        kResponseCommands.end()) {
      e.error("command", "unknown RESPONSE command " + quote(r.command) +
                             "; known: addAction, removeAction, restartAction, addTask, removeTask, "
                             "pauseTask, resumeTask, addEL, removeEL, setPriority");
    } else if ((r.command == "addAction" || r.command == "addTask" || r.command == "addEL") &&
               r.filename.empty()) {
      e.error(nullptr, "RESPONSE command " + r.command + " needs 'filename' (what to add)");
    } else if (r.command == "setPriority" && !r.priority) {
      e.error(nullptr, "RESPONSE command setPriority needs 'priority'");
    }
  }
  return r;
}

ElInteraction read_interaction(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  ElInteraction in;
  in.line = e.line();
  in.kind = is_name(node, "ADD") ? ElInteraction::Kind::Add : ElInteraction::Kind::Remove;
  in.task_id = e.id("taskID");
  in.action_id = e.id("actionID");
  in.el_id = e.integer("EL_ID", true).value_or(0);
  if (in.kind == ElInteraction::Kind::Add) {
    in.filename = e.text("filename");
    for (pugi::xml_node child : e.children({"ELheader"})) {
      if (in.header) {
        sink.error(doc.line_of(child), "<ADD> has more than one <ELheader>");
      } else {
        in.header = read_el(doc, sink, child);
        if (in.header) in.header->source_file = sink.file();
      }
    }
    if (in.filename.empty() && !in.header && !node.child("ELheader")) {
      e.error(nullptr, "<ADD> needs 'filename' (an EL file) or an inline <ELheader>");
    }
  } else {
    e.children({});
  }
  return in;
}

std::vector<ElInteraction> read_interactions(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  std::vector<ElInteraction> out;
  for (pugi::xml_node child : e.children({"ADD", "RM"})) out.push_back(read_interaction(doc, sink, child));
  return out;
}

std::optional<RemoteKind> parse_remote(std::string_view text) {
  const std::string t = lower(text);
  if (t.empty()) return RemoteKind::None;
  if (t == "unmonitored") return RemoteKind::Unmonitored;
  if (t == "monitored") return RemoteKind::Monitored;
  if (t == "mutual") return RemoteKind::Mutual;
  return std::nullopt;
}

TaskEntry read_entry(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  TaskEntry entry;
  entry.line = e.line();
  entry.filename = e.text("filename");
  entry.order = e.integer("order", true).value_or(0);
  entry.wall = e.flag("wall", false);
  entry.last = e.flag("last", false);
  entry.pool = e.optional_text("pool");
  const std::string remote = e.text("remote");
  if (auto kind = parse_remote(remote)) {
    entry.remote = *kind;
  } else {
    e.error("remote", "attribute 'remote' of <Action> must be unmonitored, monitored or mutual, got " +
                          quote(remote));
  }
  for (pugi::xml_node child : e.children({"Parameter"})) {
    entry.parameters.push_back(read_parameter(doc, sink, child));
    check_literal(sink, entry.parameters.back(), "Parameter");
  }
  if (entry.filename.empty() && !entry.wall && !entry.last) {
    e.warn(nullptr, "<Action> entry names no Action file and is neither wall nor last; it does nothing");
  }
  return entry;
}

TargetRef read_target(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  TargetRef t;
  t.line = e.line();
  t.id = e.id("id", true).value_or(0);
  t.name = e.text("name");
  t.description = e.text("description");
  e.children({});
  return t;
}

}  // namespace

Parameter read_parameter(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  Parameter p;
  p.line = e.line();
  p.type = e.value_type("type").value_or(ValueType::Unknown);
  p.value = e.text("value");
  p.name = e.text("name", true);
  if (e.has("name") && p.name.empty()) e.error("name", e.tag() + " needs a non-empty 'name'");
  p.description = e.text("description");
  e.children({});
  return p;
}

std::optional<Block> read_block(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  Block b;
  b.ui_block_type = e.text("uiBlockType");
  b.ui_pos_x = e.number("uiPosX").value_or(0);
  b.ui_pos_y = e.number("uiPosY").value_or(0);
  b.init_text = e.text("InitText");
  b.exe_text = e.text("ExeText");
  b.end_text = e.text("EndText");
  b.error_text = e.text("ErrorText");
  e.children({});
  return b;
}

std::optional<Plan> read_plan(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  Plan plan;
  for (pugi::xml_node child :
       e.children({"Parameter", "ReturnValue", "Block", "SingleTask", "Connections"})) {
    if (is_name(child, "Parameter")) {
      plan.parameters.push_back(read_parameter(doc, sink, child));
    } else if (is_name(child, "ReturnValue")) {
      plan.return_values.push_back(read_parameter(doc, sink, child));
    } else if (is_name(child, "Block")) {
      if (plan.block) {
        sink.error(doc.line_of(child), "<Plan> has more than one <Block>");
      } else {
        plan.block = read_block(doc, sink, child);
      }
    } else if (is_name(child, "SingleTask")) {
      plan.nodes.push_back(read_node(doc, sink, child));
    } else {
      Element connections(doc, sink, child);
      for (pugi::xml_node c : connections.children({"Connect"})) {
        plan.connections.push_back(read_connect(doc, sink, c));
      }
    }
  }
  check_plan(plan, sink, e.line());
  return plan;
}

std::optional<ElDef> read_el(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  ElDef el;
  el.line = e.line();
  el.threshold = e.number("threshold", true).value_or(0);
  el.object_id = e.id("objectID");
  el.exe_filename = e.text("exeFilename", true);
  if (e.has("exeFilename") && el.exe_filename.empty()) {
    e.error("exeFilename", "<ELheader> needs a non-empty 'exeFilename' (the EL kind)");
  }
  el.description = e.text("description");
  const std::string type = lower(e.text("type"));
  if (type == "below") {
    el.type = TriggerType::Below;
  } else if (!type.empty() && type != "above") {
    e.error("type", "attribute 'type' of <ELheader> must be above or below, got " +
                        quote(e.text("type")));
  }
  el.rate_hz = e.number("rate_hz");
  if (el.rate_hz && *el.rate_hz <= 0) {
    e.error("rate_hz", "attribute 'rate_hz' of <ELheader> must be positive, got " +
                           quote(e.text("rate_hz")));
  }
  for (pugi::xml_node child : e.children({"RESPONSE"})) {
    el.responses.push_back(read_response(doc, sink, child));
  }
  return el;
}

namespace {

std::optional<Action> read_action(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  Action a;
  a.line = e.line();
  a.source_file = sink.file();
  a.name = e.text("name", true);
  if (e.has("name") && a.name.empty()) e.error("name", "<Action> needs a non-empty 'name'");
  a.object_id = e.id("objectID");
  a.id = e.id("id");
  a.task_id = e.id("taskID");
  a.priority = e.number("priority");
  a.location = e.number_list("location");
  a.sigma = e.number_list("sigma");
  if (std::any_of(a.sigma.begin(), a.sigma.end(), [](double s) { return s < 0; })) {
    e.error("sigma", "attribute 'sigma' of <Action> must not be negative, got " + quote(e.text("sigma")));
  }
  if (!a.sigma.empty() && !a.location.empty() && a.sigma.size() != a.location.size()) {
    e.warn("sigma", "'sigma' has " + std::to_string(a.sigma.size()) + " values but 'location' has " +
                        std::to_string(a.location.size()));
  }
  if (auto lambda = e.number("lambda")) {
    if (*lambda <= 0 || *lambda > 1) {
      e.error("lambda", "attribute 'lambda' of <Action> (the update weight) must be in (0, 1], got " +
                            quote(e.text("lambda")));
    } else {
      a.lambda = *lambda;
    }
  }
  if (e.has("time")) {
    const std::vector<double> time = e.number_list("time");
    if (time.size() > 2 || std::any_of(time.begin(), time.end(), [](double t) { return t < 0; })) {
      e.error("time", "attribute 'time' of <Action> must be \"mean, variance\" (not negative), got " +
                          quote(e.text("time")));
    } else {
      if (!time.empty()) a.time_mean = time[0];
      if (time.size() == 2) a.time_var = time[1];
    }
  }
  a.description = e.text("description");
  a.version = e.text("version");
  a.pool = e.optional_text("pool");
  bool have_start = false, have_final = false, have_plan = false;
  for (pugi::xml_node child : e.children({"ELstart", "ELfinal", "Plan"})) {
    bool& seen = is_name(child, "ELstart") ? have_start : is_name(child, "ELfinal") ? have_final : have_plan;
    if (seen) {
      sink.error(doc.line_of(child), std::string("<Action> has more than one <") + child.name() + ">");
      continue;
    }
    seen = true;
    if (is_name(child, "ELstart")) {
      a.el_start = read_interactions(doc, sink, child);
    } else if (is_name(child, "ELfinal")) {
      a.el_final = read_interactions(doc, sink, child);
    } else if (auto plan = read_plan(doc, sink, child)) {
      a.plan = std::move(*plan);
    }
  }
  if (!have_plan) e.error(nullptr, "<Action> has no <Plan> (its aPlan)");
  return a;
}

std::optional<Task> read_task(const ParsedXml& doc, Sink& sink, pugi::xml_node node) {
  Element e(doc, sink, node);
  Task t;
  t.line = e.line();
  t.source_file = sink.file();
  t.name = e.text("name", true);
  if (e.has("name") && t.name.empty()) e.error("name", "<Task> needs a non-empty 'name'");
  t.id = e.id("id");
  t.priority = e.number("priority").value_or(0);
  t.permanent = e.flag("permanent", false);
  t.replay = e.flag("replay", false);
  t.description = e.text("description");
  for (pugi::xml_node child : e.children({"Target", "Action", "Parameter"})) {
    if (is_name(child, "Target")) {
      t.targets.push_back(read_target(doc, sink, child));
    } else if (is_name(child, "Action")) {
      t.entries.push_back(read_entry(doc, sink, child));
    } else {
      t.parameters.push_back(read_parameter(doc, sink, child));
      check_literal(sink, t.parameters.back(), "Parameter");
    }
  }
  if (t.entries.empty()) {
    e.error(nullptr, "<Task> has no <Action> entries (its tPlan is empty)");
  } else if (std::none_of(t.entries.begin(), t.entries.end(),
                          [](const TaskEntry& x) { return !x.filename.empty(); })) {
    e.error(nullptr, "none of the <Action> entries of <Task> names an Action file");
  }
  for (std::size_t i = 1; i < t.entries.size() && !sink.had_errors(); ++i) {
    if (t.entries[i].order < t.entries[i - 1].order) {
      sink.warn(t.entries[i].line, "order " + std::to_string(t.entries[i].order) +
                                       " comes after order " + std::to_string(t.entries[i - 1].order) +
                                       "; entries are added in the order they are written");
    }
    if (t.entries[i - 1].last) {
      sink.warn(t.entries[i].line, "this entry comes after an entry with last=\"1\" and is never reached");
      break;
    }
  }
  return t;
}

const char* root_name_of(std::size_t index) {
  static constexpr std::array<const char*, 4> names = {"Task", "Action", "ELheader", "Plan"};
  return names[index];
}

// Parses text and reads the root element as document kind `index` of Document, or any kind
// when index is npos.
Loaded<Document> parse_any(std::string_view xml, const std::string& label, std::size_t index) {
  Loaded<Document> out;
  Sink sink(label, out.diagnostics);
  const auto doc = ParsedXml::parse(xml, sink);
  if (!doc) return out;
  const pugi::xml_node root = doc->root();
  std::size_t kind = 0;
  while (kind < std::variant_size_v<Document> && std::strcmp(root.name(), root_name_of(kind)) != 0) ++kind;
  if (kind == std::variant_size_v<Document> || (index != std::string::npos && kind != index)) {
    const std::string expected = index != std::string::npos
                                     ? std::string("<") + root_name_of(index) + ">"
                                     : "<Task>, <Action>, <ELheader> or <Plan>";
    sink.error(doc->line_of(root),
               std::string("root element is <") + root.name() + ">, expected " + expected);
    return out;
  }
  std::optional<Document> value;
  switch (kind) {
    case 0:
      if (auto t = read_task(*doc, sink, root)) value.emplace(std::move(*t));
      break;
    case 1:
      if (auto a = read_action(*doc, sink, root)) value.emplace(std::move(*a));
      break;
    case 2:
      if (auto el = read_el(*doc, sink, root)) {
        el->source_file = label;
        value.emplace(std::move(*el));
      }
      break;
    default:
      if (auto p = read_plan(*doc, sink, root)) value.emplace(std::move(*p));
      break;
  }
  // Element readers report unknown attributes when they finish; list everything in file order.
  std::stable_sort(out.diagnostics.items.begin(), out.diagnostics.items.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     const auto key = [](int line) { return line > 0 ? line : INT_MAX; };
                     return key(a.line) < key(b.line);
                   });
  if (!out.diagnostics.has_errors()) out.value = std::move(value);
  return out;
}

template <class T>
Loaded<T> parse_as(std::string_view xml, const std::string& label) {
  constexpr std::size_t index = std::is_same_v<T, Task>     ? 0
                                : std::is_same_v<T, Action> ? 1
                                : std::is_same_v<T, ElDef>  ? 2
                                                            : 3;
  Loaded<Document> any = parse_any(xml, label, index);
  Loaded<T> out;
  out.diagnostics = std::move(any.diagnostics);
  if (any.value) out.value = std::get<T>(std::move(*any.value));
  return out;
}

template <class T>
Loaded<T> load_as(const std::filesystem::path& file) {
  const std::string label = file.string();
  Loaded<T> out;
  Sink sink(label, out.diagnostics);
  const auto text = read_file(file, sink);
  if (!text) return out;
  if constexpr (std::is_same_v<T, Document>) {
    return parse_any(*text, label, std::string::npos);
  } else {
    return parse_as<T>(*text, label);
  }
}

}  // namespace
}  // namespace xml_detail

Loaded<Task> parse_task(std::string_view xml, const std::string& file_label) {
  return xml_detail::parse_as<Task>(xml, file_label);
}
Loaded<Action> parse_action(std::string_view xml, const std::string& file_label) {
  return xml_detail::parse_as<Action>(xml, file_label);
}
Loaded<ElDef> parse_el(std::string_view xml, const std::string& file_label) {
  return xml_detail::parse_as<ElDef>(xml, file_label);
}
Loaded<Plan> parse_plan(std::string_view xml, const std::string& file_label) {
  return xml_detail::parse_as<Plan>(xml, file_label);
}
Loaded<Document> parse_document(std::string_view xml, const std::string& file_label) {
  return xml_detail::parse_any(xml, file_label, std::string::npos);
}

Loaded<Task> load_task(const std::filesystem::path& file) { return xml_detail::load_as<Task>(file); }
Loaded<Action> load_action(const std::filesystem::path& file) { return xml_detail::load_as<Action>(file); }
Loaded<ElDef> load_el(const std::filesystem::path& file) { return xml_detail::load_as<ElDef>(file); }
Loaded<Plan> load_plan(const std::filesystem::path& file) { return xml_detail::load_as<Plan>(file); }
Loaded<Document> load_document(const std::filesystem::path& file) {
  return xml_detail::load_as<Document>(file);
}

}  // namespace actionpool::proto
