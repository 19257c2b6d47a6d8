// actionpool events: a live tail of the running robot's events (every node's PUB), one line each.
#include <memory>
#include <set>
#include <string>

#include "actionpool/cli/client.hpp"
#include "actionpool/launcher/state.hpp"
#include "actionpool/runtime/subscription.hpp"

namespace {

using namespace actionpool;
using proto::wire::Json;

const std::string kEventsUsage = std::string(
    "usage: actionpool events [--stream S]... [--all] [--count N] [--for SECONDS]\n"
    "\n"
    "Prints the robot's events as they happen, one line each: robot time, stream, type and the\n"
    "gist (pools: every engine event with its Task and Action; el: ELs started, values,\n"
    "triggers; wm.object: world-model changes; perception.agent; hal.exec). Runs until Ctrl-C.\n"
    "  --stream S    only this stream (repeatable), e.g. pool.base, el, wm.object\n"
    "  --all         also hal's sensor streams (hal.localization, hal.resource)\n"
    "  --count N     stop after N events;  --for SECONDS: stop after that long\n"
    "With --json every event is one JSON line {topic, type, from, stream, seq, time, body}.\n"
    "(--endpoint does not apply: events come from every node's PUB, found with the stack.)\n"
    "\n") + std::string(cli::kClientOptionsUsage);

std::string gist(const proto::wire::Event& e) {
  const Json& b = e.body;
  std::string s;
  auto add = [&](const std::string& k, const std::string& v) {
    if (!v.empty()) s += (s.empty() ? "" : "  ") + k + v;
  };
  auto id = [&](const char* k) { return b.contains(k) && b[k].is_number() && b[k].get<double>() != 0 ? b[k].dump() : std::string(); };
  auto str = [&](const char* k) { return b.contains(k) && b[k].is_string() ? b[k].get<std::string>() : std::string(); };
  if (e.stream.rfind("pool.", 0) == 0) {
    add("task ", id("task"));
    add("action ", id("action"));
    add("", str("name"));
    add("", str("detail"));
    if (b.contains("chosen") && b["chosen"].is_number()) add("chosen ", b["chosen"].dump());
    if (b.contains("candidates") && b["candidates"].is_array() && !b["candidates"].empty())
      add("candidates ", std::to_string(b["candidates"].size()));
    if (b.contains("error") && b["error"].is_object()) add("error ", b["error"].value("message", ""));
    return s;
  }
  std::string text = b.dump();
  if (text.size() > 200) text = text.substr(0, 197) + "...";
  return text;
}

class Printer : public runtime::Replica {
 public:
  Printer(cli::Session& s, std::size_t& printed, std::size_t count, runtime::Loop& loop)
      : s_(s), printed_(printed), count_(count), loop_(loop) {}
  proto::Status load(const Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& ev) override {
    if (count_ && printed_ >= count_) return;
    const auto& e = ev.event;
    if (s_.options().json) {
      s_.out() << Json{{"topic", ev.topic}, {"type", e.type}, {"from", e.from}, {"stream", e.stream}, {"seq", e.seq},
                       {"time", e.time}, {"body", e.body}}.dump()
               << std::endl;
    } else {
      char t[32];
      std::snprintf(t, sizeof t, "%9.2f", e.time);
      s_.out() << t << "  " << e.stream << "  " << e.type << "  " << gist(e) << std::endl;
    }
    if (count_ && ++printed_ >= count_) loop_.stop();
  }

 private:
  cli::Session& s_;
  std::size_t& printed_;
  std::size_t count_;
  runtime::Loop& loop_;
};

int events(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  cli::ClientOptions co;
  auto rest = cli::take_client_options(args, co);
  if (!rest.ok()) return cli::usage_error(err, "events", rest.error().message, kEventsUsage);
  std::set<std::string> only;
  bool all = false;
  std::size_t count = 0;
  double seconds = 0;
  const auto& a = rest.value();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--help" || a[i] == "-h") {
      out << kEventsUsage;
      return cli::kExitOk;
    } else if (a[i] == "--all") {
      all = true;
    } else if ((a[i] == "--stream" || a[i] == "--count" || a[i] == "--for") && i + 1 < a.size()) {
      const std::string& v = a[++i];
      if (a[i - 1] == "--stream") only.insert(v);
      else if (a[i - 1] == "--count") {
        auto n = cli::parse_id(v);
        if (!n || *n == 0) return cli::usage_error(err, "events", "--count needs a positive integer", kEventsUsage);
        count = static_cast<std::size_t>(*n);
      } else {
        auto x = cli::parse_number(v);
        if (!x || *x <= 0) return cli::usage_error(err, "events", "--for needs a positive number of seconds", kEventsUsage);
        seconds = *x;
      }
    } else {
      return cli::usage_error(err, "events", "unexpected '" + a[i] + "'", kEventsUsage);
    }
  }
  if (co.endpoint) return cli::usage_error(err, "events", "--endpoint does not apply to events", kEventsUsage);
  cli::Session s(co, out, err);
  if (auto l = s.locate(); !l.ok()) return s.fail(l.error());
  // The nodes' event endpoints, from the same config the session found.
  proto::Loaded<proto::RobotConfig> cfg;
  if (co.robot) cfg = proto::load_robot_config(*co.robot);
  else {
    auto st = launcher::read_state(co.run_dir.value_or(launcher::default_run_dir()));
    if (!st.ok()) return s.fail(st.error());
    cfg = proto::load_robot_config(st.value().resolved_file);
  }
  if (!cfg) return s.fail(proto::make_error(proto::ErrorCode::InvalidArgument, cfg.diagnostics.str()));
  std::vector<std::pair<std::string, std::string>> streams;  // stream, node
  for (const auto& r : cfg.value->resources) streams.push_back({"pool." + r.name, launcher::pool_node(r.name)});
  streams.push_back({"el", "listener"});
  streams.push_back({"wm.object", "worldmodel"});
  streams.push_back({"perception.agent", "perception"});
  streams.push_back({"hal.exec", "hal"});
  if (all) {
    streams.push_back({"hal.localization", "hal"});
    streams.push_back({"hal.resource", "hal"});
  }
  const auto nodes = launcher::node_endpoints(*cfg.value);
  runtime::Loop loop;
  std::size_t printed = 0;
  Printer printer(s, printed, count, loop);
  std::vector<std::unique_ptr<runtime::Subscription>> subs;
  for (const auto& [stream, node] : streams) {
    if (!only.empty() && !only.count(stream)) continue;
    auto it = nodes.find(node);
    if (it == nodes.end() || it->second.events.empty()) continue;
    runtime::SubscriptionOptions o;
    o.name = "cli-events";
    o.events = it->second.events;
    o.requests = it->second.requests;
    o.stream = stream;
    subs.push_back(std::make_unique<runtime::Subscription>(loop, o, printer));
  }
  if (subs.empty()) return s.fail(proto::make_error(proto::ErrorCode::NotFound, "no event stream to follow"));
  if (!co.json) err << "following " << subs.size() << " event streams of " << s.where() << " (Ctrl-C stops)\n";
  loop.stop_on_signals();
  if (seconds > 0) loop.call_at(loop.now() + seconds, [&] { loop.stop(); });
  loop.run();
  return cli::kExitOk;
}

const cli::Registrar events_registrar{{"events", "a live tail of the running robot's events", kEventsUsage, &events}};

}  // namespace
