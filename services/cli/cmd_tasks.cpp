// actionpool tasks start|list|show|pause|resume|remove, actions add|remove|list: the pools'
// Tasks and Actions over the wire (pool.* requests, proto/wire/pool.hpp).
#include <string>

#include "actionpool/cli/client.hpp"
#include "actionpool/proto/wire/pool.hpp"

namespace {

using namespace actionpool;
namespace wp = proto::wire::pool;
using cli::Session;

const std::string kTasksUsage = std::string(
    "usage: actionpool tasks start NAME [--pool P] [--priority X] [--param k=v]... [--target name=id]...\n"
    "       actionpool tasks list [--pool P]\n"
    "       actionpool tasks show ID [--pool P]\n"
    "       actionpool tasks pause|resume|remove ID [--pool P]\n"
    "\n"
    "Starts a Task of the robot's library in a pool (default: base), lists the Tasks of every pool\n"
    "(or one), shows one with its Actions, pauses (its running Action is aborted), resumes or\n"
    "removes one (with its Actions and ELs). --param overrides a Task/Action parameter (numbers\n"
    "stay numbers); --target names a target object by its world-model id.\n"
    "\n") + std::string(cli::kClientOptionsUsage);

const std::string kActionsUsage = std::string(
    "usage: actionpool actions add NAME [--pool P] [--task ID] [--priority X] [--param k=v]...\n"
    "       actionpool actions remove ID [--pool P]\n"
    "       actionpool actions list [--pool P]\n"
    "\n"
    "Adds a single Action of the library (in a Task of its own, or to Task ID), removes one, or\n"
    "lists the Actions of every pool (or one) with the terms of their latest selection.\n"
    "\n") + std::string(cli::kClientOptionsUsage);

struct Parsed {
  std::vector<std::string> positional;
  std::optional<std::string> pool;
  std::optional<double> priority;
  std::optional<proto::Id> task;
  proto::ValueMap params;
  std::vector<proto::wire::TargetInfo> targets;
};

// Returns an error message, or "" when the options parsed.
std::string parse(const std::vector<std::string>& a, Parsed& p) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string& k = a[i];
    if (k.rfind("--", 0) != 0) {
      p.positional.push_back(k);
      continue;
    }
    if (i + 1 == a.size()) return k + " needs a value";
    const std::string& v = a[++i];
    if (k == "--pool") {
      p.pool = v;
    } else if (k == "--priority") {
      auto x = cli::parse_number(v);
      if (!x) return "--priority needs a number, got '" + v + "'";
      p.priority = *x;
    } else if (k == "--task") {
      auto x = cli::parse_id(v);
      if (!x || *x == 0) return "--task needs a Task id, got '" + v + "'";
      p.task = *x;
    } else if (k == "--param") {
      auto kv = cli::parse_param(v);
      if (!kv) return "--param needs name=value, got '" + v + "'";
      p.params[kv->first] = kv->second;
    } else if (k == "--target") {
      const auto eq = v.find('=');
      auto id = eq == std::string::npos ? std::nullopt : cli::parse_id(v.substr(eq + 1));
      if (!id) return "--target needs name=id (a world-model object id), got '" + v + "'";
      p.targets.push_back({*id, v.substr(0, eq)});
    } else {
      return "unknown option '" + k + "'";
    }
  }
  return "";
}

std::string node_of(const std::string& pool) { return wp::node_of(pool); }

std::string error_text(const std::optional<proto::wire::ErrorInfo>& e) {
  return e ? std::string(proto::to_string(e->code)) + ": " + e->message : "";
}

std::string join_ids(const std::vector<proto::Id>& ids) {
  std::string s;
  for (auto id : ids) s += (s.empty() ? "" : ",") + std::to_string(id);
  return s;
}

proto::Result<std::vector<std::string>> pools_of(Session& s, const Parsed& p) {
  if (p.pool) return std::vector<std::string>{*p.pool};
  return s.pools();
}

