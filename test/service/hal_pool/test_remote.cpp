// Remote Actions across pool processes (SPEC §1.4, thesis §5.6.1): monitored (a placeholder holds
// the Task), mutual (the original holds its Resource) including a chain over three pools, and a
// pool killed with SIGKILL: its peers get errors (timeouts, "down"), never a hang, and Tasks that
// do not need it go on.
#include <doctest/doctest.h>

#include "actionpool/proto/wire/hal.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "stack.hpp"

using namespace actionpool;
using namespace actionpool::test;
namespace wpool = proto::wire::pool;
using proto::ErrorCode;

namespace {

struct Pools {
  Stack stack;
  runtime::Loop loop;
  std::map<std::string, std::unique_ptr<runtime::Client>> clients;
  std::map<std::string, PoolEvents> events;
  std::vector<std::unique_ptr<runtime::Subscription>> subs;
  explicit Pools(const std::vector<std::string>& names, const std::function<void(Stack&)>& actions)
      : stack(names, 4.0), loop(stack.clock()) {
    actions(stack);
    stack.start("hal");
    for (const auto& n : names) stack.start("pool." + n);
    for (const auto& n : names) {
      clients[n] = stack.client(loop, "pool." + n);
      subs.push_back(stack.subscribe_pool(loop, n, events[n]));
    }
    REQUIRE(loop_until(loop, [&] {
      for (auto& s : subs)
        if (!s->synced()) return false;
      return true;
    }, 20));
  }
  proto::Id add_task(const std::string& pool, const std::string& xml) {
    wpool::AddTask t;
    t.xml = xml;
    auto r = call(loop, *clients.at(pool), t);
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? "" : r.error().message));
    return r.value().task;
  }
  std::string status(const std::string& pool, proto::Id task) {
    auto t = call(loop, *clients.at(pool), wpool::GetTask{{task}});
    return t.ok() ? t.value().status : "?";
  }
};

}  // namespace

TEST_CASE("monitored: a placeholder holds the Task at its wall until the remote Action completes in the other pool") {
  Pools p({"base", "ptu"}, [](Stack& s) {
    s.write_action("Look.xml", sleep_action("Look", 2.0));
    s.write_action("After.xml", sleep_action("After", 0.5));
  });
  const auto task = p.add_task("base", R"(<Task name="t" priority="0.5">
  <Action filename="Look.xml" order="0" pool="ptu" remote="monitored"/>
  <Action filename="" wall="1" order="1"/>
  <Action filename="After.xml" order="2"/>
  <Action filename="" wall="1" order="3" last="1"/>
</Task>)");
  REQUIRE(loop_until(p.loop, [&] { return p.events["base"].count("task_completed") == 1; }, 60));
  CHECK(p.status("base", task) == "completed");
  auto& base = p.events["base"];
  auto& ptu = p.events["ptu"];
  CHECK(base.count("remote_sent", "Look") == 1);
  CHECK(base.count("remote_done", "Look") == 1);
  CHECK(ptu.count("completed", "Look") == 1);
  CHECK(base.time_of("started", "After") >= ptu.time_of("completed", "Look"));
}

TEST_CASE("mutual: the original keeps its pool busy until the remote Action has finished") {
  Pools p({"base", "ptu"}, [](Stack& s) {
    s.write_action("Point.xml", sleep_action("Point", 2.0));
    s.write_action("Elsewhere.xml", sleep_action("Elsewhere", 0.5));
  });
  const auto task = p.add_task("base", one_entry_task("t", "Point.xml", R"(pool="ptu" remote="mutual")", 0.9));
  REQUIRE(loop_until(p.loop, [&] { return p.events["ptu"].count("started", "Point") == 1; }, 30));
  wpool::AddAction other;
  other.name = "Elsewhere";
  other.priority = 0.1;
  REQUIRE(call(p.loop, *p.clients["base"], other).ok());
  REQUIRE(loop_until(p.loop, [&] { return p.events["base"].count("completed", "Elsewhere") == 1; }, 60));
  CHECK(p.status("base", task) == "completed");
  auto& base = p.events["base"];
  auto& ptu = p.events["ptu"];
  // The original "ran" (held the base) until ptu's copy completed; only then could Elsewhere start.
  CHECK(base.time_of("completed", "Point") >= ptu.time_of("completed", "Point"));
  CHECK(base.time_of("started", "Elsewhere") >= ptu.time_of("completed", "Point"));
  // It held the base where it was: hal was asked for no reservation.
  auto hal = p.stack.client(p.loop, "hal");
  auto hs = call(p.loop, *hal, proto::wire::hal::State{});
  REQUIRE(hs.ok());
  CHECK(hs.value().reservations.empty());
}

