#pragma once
// A robot stack of real processes for the hal and pool service tests: a per-test temporary
// directory holding a robot config whose endpoints are ipc:// sockets in it (no ports, no
// races), an Action library of the test's own files beside the shipped one, and the services as
// child processes sharing one robot clock. Until test/support/service_stack.hpp (the launcher's
// helper) lands, this is the hal / pool tests' own. Every wait is bounded.
#include <doctest/doctest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/clock.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "child_process.hpp"

namespace actionpool::test {

namespace fs = std::filesystem;

// Runs `loop` on this thread until pred() holds or `timeout` wall seconds pass; returns pred().
inline bool loop_until(runtime::Loop& loop, const std::function<bool()>& pred, double timeout = 10.0) {
  if (pred()) return true;
  const double deadline = runtime::Clock::wall_now() + timeout;
  std::function<void()> check = [&] {
    if (pred() || runtime::Clock::wall_now() > deadline) return loop.stop();
    loop.call_after(0.002 * loop.clock().time_scale(), check);
  };
  loop.post(check);
  loop.run();
  return pred();
}

// One request on a Client of `loop`, run to its reply (or the client's bound).
template <class T>
auto call(runtime::Loop& loop, runtime::Client& client, const T& request, runtime::CallOptions options = {}) {
  auto f = client.call<T>(request, std::move(options));
  loop_until(loop, [&] { return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }, 30);
  REQUIRE_MESSAGE(f.wait_for(std::chrono::seconds(0)) == std::future_status::ready, "no reply to " << T::kType);
  return f.get();
}

// Every event of a pool's stream, in order, kept by a Clone-pattern subscription.
struct PoolEvents final : runtime::Replica {
  std::vector<proto::wire::pool::PoolEventBody> events;
  proto::Status load(const proto::wire::Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& e) override {
    if (auto b = proto::wire::decode<proto::wire::pool::PoolEventBody>(e.event.body); b.ok()) events.push_back(b.value());
  }
  int count(std::string_view kind, std::string_view name = {}) const {
    int n = 0;
    for (const auto& e : events)
      if (e.kind == kind && (name.empty() || e.name == name)) ++n;
    return n;
  }
  double time_of(std::string_view kind, std::string_view name) const {
    for (const auto& e : events)
      if (e.kind == kind && e.name == name) return e.time;
    return -1;
  }
};

class Stack {
 public:
  explicit Stack(std::vector<std::string> pools = {"base", "ptu"}, double time_scale = 2.0, bool listener = false)
      : pools_(std::move(pools)), clock_(runtime::Clock::wall_now(), time_scale) {
    std::string tmpl = (fs::temp_directory_path() / "ap-svc-XXXXXX").string();
    REQUIRE(::mkdtemp(tmpl.data()) != nullptr);
    dir_ = tmpl;
    fs::create_directories(dir_ / "actions");
    fs::create_directories(dir_ / "tasks");
    const fs::path src = ACTIONPOOL_SOURCE_DIR;
    std::ofstream out(dir_ / "robot.xml");
    out << "<Robot name=\"testbot\" time_scale=\"" << time_scale << "\">\n"
        << "  <Library actions=\"" << (dir_ / "actions").string() << "," << (src / "tasks/actions").string()
        << "\" els=\"" << (src / "tasks/els").string() << "\" tasks=\"" << (dir_ / "tasks").string() << ","
        << (src / "tasks/tasks").string() << "\" worktasks=\"" << (src / "tasks/worktasks").string() << "\"/>\n";
    for (const auto& p : pools_)
      out << "  <Resource name=\"" << p << "\"" << (p == "base" ? " aliases=\"PS\"" : "") << " endpoint=\""
          << requests("pool." + p) << "\" events=\"" << events("pool." + p) << "\"/>\n";
    out << "  <Service name=\"hal\" endpoint=\"" << requests("hal") << "\" events=\"" << events("hal") << "\"/>\n";
    if (listener)
      out << "  <Service name=\"listener\" endpoint=\"" << requests("listener") << "\" events=\"" << events("listener") << "\"/>\n";
    out << "  <Driver name=\"sim\">\n"
        << "    <Param name=\"world\" value=\"" << (src / "tasks/worlds/office.xml").string() << "\"/>\n"
        << "    <Param name=\"start\" value=\"home\"/>\n"
        << "    <Param name=\"platform\" value=\"rolloottori\"/>\n"
        << "    <Param name=\"seed\" value=\"1\"/>\n"
        << "  </Driver>\n</Robot>\n";
  }
  ~Stack() {
    procs_.clear();  // killed and reaped
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Stack(const Stack&) = delete;
  Stack& operator=(const Stack&) = delete;

  const fs::path& dir() const { return dir_; }
  fs::path config() const { return dir_ / "robot.xml"; }
  const runtime::Clock& clock() const { return clock_; }
  std::string requests(const std::string& node) const { return "ipc://" + (dir_ / (node + ".req")).string(); }
  std::string events(const std::string& node) const { return "ipc://" + (dir_ / (node + ".pub")).string(); }

  void write_action(const std::string& file, const std::string& xml) { std::ofstream(dir_ / "actions" / file) << xml; }

  // Starts "hal" or "pool.<resource>" and waits for its ready line.
  ChildProcess& start(const std::string& node) {
    std::vector<std::string> args{"--robot", config().string()};
    std::string exe = ACTIONPOOL_HAL_EXE;
    if (node.rfind("pool.", 0) == 0) {
      exe = ACTIONPOOL_POOL_EXE;
      args.push_back("--resource");
      args.push_back(node.substr(5));
    }
    auto env = clock_.environment();
    env.emplace_back("ACTIONPOOL_LOG_LEVEL", std::getenv("ACTIONPOOL_TEST_LOG_LEVEL") ? std::getenv("ACTIONPOOL_TEST_LOG_LEVEL") : "warn");
    auto p = std::make_unique<ChildProcess>(exe, args, env);
    auto line = p->read_line(30);
    REQUIRE_MESSAGE(line.has_value(), node << " printed no ready line");
    CHECK(line->rfind("ready " + node + " ", 0) == 0);
    auto& ref = *p;
    procs_[node] = std::move(p);
    return ref;
  }
  ChildProcess& process(const std::string& node) { return *procs_.at(node); }
  void kill9(const std::string& node) {
    auto& p = *procs_.at(node);
    p.signal(SIGKILL);
    REQUIRE(p.wait(10).has_value());
  }

  std::unique_ptr<runtime::Client> client(runtime::Loop& loop, const std::string& node, double timeout = 2.0, int retries = 1) {
    runtime::ClientOptions co;
    co.name = "test";
    co.endpoint = requests(node);
    co.timeout = timeout;
    co.retries = retries;
    return std::make_unique<runtime::Client>(loop, co);
  }
  // A subscription to one stream of `node`; snapshot_type "" = latest-value.
  std::unique_ptr<runtime::Subscription> subscribe(runtime::Loop& loop, const std::string& node, const std::string& stream,
                                                   const std::string& snapshot_type, runtime::Replica& into) {
    runtime::SubscriptionOptions so;
    so.name = "test";
    so.events = events(node);
    so.requests = requests(node);
    so.stream = stream;
    so.snapshot_type = snapshot_type;
    return std::make_unique<runtime::Subscription>(loop, so, into);
  }
  // A subscription recording every event of pool `resource`.
  std::unique_ptr<runtime::Subscription> subscribe_pool(runtime::Loop& loop, const std::string& resource, PoolEvents& into) {
    const std::string node = "pool." + resource;
    return subscribe(loop, node, node, "pool.state", into);
  }

 private:
  std::vector<std::string> pools_;
  runtime::Clock clock_;
  fs::path dir_;
  std::map<std::string, std::unique_ptr<ChildProcess>> procs_;
};

// An Action whose aPlan sleeps `seconds` (PS_uTaskSleep, in the pool), optionally at a base
// location (reserved through hal) and with `pool=` for remote entries.
inline std::string sleep_action(const std::string& name, double seconds, const std::string& where = "objectID=\"1\"",
                                const std::string& pool_attr = {}) {
  return "<Action name=\"" + name + "\" " + where + " lambda=\"0.1\" time=\"" + std::to_string(seconds) + ", 0.1\"" +
         (pool_attr.empty() ? std::string() : " pool=\"" + pool_attr + "\"") +
         ">\n  <Plan>\n"
         "    <SingleTask name=\"STARTSTATE\" category=\"FlowControl\" id=\"0\"/>\n"
         "    <SingleTask name=\"PS_uTaskSleep\" category=\"PS\" id=\"1\">\n"
         "      <Parameter type=\"Double\" value=\"" + std::to_string(seconds) + "\" name=\"sleepTime\"/>\n"
         "    </SingleTask>\n"
         "    <SingleTask name=\"FINALSTATE\" category=\"FlowControl\" id=\"2\"/>\n"
         "    <Connections><Connect From=\"0\" FromPos=\"3\" To=\"1\" ToPos=\"1\"/>"
         "<Connect From=\"1\" FromPos=\"3\" To=\"2\" ToPos=\"1\"/></Connections>\n"
         "  </Plan>\n</Action>\n";
}

// A Task of one entry (filename, with optional pool= / remote= attributes) and a last marker.
inline std::string one_entry_task(const std::string& name, const std::string& file, const std::string& extra = {},
                                  double priority = 0.5) {
  return "<Task name=\"" + name + "\" priority=\"" + std::to_string(priority) + "\">\n"
         "  <Action filename=\"" + file + "\" order=\"0\" " + extra + "/>\n"
         "  <Action filename=\"\" wall=\"1\" order=\"1\" last=\"1\"/>\n</Task>\n";
}

}  // namespace actionpool::test