int tasks_list(Session& s, const Parsed& p) {
  cli::Table t({"POOL", "TASK", "NAME", "STATUS", "PRIORITY", "ACTIONS", "ELS", "ERROR"});
  proto::wire::Json all = proto::wire::Json::array();
  auto pools = pools_of(s, p);
  if (!pools.ok()) return s.fail(pools.error());
  for (const auto& pool : pools.value()) {
    auto r = s.call(node_of(pool), wp::ListTasks{});
    if (!r.ok()) return s.fail(r.error());
    for (const auto& task : r.value().tasks) {
      auto j = proto::wire::encode(task);
      j["pool"] = pool;
      all.push_back(j);
      std::string els;
      for (auto e : task.els) els += (els.empty() ? "" : ",") + std::to_string(e);
      t.row({pool, std::to_string(task.id), task.name + (task.focused ? " *" : ""), task.status, cli::num(task.priority),
             join_ids(task.actions), els, error_text(task.error)});
    }
  }
  if (s.options().json) s.print_json({{"tasks", all}});
  else if (t.empty()) s.out() << "no Tasks (start one: actionpool tasks start NAME)\n";
  else t.print(s.out());
  return cli::kExitOk;
}

void action_row(cli::Table& t, const std::string& pool, const wp::ActionInfo& a) {
  t.row({pool, std::to_string(a.id), std::to_string(a.task), a.name, a.status, cli::num(a.priority),
         a.terms ? cli::num(a.terms->lambda, 4) : "", a.terms ? cli::num(a.terms->t_r) : "",
         a.remote_pool.empty() ? "" : std::string(proto::wire::enum_name(a.remote)) + "→" + a.remote_pool});
}
const std::vector<std::string> kActionHeaders{"POOL", "ACTION", "TASK", "NAME", "STATUS", "PRIORITY", "LAMBDA", "T_R", "REMOTE"};

int tasks_show(Session& s, const Parsed& p, proto::Id id) {
  const std::string pool = p.pool.value_or("base");
  auto task = s.call(node_of(pool), wp::GetTask{{id}});
  if (!task.ok()) return s.fail(task.error());
  auto actions = s.call(node_of(pool), wp::ListActions{});
  if (!actions.ok()) return s.fail(actions.error());
  const auto& k = task.value();
  if (s.options().json) {
    auto j = proto::wire::encode(k);
    j["pool"] = pool;
    j["action_details"] = proto::wire::Json::array();
    for (const auto& a : actions.value().actions)
      if (a.task == id) j["action_details"].push_back(proto::wire::encode(a));
    s.print_json(j);
    return cli::kExitOk;
  }
  auto& o = s.out();
  o << "Task " << k.id << " " << k.name << " in pool " << pool << ": " << k.status << ", priority " << cli::num(k.priority)
    << (k.focused ? ", focused" : "") << (k.placeholder ? ", single Action" : "") << "\n";
  o << "  set " << k.set << ", cycles " << k.cycles << ", ELs " << k.els.size() << "\n";
  if (k.error) o << "  error: " << error_text(k.error) << "\n";
  cli::Table t(kActionHeaders);
  for (const auto& a : actions.value().actions)
    if (a.task == id) action_row(t, pool, a);
  if (!t.empty()) t.print(o);
  return cli::kExitOk;
}

int done(Session& s, const std::string& what) {
  if (s.options().json) s.print_json({{"ok", true}});
  else s.out() << what << "\n";
  return cli::kExitOk;
}

int tasks(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  cli::ClientOptions co;
  auto rest = cli::take_client_options(args, co);
  if (!rest.ok()) return cli::usage_error(err, "tasks", rest.error().message, kTasksUsage);
  const auto& a = rest.value();
  if (a.empty() || a[0] == "--help" || a[0] == "-h" || a[0] == "help") {
    (a.empty() ? err : out) << kTasksUsage;
    return a.empty() ? cli::kExitUsage : cli::kExitOk;
  }
  Parsed p;
  if (auto e = parse({a.begin() + 1, a.end()}, p); !e.empty()) return cli::usage_error(err, "tasks", e, kTasksUsage);
  Session s(co, out, err);
  const std::string& verb = a[0];
  if (verb == "list") {
    if (!p.positional.empty()) return cli::usage_error(err, "tasks", "list takes no arguments", kTasksUsage);
    return tasks_list(s, p);
  }
  if (verb == "start") {
    if (p.positional.size() != 1) return cli::usage_error(err, "tasks", "start needs one Task NAME", kTasksUsage);
    const std::string pool = p.pool.value_or("base");
    wp::AddTask req;
    req.name = p.positional[0];
    req.priority = p.priority;
    req.params = p.params;
    req.targets = p.targets;
    auto r = s.call(node_of(pool), req);
    if (!r.ok()) return s.fail(r.error());
    if (co.json) s.print_json({{"task", r.value().task}, {"pool", pool}});
    else out << "started Task " << r.value().task << " (" << p.positional[0] << ") in pool " << pool << "\n";
    return cli::kExitOk;
  }
  if (verb == "show" || verb == "pause" || verb == "resume" || verb == "remove") {
    if (p.positional.size() != 1) return cli::usage_error(err, "tasks", verb + " needs one Task ID", kTasksUsage);
    auto id = cli::parse_id(p.positional[0]);
    if (!id || *id == 0) return cli::usage_error(err, "tasks", "'" + p.positional[0] + "' is not a Task id", kTasksUsage);
    if (verb == "show") return tasks_show(s, p, *id);
    const std::string pool = p.pool.value_or("base");
    proto::Result<proto::wire::Empty> r = proto::wire::Empty{};
    if (verb == "pause") r = s.call(node_of(pool), wp::PauseTask{{*id}});
    else if (verb == "resume") r = s.call(node_of(pool), wp::ResumeTask{{*id}});
    else r = s.call(node_of(pool), wp::RemoveTask{{*id}});
    if (!r.ok()) return s.fail(r.error());
    const std::string past = verb == "pause" ? "paused" : verb == "resume" ? "resumed" : "removed";
    return done(s, past + " Task " + std::to_string(*id) + " in pool " + pool);
  }
  return cli::usage_error(err, "tasks", "unknown action '" + verb + "'", kTasksUsage);
}

