#include "actionpool/cli/client.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>

#include "actionpool/launcher/state.hpp"

namespace actionpool::cli {

namespace fs = std::filesystem;
using proto::ErrorCode;
using proto::make_error;

const std::string_view kClientOptionsUsage =
    "Where the stack is (default: the one `actionpool up` started, from its state file):\n"
    "  --run-dir DIR     the run dir of that stack (default: $ACTIONPOOL_RUN_DIR, else\n"
    "                    $XDG_RUNTIME_DIR/actionpool or /tmp/actionpool-<uid>)\n"
    "  --robot FILE      a robot config with real endpoints (e.g. <run dir>/robot.xml)\n"
    "  --endpoint URL    one node's request socket; every request goes there\n"
    "  --json            print the replies as JSON (for scripts)\n"
    "  --timeout S       seconds to wait for a reply (default 1)\n"
    "Exit status: 0 done, 1 refused by the service, 2 usage error or nothing answered.\n";

proto::Result<std::vector<std::string>> take_client_options(std::span<const std::string> args, ClientOptions& o) {
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool takes = a == "--robot" || a == "--endpoint" || a == "--run-dir" || a == "--timeout";
    if (a == "--json") {
      o.json = true;
    } else if (takes) {
      if (i + 1 == args.size()) return make_error(ErrorCode::InvalidArgument, a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--robot") o.robot = v;
      else if (a == "--endpoint") o.endpoint = v;
      else if (a == "--run-dir") o.run_dir = v;
      else {
        auto t = parse_number(v);
        if (!t || *t <= 0) return make_error(ErrorCode::InvalidArgument, "--timeout needs a positive number of seconds");
        o.timeout = *t;
      }
    } else {
      rest.push_back(a);
    }
  }
  return rest;
}

std::string describe_node(const std::string& node) {
  if (node.rfind("pool.", 0) == 0) return "pool";
  if (node == "worldmodel") return "world model";
  return node;
}

Session::Session(ClientOptions options, std::ostream& out, std::ostream& err)
    : options_(std::move(options)), out_(out), err_(err) {
  // The runtime's JSON log lines (a timed-out request, ...) are for services; a person gets the
  // one-line message instead, unless they ask for the log.
  ::setenv("ACTIONPOOL_LOG_LEVEL", "error", 0);
}
Session::~Session() = default;

proto::Status Session::locate() {
  if (located_) return {};
  if (options_.endpoint) {
    where_ = *options_.endpoint;
    located_ = true;
    return {};
  }
  fs::path robot_file;
  if (options_.robot) {
    robot_file = *options_.robot;
    where_ = robot_file.string();
  } else {
    const fs::path dir = options_.run_dir.value_or(launcher::default_run_dir());
    auto st = launcher::read_state(dir);
    if (!st.ok())
      return make_error(ErrorCode::Unavailable,
                        st.error().message + " — is `actionpool up` running? (or give --robot FILE / --endpoint URL)");
    robot_file = st.value().resolved_file;
    where_ = "the stack in " + dir.string();
  }
  auto cfg = proto::load_robot_config(robot_file);
  if (!cfg) return make_error(ErrorCode::InvalidArgument, cfg.diagnostics.str());
  nodes_ = launcher::node_endpoints(*cfg.value);
  for (const auto& r : cfg.value->resources) pools_.push_back(r.name);
  for (const auto& [node, ep] : nodes_)
    if (launcher::is_placeholder(ep.requests))
      return make_error(ErrorCode::InvalidArgument,
                        robot_file.string() + " has placeholder endpoints (port 0): give the resolved copy "
                                              "(<run dir>/robot.xml) or leave --robot out to use the running stack");
  located_ = true;
  return {};
}

proto::Result<std::vector<std::string>> Session::pools() {
  if (auto s = locate(); !s.ok()) return s.error();
  if (options_.endpoint) return std::vector<std::string>{"base"};
  return pools_;
}

proto::Result<std::string> Session::endpoint(const std::string& node) {
  if (auto s = locate(); !s.ok()) return s.error();
  if (options_.endpoint) return *options_.endpoint;
  auto it = nodes_.find(node);
  if (it == nodes_.end() || it->second.requests.empty()) {
    std::string known;
    for (const auto& [n, ep] : nodes_) known += (known.empty() ? "" : ", ") + n;
    return make_error(ErrorCode::NotFound, "the robot has no node '" + node + "' (it has " + known + ")");
  }
  return it->second.requests;
}

proto::Result<runtime::SyncClient*> Session::client(const std::string& node) {
  auto ep = endpoint(node);
  if (!ep.ok()) return ep.error();
  auto& c = clients_[ep.value()];
  if (!c) {
    runtime::ClientOptions o;
    o.name = "cli";
    o.endpoint = ep.value();
    o.timeout = options_.timeout;
    o.retries = 0;
    c = std::make_unique<runtime::SyncClient>(o);
  }
  return c.get();
}

proto::Error Session::explain(const std::string& node, const proto::Error& e) {
  if (e.code != ErrorCode::Timeout && e.code != ErrorCode::Unavailable) return e;
  auto ep = endpoint(node);
  char secs[32];
  std::snprintf(secs, sizeof secs, "%g", options_.timeout);
  proto::Error out = e;
  out.message = "no " + describe_node(node) + " answered at " + (ep.ok() ? ep.value() : node) + " within " + secs +
                " s — is `actionpool up` running?";
  out.code = ErrorCode::Timeout;
  return out;
}

int Session::fail(const proto::Error& e) {
  if (options_.json) {
    err_ << proto::wire::Json{{"error", {{"code", std::string(proto::to_string(e.code))}, {"message", e.message}}}}.dump()
         << "\n";
  } else {
    err_ << "actionpool: " << e.message;
    if (e.code != ErrorCode::Timeout && e.code != ErrorCode::Unavailable) err_ << " (" << proto::to_string(e.code) << ")";
    err_ << "\n";
  }
  switch (e.code) {
    case ErrorCode::Timeout:
    case ErrorCode::Unavailable:
      return kExitUnreachable;
    default:
      return kExitRefused;
  }
}

void Session::print_json(const proto::wire::Json& j) { out_ << j.dump(2) << "\n"; }

void Table::print(std::ostream& out) const {
  std::vector<std::size_t> w(headers_.size(), 0);
  auto fit = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  };
  fit(headers_);
  for (const auto& r : rows_) fit(r);
  auto line = [&](const std::vector<std::string>& r) {
    std::string s;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string cell = i < r.size() ? r[i] : "";
      s += cell;
      if (i + 1 < w.size()) s += std::string(w[i] - cell.size() + 2, ' ');
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    out << s << "\n";
  };
  line(headers_);
  for (const auto& r : rows_) line(r);
}

std::string num(double v, int digits) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::optional<double> parse_number(const std::string& t) {
  double v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<proto::Id> parse_id(const std::string& t) {
  proto::Id v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || p != t.data() + t.size() || v < 0) return std::nullopt;
  return v;
}

std::optional<std::pair<std::string, proto::Value>> parse_param(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return std::nullopt;
  const std::string k = text.substr(0, eq), v = text.substr(eq + 1);
  std::int64_t i = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), i);
  if (!v.empty() && ec == std::errc() && p == v.data() + v.size()) return std::pair{k, proto::Value(i)};
  if (auto d = parse_number(v)) return std::pair{k, proto::Value(*d)};
  return std::pair{k, proto::Value(v)};
}

int usage_error(std::ostream& err, std::string_view command, const std::string& message, std::string_view usage) {
  err << "actionpool " << command << ": " << message << "\n\n" << usage;
  return kExitUsage;
}

}  // namespace actionpool::cli
