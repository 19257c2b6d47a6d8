// The pool service as processes (actionpool-pool beside actionpool-hal over ipc://): Tasks in two
// pools at once with their reservations served by hal, a hardware uTask of an aPlan executed in
// hal, every engine event on the pool's stream, and bad input that changes nothing.
#include <doctest/doctest.h>

#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "actionpool/proto/wire/hal.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "stack.hpp"

using namespace actionpool;
using namespace actionpool::test;
namespace wpool = proto::wire::pool;
namespace whal = proto::wire::hal;
using proto::ErrorCode;

namespace {

std::optional<wpool::TaskInfo> task_of(runtime::Loop& loop, runtime::Client& c, proto::Id id) {
  auto t = call(loop, c, wpool::GetTask{{id}});
  if (!t.ok()) return std::nullopt;
  return t.value();
}

}  // namespace

TEST_CASE("two Tasks in two pools at once; the base's reservation is served by hal") {
  Stack stack({"base", "ptu"}, 4.0);
  stack.write_action("BaseWork.xml", sleep_action("BaseWork", 2.0, R"(location="2.2, 6.0" sigma="0.2, 0.2")"));
  stack.write_action("PtuWork.xml", sleep_action("PtuWork", 2.0));
  stack.start("hal");
  stack.start("pool.base");
  stack.start("pool.ptu");
  runtime::Loop loop(stack.clock());
  auto base = stack.client(loop, "pool.base");
  auto ptu = stack.client(loop, "pool.ptu");
  PoolEvents base_ev, ptu_ev;
  auto s1 = stack.subscribe_pool(loop, "base", base_ev);
  auto s2 = stack.subscribe_pool(loop, "ptu", ptu_ev);
  REQUIRE(loop_until(loop, [&] { return s1->synced() && s2->synced(); }, 20));

  wpool::AddTask tb, tp;
  tb.xml = one_entry_task("tb", "BaseWork.xml");
  tp.xml = one_entry_task("tp", "PtuWork.xml");
  auto b = call(loop, *base, tb);
  auto p = call(loop, *ptu, tp);
  REQUIRE(b.ok());
  REQUIRE(p.ok());
  REQUIRE(loop_until(loop, [&] { return base_ev.count("task_completed") == 1 && ptu_ev.count("task_completed") == 1; }, 60));

  CHECK(task_of(loop, *base, b.value().task)->status == "completed");
  CHECK(task_of(loop, *ptu, p.value().task)->status == "completed");
  // At once: each pool's Action started before the other's completed.
  CHECK(base_ev.time_of("started", "BaseWork") < ptu_ev.time_of("completed", "PtuWork"));
  CHECK(ptu_ev.time_of("started", "PtuWork") < base_ev.time_of("completed", "BaseWork"));
  // The base drove there through hal first; the ptu's Action (objectID 1) needed no reservation.
  CHECK(base_ev.count("reserving", "BaseWork") == 1);
  CHECK(base_ev.count("reserved", "BaseWork") == 1);
  // Selected carries the λ terms of its candidates and the chosen one.
  bool terms = false;
  for (const auto& e : base_ev.events)
    if (e.kind == "selected" && e.chosen && !e.candidates.empty()) terms = e.candidates.front().t_ave > 0;
  CHECK(terms);
  auto hal = stack.client(loop, "hal");
  auto hs = call(loop, *hal, whal::State{});
  REQUIRE(hs.ok());
  bool reserved_by_pool = false;
  int ptu_reservations = 0;
  for (const auto& r : hs.value().reservations) {
    reserved_by_pool |= r.owner.rfind("pool.base", 0) == 0 && r.phase == "done" && r.resource == "base";
    ptu_reservations += r.resource == "ptu";
  }
  CHECK(reserved_by_pool);
  CHECK(ptu_reservations == 0);
}