int actions(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  cli::ClientOptions co;
  auto rest = cli::take_client_options(args, co);
  if (!rest.ok()) return cli::usage_error(err, "actions", rest.error().message, kActionsUsage);
  const auto& a = rest.value();
  if (a.empty() || a[0] == "--help" || a[0] == "-h" || a[0] == "help") {
    (a.empty() ? err : out) << kActionsUsage;
    return a.empty() ? cli::kExitUsage : cli::kExitOk;
  }
  Parsed p;
  if (auto e = parse({a.begin() + 1, a.end()}, p); !e.empty()) return cli::usage_error(err, "actions", e, kActionsUsage);
  Session s(co, out, err);
  const std::string& verb = a[0];
  const std::string pool = p.pool.value_or("base");
  if (verb == "add") {
    if (p.positional.size() != 1) return cli::usage_error(err, "actions", "add needs one Action NAME", kActionsUsage);
    wp::AddAction req;
    req.name = p.positional[0];
    req.task = p.task;
    req.priority = p.priority;
    req.params = p.params;
    auto r = s.call(node_of(pool), req);
    if (!r.ok()) return s.fail(r.error());
    if (co.json) s.print_json({{"action", r.value().action}, {"task", r.value().task}, {"pool", pool}});
    else out << "added Action " << r.value().action << " (" << p.positional[0] << ") to Task " << r.value().task << " in pool " << pool << "\n";
    return cli::kExitOk;
  }
  if (verb == "remove") {
    if (p.positional.size() != 1) return cli::usage_error(err, "actions", "remove needs one Action ID", kActionsUsage);
    auto id = cli::parse_id(p.positional[0]);
    if (!id || *id == 0) return cli::usage_error(err, "actions", "'" + p.positional[0] + "' is not an Action id", kActionsUsage);
    auto r = s.call(node_of(pool), wp::RemoveAction{{*id}});
    if (!r.ok()) return s.fail(r.error());
    return done(s, "removed Action " + std::to_string(*id) + " in pool " + pool);
  }
  if (verb == "list") {
    cli::Table t(kActionHeaders);
    proto::wire::Json all = proto::wire::Json::array();
    auto pools = pools_of(s, p);
    if (!pools.ok()) return s.fail(pools.error());
    for (const auto& pl : pools.value()) {
      auto r = s.call(node_of(pl), wp::ListActions{});
      if (!r.ok()) return s.fail(r.error());
      for (const auto& x : r.value().actions) {
        auto j = proto::wire::encode(x);
        j["pool"] = pl;
        all.push_back(j);
        action_row(t, pl, x);
      }
    }
    if (co.json) s.print_json({{"actions", all}});
    else if (t.empty()) out << "no Actions\n";
    else t.print(out);
    return cli::kExitOk;
  }
  return cli::usage_error(err, "actions", "unknown action '" + verb + "'", kActionsUsage);
}

const cli::Registrar tasks_registrar{{"tasks", "start, list, show, pause, resume and remove Tasks of the running robot", kTasksUsage, &tasks}};
const cli::Registrar actions_registrar{{"actions", "add, remove and list single Actions of the running robot", kActionsUsage, &actions}};

}  // namespace
