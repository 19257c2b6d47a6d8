// Saving the model in the thesis' formats ("the same file format is used to save and resume the
// state of the AP", §6.2.1). Undefined ids become empty attributes; our additions appear only
// when set, so a file without them stays a file the thesis' system reads.
#include <charconv>
#include <sstream>

#include "xml_reader.hpp"

namespace actionpool::proto {

namespace {

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, r.ptr);
}

std::string id(const std::optional<Id>& v) { return v ? std::to_string(*v) : std::string(); }

std::string list(const std::vector<double>& values) {
  std::string out;
  for (double v : values) {
    if (!out.empty()) out += ", ";
    out += num(v);
  }
  return out;
}

void set(pugi::xml_node node, const char* name, const std::string& value) {
  node.append_attribute(name).set_value(value.c_str());
}

void write_parameter(pugi::xml_node parent, const char* tag, const Parameter& p) {
  pugi::xml_node n = parent.append_child(tag);
  set(n, "type", std::string(to_string(p.type)));
  set(n, "value", p.value);
  set(n, "name", p.name);
  set(n, "description", p.description);
}

void write_block(pugi::xml_node parent, const Block& b) {
  pugi::xml_node n = parent.append_child("Block");
  set(n, "uiBlockType", b.ui_block_type);
  set(n, "uiPosX", num(b.ui_pos_x));
  set(n, "uiPosY", num(b.ui_pos_y));
  set(n, "InitText", b.init_text);
  set(n, "ExeText", b.exe_text);
  set(n, "EndText", b.end_text);
  set(n, "ErrorText", b.error_text);
}

void write_plan(pugi::xml_node n, const Plan& plan) {
  for (const Parameter& p : plan.parameters) write_parameter(n, "Parameter", p);
  for (const Parameter& p : plan.return_values) write_parameter(n, "ReturnValue", p);
  if (plan.block) write_block(n, *plan.block);
  for (const PlanNode& node : plan.nodes) {
    pugi::xml_node s = n.append_child("SingleTask");
    set(s, "name", node.name);
    set(s, "category", node.category);
    set(s, "id", std::to_string(node.id));
    set(s, "priority", node.priority);
    set(s, "description", node.description);
    for (const Parameter& p : node.parameters) write_parameter(s, "Parameter", p);
    for (const Parameter& p : node.return_values) write_parameter(s, "ReturnValue", p);
    if (node.block) write_block(s, *node.block);
  }
  pugi::xml_node connections = n.append_child("Connections");
  for (const Connection& c : plan.connections) {
    pugi::xml_node k = connections.append_child("Connect");
    set(k, "From", std::to_string(c.from));
    set(k, "FromPos", std::to_string(c.from_pos));
    set(k, "To", std::to_string(c.to));
    set(k, "ToPos", std::to_string(c.to_pos));
  }
}

void write_el(pugi::xml_node n, const ElDef& el) {
  set(n, "threshold", num(el.threshold));
  set(n, "objectID", id(el.object_id));
  set(n, "exeFilename", el.exe_filename);
  set(n, "description", el.description);
  if (el.type == TriggerType::Below) set(n, "type", "below");
  if (el.rate_hz) set(n, "rate_hz", num(*el.rate_hz));
  for (const Response& r : el.responses) {
    pugi::xml_node k = n.append_child("RESPONSE");
    set(k, "command", r.command);
    set(k, "filename", r.filename);
    set(k, "pool", r.pool);
    set(k, "actionID", id(r.action_id));
    if (r.task_id) set(k, "taskID", id(r.task_id));
    if (r.el_id) set(k, "EL_ID", std::to_string(*r.el_id));
    if (r.priority) set(k, "priority", num(*r.priority));
  }
}

void write_interactions(pugi::xml_node parent, const char* tag, const std::vector<ElInteraction>& list) {
  if (list.empty()) return;
  pugi::xml_node n = parent.append_child(tag);
  for (const ElInteraction& in : list) {
    const bool add = in.kind == ElInteraction::Kind::Add;
    pugi::xml_node k = n.append_child(add ? "ADD" : "RM");
    set(k, "taskID", id(in.task_id));
    set(k, "actionID", id(in.action_id));
    set(k, "EL_ID", std::to_string(in.el_id));
    if (add && !in.filename.empty()) set(k, "filename", in.filename);
    // A header resolved from `filename` is written inline too: a saved pool state must not
    // depend on the library files still being the same when it is resumed.
    if (add && in.header) write_el(k.append_child("ELheader"), *in.header);
  }
}

void write_action(pugi::xml_node n, const Action& a) {
  set(n, "name", a.name);
  set(n, "objectID", id(a.object_id));
  set(n, "id", id(a.id));
  set(n, "taskID", id(a.task_id));
  set(n, "priority", a.priority ? num(*a.priority) : std::string());
  if (!a.location.empty()) set(n, "location", list(a.location));
  if (!a.sigma.empty()) set(n, "sigma", list(a.sigma));
  set(n, "lambda", num(a.lambda));
  set(n, "time", num(a.time_mean) + ", " + num(a.time_var));
  set(n, "description", a.description);
  set(n, "version", a.version);
  if (a.pool) set(n, "pool", *a.pool);
  write_interactions(n, "ELstart", a.el_start);
  write_interactions(n, "ELfinal", a.el_final);
  write_plan(n.append_child("Plan"), a.plan);
}

std::string_view remote_name(RemoteKind kind) {
  switch (kind) {
    case RemoteKind::Unmonitored: return "unmonitored";
    case RemoteKind::Monitored: return "monitored";
    case RemoteKind::Mutual: return "mutual";
    case RemoteKind::None: break;
  }
  return "";
}

void write_task(pugi::xml_node n, const Task& t) {
  set(n, "name", t.name);
  set(n, "id", id(t.id));
  set(n, "priority", num(t.priority));
  set(n, "permanent", t.permanent ? "1" : "0");
  set(n, "replay", t.replay ? "1" : "0");
  set(n, "description", t.description);
  for (const TargetRef& target : t.targets) {
    pugi::xml_node k = n.append_child("Target");
    set(k, "id", std::to_string(target.id));
    set(k, "name", target.name);
    set(k, "description", target.description);
  }
  for (const Parameter& p : t.parameters) write_parameter(n, "Parameter", p);
  for (const TaskEntry& e : t.entries) {
    pugi::xml_node k = n.append_child("Action");
    set(k, "filename", e.filename);
    set(k, "order", std::to_string(e.order));
    set(k, "wall", e.wall ? "1" : "0");
    set(k, "last", e.last ? "1" : "0");
    if (e.pool) set(k, "pool", *e.pool);
    if (e.remote != RemoteKind::None) set(k, "remote", std::string(remote_name(e.remote)));
    for (const Parameter& p : e.parameters) write_parameter(k, "Parameter", p);
  }
}

template <class Fn>
std::string save_with(const char* root, Fn write) {
  pugi::xml_document doc;
  write(doc.append_child(root));
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_indent | pugi::format_no_declaration, pugi::encoding_utf8);
  return out.str();
}

}  // namespace

std::string save_task(const Task& task) {
  return save_with("Task", [&](pugi::xml_node n) { write_task(n, task); });
}
std::string save_action(const Action& action) {
  return save_with("Action", [&](pugi::xml_node n) { write_action(n, action); });
}
std::string save_el(const ElDef& el) {
  return save_with("ELheader", [&](pugi::xml_node n) { write_el(n, el); });
}
std::string save_plan(const Plan& plan) {
  return save_with("Plan", [&](pugi::xml_node n) { write_plan(n, plan); });
}

}  // namespace actionpool::proto
