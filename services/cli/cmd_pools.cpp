// actionpool pools [list|pause|resume|policy] and actionpool listeners [list|add|remove|threshold]:
// the pools' state and control, and the Event Listeners the listener service runs.
#include <string>

#include "actionpool/cli/client.hpp"
#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/pool.hpp"

namespace {

using namespace actionpool;
namespace wp = proto::wire::pool;
namespace wl = proto::wire::listener;
using cli::Session;

const std::string kPoolsUsage = std::string(
    "usage: actionpool pools [list]\n"
    "       actionpool pools pause|resume [POOL]\n"
    "       actionpool pools policy POOL greedy|roulette|exploratory\n"
    "\n"
    "Lists every pool of the robot (paused or running, its policy, the running Action, its Tasks\n"
    "and Actions), pauses one (the running aPlan is paused, not aborted; default base) or resumes\n"
    "it, or switches its selection policy.\n"
    "\n") + std::string(cli::kClientOptionsUsage);

const std::string kListenersUsage = std::string(
    "usage: actionpool listeners [list]\n"
    "       actionpool listeners add FILENAME --pool P [--task ID] [--el N]\n"
    "       actionpool listeners remove POOL/TASK/EL\n"
    "       actionpool listeners threshold POOL/TASK/EL VALUE\n"
    "\n"
    "Lists the Event Listeners that run (those the running Actions started and those added by\n"
    "hand) with their current value against their threshold; adds one from the library's EL\n"
    "files (task 0, the default, makes it independent of any Task); removes one; changes its\n"
    "threshold. An EL is named POOL/TASK/EL, e.g. base/3/1.\n"
    "\n") + std::string(cli::kClientOptionsUsage);

int pools(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  cli::ClientOptions co;
  auto rest = cli::take_client_options(args, co);
  if (!rest.ok()) return cli::usage_error(err, "pools", rest.error().message, kPoolsUsage);
  const auto& a = rest.value();
  if (!a.empty() && (a[0] == "--help" || a[0] == "-h" || a[0] == "help")) {
    out << kPoolsUsage;
    return cli::kExitOk;
  }
  Session s(co, out, err);
  const std::string verb = a.empty() ? "list" : a[0];
  if (verb == "list") {
    if (a.size() > 1) return cli::usage_error(err, "pools", "list takes no arguments", kPoolsUsage);
    cli::Table t({"POOL", "STATE", "POLICY", "RUNNING", "TASKS", "ACTIONS", "T_AVE", "ERRORS"});
    proto::wire::Json all = proto::wire::Json::array();
    auto names = s.pools();
    if (!names.ok()) return s.fail(names.error());
    for (const auto& pool : names.value()) {
      auto r = s.call(wp::node_of(pool), wp::State{});
      if (!r.ok()) return s.fail(r.error());
      const auto& st = r.value();
      all.push_back(proto::wire::encode(st));
      std::string running = "-";
      if (st.running)
        for (const auto& x : st.actions)
          if (x.id == *st.running) running = std::to_string(x.id) + " " + x.name;
      std::size_t active = 0;
      for (const auto& k : st.tasks) active += k.status == "active";
      t.row({pool, st.paused ? "paused" : "running", st.policy, running,
             std::to_string(st.tasks.size()) + " (" + std::to_string(active) + " active)", std::to_string(st.actions.size()),
             cli::num(st.t_ave), std::to_string(st.errors.size())});
    }
    if (co.json) s.print_json({{"pools", all}});
    else t.print(out);
    return cli::kExitOk;
  }
  if (verb == "pause" || verb == "resume") {
    if (a.size() > 2) return cli::usage_error(err, "pools", verb + " takes at most one POOL", kPoolsUsage);
    const std::string pool = a.size() == 2 ? a[1] : "base";
    auto r = verb == "pause" ? s.call(wp::node_of(pool), wp::Pause{}) : s.call(wp::node_of(pool), wp::Resume{});
    if (!r.ok()) return s.fail(r.error());
    if (co.json) s.print_json({{"ok", true}});
    else out << (verb == "pause" ? "paused" : "resumed") << " pool " << pool << "\n";
    return cli::kExitOk;
  }
  if (verb == "policy") {
    if (a.size() != 3) return cli::usage_error(err, "pools", "policy needs POOL and a policy name", kPoolsUsage);
    auto r = s.call(wp::node_of(a[1]), wp::SetPolicy{a[2]});
    if (!r.ok()) return s.fail(r.error());
    if (co.json) s.print_json({{"ok", true}});
    else out << "pool " << a[1] << " now selects with " << a[2] << "\n";
    return cli::kExitOk;
  }
  return cli::usage_error(err, "pools", "unknown action '" + verb + "'", kPoolsUsage);
}

std::optional<wl::ElKey> parse_key(const std::string& text) {
  const auto a = text.find('/');
  const auto b = a == std::string::npos ? a : text.find('/', a + 1);
  if (b == std::string::npos || a == 0) return std::nullopt;
  auto task = cli::parse_id(text.substr(a + 1, b - a - 1));
  auto el = cli::parse_id(text.substr(b + 1));
  if (!task || !el) return std::nullopt;
  return wl::ElKey{text.substr(0, a), static_cast<proto::Id>(*task), static_cast<std::int64_t>(*el)};
}
std::string key_text(const wl::ElKey& k) { return k.pool + "/" + std::to_string(k.task) + "/" + std::to_string(k.el); }

int listeners(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  cli::ClientOptions co;
  auto rest = cli::take_client_options(args, co);
  if (!rest.ok()) return cli::usage_error(err, "listeners", rest.error().message, kListenersUsage);
  const auto& a = rest.value();
  if (!a.empty() && (a[0] == "--help" || a[0] == "-h" || a[0] == "help")) {
    out << kListenersUsage;
    return cli::kExitOk;
  }
  Session s(co, out, err);
  const std::string verb = a.empty() ? "list" : a[0];
  if (verb == "list") {
    if (a.size() > 1) return cli::usage_error(err, "listeners", "list takes no arguments", kListenersUsage);
    auto r = s.call("listener", wl::ListEls{});
    if (!r.ok()) return s.fail(r.error());
    if (co.json) {
      s.print_json(proto::wire::encode(r.value()));
      return cli::kExitOk;
    }
    if (r.value().els.empty()) {
      out << "no Event Listeners run\n";
      return cli::kExitOk;
    }
    cli::Table t({"EL", "KIND", "ACTION", "VALUE", "THRESHOLD", "TYPE", "ARMED", "EVALS", "TRIGGERS", "DEMANDS", "ERROR"});
    for (const auto& e : r.value().els) {
      std::string demands;
      for (const auto& d : e.demands) demands += (demands.empty() ? "" : ",") + d;
      t.row({key_text(e.key), e.spec.kind, e.action ? std::to_string(e.action) : "-", e.value ? cli::num(*e.value, 3) : "-",
             cli::num(e.spec.threshold, 3), std::string(proto::wire::enum_name(e.spec.type)), e.armed ? "yes" : "no",
             std::to_string(e.evaluations), std::to_string(e.triggers), demands,
             e.error ? std::string(proto::to_string(e.error->code)) + ": " + e.error->message : ""});
    }
    t.print(out);
    return cli::kExitOk;
  }
  if (verb == "add") {
    wl::AddEl req;
    std::optional<std::string> file;
    for (std::size_t i = 1; i < a.size(); ++i) {
      if (a[i] == "--pool" && i + 1 < a.size()) req.pool = a[++i];
      else if ((a[i] == "--task" || a[i] == "--el") && i + 1 < a.size()) {
        auto v = cli::parse_id(a[++i]);
        if (!v) return cli::usage_error(err, "listeners", a[i - 1] + " needs a non-negative integer", kListenersUsage);
        if (a[i - 1] == "--task") req.task = *v;
        else req.el = static_cast<std::int64_t>(*v);
      } else if (a[i].rfind("--", 0) != 0 && !file) file = a[i];
      else return cli::usage_error(err, "listeners", "unexpected '" + a[i] + "'", kListenersUsage);
    }
    if (!file || req.pool.empty()) return cli::usage_error(err, "listeners", "add needs FILENAME and --pool", kListenersUsage);
    req.filename = *file;
    auto r = s.call("listener", req);
    if (!r.ok()) return s.fail(r.error());
    if (co.json) s.print_json(proto::wire::encode(r.value()));
    else out << "added EL " << key_text(r.value()) << " (" << *file << ")\n";
    return cli::kExitOk;
  }
  if (verb == "remove" || verb == "threshold") {
    const std::size_t want = verb == "remove" ? 2 : 3;
    if (a.size() != want)
      return cli::usage_error(err, "listeners", verb == "remove" ? "remove needs POOL/TASK/EL" : "threshold needs POOL/TASK/EL VALUE",
                              kListenersUsage);
    auto key = parse_key(a[1]);
    if (!key) return cli::usage_error(err, "listeners", "'" + a[1] + "' is not POOL/TASK/EL", kListenersUsage);
    proto::Result<proto::wire::Empty> r = proto::wire::Empty{};
    if (verb == "remove") {
      r = s.call("listener", wl::RemoveEl{*key});
    } else {
      auto v = cli::parse_number(a[2]);
      if (!v) return cli::usage_error(err, "listeners", "'" + a[2] + "' is not a number", kListenersUsage);
      r = s.call("listener", wl::SetThreshold{*key, *v});
    }
    if (!r.ok()) return s.fail(r.error());
    if (co.json) s.print_json({{"ok", true}});
    else out << (verb == "remove" ? "removed EL " + key_text(*key) : "EL " + key_text(*key) + " threshold now " + a[2]) << "\n";
    return cli::kExitOk;
  }
  return cli::usage_error(err, "listeners", "unknown action '" + verb + "'", kListenersUsage);
}

const cli::Registrar pools_registrar{{"pools", "the running robot's Action pools: list, pause, resume, policy", kPoolsUsage, &pools}};
const cli::Registrar listeners_registrar{{"listeners", "the running robot's Event Listeners: list, add, remove, threshold", kListenersUsage, &listeners}};

}  // namespace