TEST_CASE("a hardware uTask of an aPlan runs in hal; a flow uTask runs in the pool") {
  Stack stack({"base"}, 4.0);
  stack.write_action("Greet.xml", R"(<Action name="Greet" objectID="1" time="1.0, 0.1">
  <Plan>
    <SingleTask name="STARTSTATE" category="FlowControl" id="0"/>
    <SingleTask name="PS_uTaskSay" category="PS" id="1"><Parameter type="String" value="hello" name="text"/></SingleTask>
    <SingleTask name="PS_uTaskSleep" category="PS" id="2"><Parameter type="Double" value="0.2" name="sleepTime"/></SingleTask>
    <SingleTask name="FINALSTATE" category="FlowControl" id="3"/>
    <Connections><Connect From="0" FromPos="3" To="1" ToPos="1"/><Connect From="1" FromPos="3" To="2" ToPos="1"/>
    <Connect From="2" FromPos="3" To="3" ToPos="1"/></Connections>
  </Plan>
</Action>
)");
  stack.start("hal");
  stack.start("pool.base");
  runtime::Loop loop(stack.clock());
  auto base = stack.client(loop, "pool.base");
  PoolEvents ev;
  auto sub = stack.subscribe_pool(loop, "base", ev);
  REQUIRE(loop_until(loop, [&] { return sub->synced(); }, 20));
  wpool::AddAction add;
  add.name = "Greet";
  auto a = call(loop, *base, add);
  REQUIRE(a.ok());
  REQUIRE(loop_until(loop, [&] { return ev.count("completed", "Greet") == 1 || ev.count("failed", "Greet") > 0; }, 30));
  CHECK(ev.count("completed", "Greet") == 1);
  auto hal = stack.client(loop, "hal");
  auto hs = call(loop, *hal, whal::State{}).value();
  int says = 0, sleeps = 0;
  for (const auto& u : hs.utasks) {
    says += u.name == "PS_uTaskSay" && u.phase == "done" && u.owner.rfind("pool.base", 0) == 0;
    sleeps += u.name == "PS_uTaskSleep";
  }
  CHECK(says == 1);
  CHECK(sleeps == 0);  // Sleep is a flow uTask: it ran in the pool
}

TEST_CASE("pool: malformed, oversized, unknown-type and wrong-version requests get error replies and change nothing") {
  Stack stack({"base"}, 4.0);
  stack.write_action("Long.xml", sleep_action("Long", 600.0));
  stack.start("hal");
  stack.start("pool.base");
  runtime::Loop loop(stack.clock());
  auto base = stack.client(loop, "pool.base");
  wpool::AddTask t;
  t.xml = one_entry_task("long", "Long.xml");
  REQUIRE(call(loop, *base, t).ok());
  REQUIRE(loop_until(loop, [&] {
    auto s = call(loop, *base, wpool::State{});
    return s.ok() && s.value().running.has_value();
  }, 20));
  auto before = call(loop, *base, wpool::State{}).value();

  zmq::context_t ctx;
  zmq::socket_t dealer(ctx, zmq::socket_type::dealer);
  dealer.set(zmq::sockopt::linger, 0);
  dealer.connect(stack.requests("pool.base"));
  auto send_and_read = [&](const std::string& text) -> proto::wire::Json {
    zmq::multipart_t m;
    m.addstr(text);
    m.send(dealer);
    zmq::pollitem_t item{dealer.handle(), 0, ZMQ_POLLIN, 0};
    REQUIRE(zmq::poll(&item, 1, std::chrono::milliseconds(10000)) > 0);
    zmq::multipart_t r(dealer);
    return proto::wire::Json::parse(r.popstr());
  };
  const std::string big(16u << 20, 'x');
  const std::vector<std::pair<std::string, std::string>> cases{
      {R"({"v":1,"id":"m1","type":"pool.add_task","body":{"name":)", "bad_request"},
      {R"({"v":1,"id":"m2","type":"pool.add_task","body":{"name":"patrol","xml":"<Task/>"}})", "bad_request"},
      {R"({"v":1,"id":"m3","type":"pool.set_priority","body":{"task":1,"priority":"high"}})", "bad_request"},
      {R"({"v":1,"id":"m4","type":"pool.remove_task","body":{"task":0}})", "bad_request"},
      {R"({"v":1,"id":"m5","type":"pool.set_policy","body":{"policy":"random"}})", "bad_request"},
      {R"({"v":1,"id":"m6","type":"pool.add_task","body":{"xml":"<Task name=\"x\"><Action filename=\"Nope.xml\" order=\"0\"/></Task>"}})", "bad_request"},
      {R"({"v":1,"id":"m7","type":"pool.launch","body":{}})", "unknown_type"},
      {R"({"v":1,"id":"m8","type":"hal.reserve","body":{}})", "unknown_type"},
      {R"({"v":3,"id":"m9","type":"pool.pause","body":{}})", "unsupported_version"},
      {R"({"v":1,"id":"m10","type":"pool.add_task","body":{"xml":")" + big + R"("}})", "too_large"},
      {R"({"v":1,"id":"m11","type":"pool.remove_task","body":{"task":99}})", "not_found"},
      {R"({"v":1,"id":"m12","type":"pool.get_action","body":{"action":99}})", "not_found"},
      {R"({"v":1,"id":"m13","type":"pool.remote_remove","body":{"action":99}})", "not_found"},
  };
  for (const auto& [text, code] : cases) {
    CAPTURE(text.substr(0, 160));
    auto reply = send_and_read(text);
    CHECK(reply["ok"] == false);
    CHECK(reply["error"]["code"] == code);
  }
  auto after = call(loop, *base, wpool::State{}).value();
  CHECK(after.position == before.position);  // not one event
  CHECK(after.tasks == before.tasks);
  CHECK(after.actions == before.actions);
  CHECK(after.paused == before.paused);
  CHECK(after.policy == before.policy);
}