TEST_CASE("mutual chain over three pools: base holds, ptu holds, arm runs; completion travels back link by link") {
  Pools p({"base", "ptu", "arm"}, [](Stack& s) { s.write_action("Chain.xml", sleep_action("Chain", 1.5, R"(objectID="1")", "arm")); });
  const auto task = p.add_task("base", one_entry_task("chain", "Chain.xml", R"(pool="ptu" remote="mutual")"));
  REQUIRE(loop_until(p.loop, [&] { return p.events["base"].count("task_completed") == 1; }, 60));
  CHECK(p.status("base", task) == "completed");
  auto& base = p.events["base"];
  auto& ptu = p.events["ptu"];
  auto& arm = p.events["arm"];
  CHECK(ptu.count("remote_sent", "Chain") == 1);  // ptu's copy is itself a mutual original
  CHECK(arm.count("completed", "Chain") == 1);
  CHECK(ptu.time_of("completed", "Chain") >= arm.time_of("completed", "Chain"));
  CHECK(base.time_of("completed", "Chain") >= ptu.time_of("completed", "Chain"));
  CHECK(arm.time_of("started", "Chain") - ptu.time_of("started", "Chain") >= 0);
}

TEST_CASE("kill -9 of a pool: its peers get errors, never a hang; Tasks that do not need it go on") {
  Pools p({"base", "ptu"}, [](Stack& s) {
    s.write_action("Slow.xml", sleep_action("Slow", 120.0));
    s.write_action("Local.xml", sleep_action("Local", 0.5));
  });
  const auto waiting = p.add_task("base", one_entry_task("waits", "Slow.xml", R"(pool="ptu" remote="monitored")"));
  REQUIRE(loop_until(p.loop, [&] { return p.events["ptu"].count("started", "Slow") == 1; }, 30));
  p.stack.kill9("pool.ptu");

  // A request to the dead pool: a timeout error within the client's bound.
  auto dead = p.stack.client(p.loop, "pool.ptu", 0.3, 1);
  const double t0 = runtime::Clock::wall_now();
  auto r = call(p.loop, *dead, wpool::ListTasks{});
  REQUIRE(!r.ok());
  CHECK(r.error().code == ErrorCode::Timeout);
  CHECK(runtime::Clock::wall_now() - t0 < 5);

  // Its heartbeats stop: the monitored Action it ran is reported failed, and its Task ends.
  REQUIRE(loop_until(p.loop, [&] { return p.status("base", waiting) == "failed"; }, 30));
  auto t = call(p.loop, *p.clients["base"], wpool::GetTask{{waiting}});
  REQUIRE(t.ok());
  REQUIRE(t.value().error.has_value());
  CHECK(t.value().error->message.find("ptu") != std::string::npos);
  // A new send to it fails at once with a clear error; a local Task completes meanwhile.
  const auto again = p.add_task("base", one_entry_task("again", "Slow.xml", R"(pool="ptu" remote="monitored")"));
  const auto local = p.add_task("base", one_entry_task("local", "Local.xml"));
  REQUIRE(loop_until(p.loop, [&] { return p.status("base", local) == "completed" && p.status("base", again) == "failed"; }, 30));
  auto a = call(p.loop, *p.clients["base"], wpool::GetTask{{again}});
  REQUIRE(a.value().error.has_value());
  CHECK(a.value().error->message.find("down") != std::string::npos);
}

TEST_CASE("AddRemoteAction and WaitRemote: an aPlan sends an Action to another pool and waits for its Task to end") {
  Pools p({"base", "ptu"}, [](Stack& s) {
    s.write_action("Look.xml", sleep_action("Look", 1.5));
    s.write_action("Delegate.xml", R"(<Action name="Delegate" objectID="1" time="2.0, 0.1">
  <Plan>
    <Parameter type="Integer" value="0" name="var_task"/>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0"/>
    <SingleTask name="PS_uTaskAddRemoteAction" category="PS" id="1">
      <Parameter type="String" value="ptu" name="pool"/>
      <Parameter type="String" value="Look.xml" name="filename"/>
      <ReturnValue type="Integer" value="var_task" name="taskID"/>
    </SingleTask>
    <SingleTask name="PS_uTaskWaitRemote" category="PS" id="2">
      <Parameter type="String" value="ptu" name="pool"/>
      <Parameter type="Integer" value="var_task" name="taskID"/>
      <Parameter type="Double" value="0.2" name="pollInterval"/>
    </SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="3"/>
    <Connections><Connect From="0" FromPos="3" To="1" ToPos="1"/><Connect From="1" FromPos="3" To="2" ToPos="1"/>
    <Connect From="2" FromPos="3" To="3" ToPos="1"/></Connections>
  </Plan>
</Action>
)");
  });
  wpool::AddAction add;
  add.name = "Delegate";
  REQUIRE(call(p.loop, *p.clients["base"], add).ok());
  REQUIRE(loop_until(p.loop, [&] {
    return p.events["base"].count("completed", "Delegate") + p.events["base"].count("failed", "Delegate") > 0;
  }, 60));
  for (const auto& e : p.events["base"].events)
    if (e.kind == "failed" && e.error) FAIL_CHECK("Delegate failed: " << e.error->message << " [" << e.error->source << "]");
  CHECK(p.events["base"].count("completed", "Delegate") == 1);
  CHECK(p.events["ptu"].count("completed", "Look") == 1);
  CHECK(p.events["base"].time_of("completed", "Delegate") >= p.events["ptu"].time_of("completed", "Look"));
}
