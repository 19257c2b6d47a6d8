// Remote Actions between pools (thesis §5.6.1; SPEC §1.4) over the in-process PoolNetwork:
// unmonitored, monitored and mutual semantics, and a pool that is down.
#include <doctest/doctest.h>

#include "actionpool/engine/pool_network.hpp"
#include "engine/fixtures.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::ActionStatus;
using engine::EventKind;
using engine::TaskStatus;

namespace {
struct TwoPools {
  hal::VirtualLoop loop;
  TestResource base_res{loop}, ptu_res{loop};
  ScriptedPlanRunner runner{loop};
  engine::InMemoryStatsStore stats;
  engine::PoolNetwork net;
  RecordingObserver base_ev, ptu_ev;
  std::unique_ptr<engine::ActionPool> base, ptu;
  explicit TwoPools(int retry_limit = 1) {
    auto cb = PoolFixture::default_config();
    cb.retry_limit = retry_limit;
    auto cp = cb;
    cp.name = "ptu";
    base = std::make_unique<engine::ActionPool>(cb, loop, base_res, runner, stats, nullptr, &net);
    ptu = std::make_unique<engine::ActionPool>(cp, loop, ptu_res, runner, stats, nullptr, &net);
    base->add_observer(&base_ev);
    ptu->add_observer(&ptu_ev);
    net.attach(*base);
    net.attach(*ptu);
  }
  static proto::TaskEntry remote(proto::Action a, int order, proto::RemoteKind kind) {
    auto e = entry(std::move(a), order);
    e.pool = "ptu";
    e.remote = kind;
    return e;
  }
  double completed_at(const RecordingObserver& ev, const std::string& name) const {
    for (const auto& e : ev.events)
      if (e.kind == EventKind::Completed && e.name == name) return e.time;
    return -1;
  }
  double started_at(const RecordingObserver& ev, const std::string& name) const {
    for (const auto& e : ev.events)
      if (e.kind == EventKind::Started && e.name == name) return e.time;
    return -1;
  }
};
}  // namespace

TEST_CASE("unmonitored: sent and forgotten; the Task continues; removing the Task leaves it in the remote pool") {
  TwoPools p;
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("look", {0, 0}, 10.0), 0, proto::RemoteKind::Unmonitored),
                                wall_entry(1), entry(make_action("drive", {0, 0}, 1.0), 2), wall_entry(3),
                                entry(make_action("drive2", {0, 0}, 20.0), 4)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(2.0);
  CHECK(p.ptu->size() == 1);  // it is there ...
  CHECK(p.completed_at(p.base_ev, "drive") == doctest::Approx(1.0));  // ... and the Task went on at once
  REQUIRE(p.base->remove_task(task).ok());
  p.loop.run_until(3.0);
  CHECK(p.ptu->size() == 1);  // stays in the remote pool
  p.loop.run_until(20);
  CHECK(p.completed_at(p.ptu_ev, "look") == doctest::Approx(10.0));
}

TEST_CASE("monitored: a placeholder holds the Task at the wall until the remote Action completes") {
  TwoPools p;
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("look", {0, 0}, 5.0), 0, proto::RemoteKind::Monitored),
                                wall_entry(1), entry(make_action("drive", {0, 0}, 1.0), 2)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.0);
  const auto ph = p.base->task(task)->actions.at(0);
  CHECK(p.base->action(ph)->status == ActionStatus::RemotePending);
  CHECK(!p.base->running());  // the base is free meanwhile
  const auto other = p.base->add_action(make_action("other", {0, 0}, 1.0), 0.0).value();
  p.loop.run_until(100);
  CHECK(!p.base->action(other));
  const double look_done = p.completed_at(p.ptu_ev, "look");
  CHECK(look_done == doctest::Approx(5.0));
  CHECK(p.started_at(p.base_ev, "drive") >= look_done);
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
}

TEST_CASE("monitored: removing the placeholder removes the remote Action") {
  TwoPools p;
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("look", {0, 0}, 5.0), 0, proto::RemoteKind::Monitored)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.0);
  REQUIRE(p.ptu->size() == 1);
  const auto ph = p.base->task(task)->actions.at(0);
  REQUIRE(p.base->remove_action(ph).ok());
  p.loop.run_until(1.0);
  CHECK(p.ptu->size() == 0);
  CHECK(p.ptu_ev.count(EventKind::Interrupted) == 1);  // it was running there: aborted by stage
  p.loop.run_until(100);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 0);
}

TEST_CASE("monitored: interrupted in the remote pool it is treated like any Action there") {
  TwoPools p;
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("look", {0, 0}, 5.0), 0, proto::RemoteKind::Monitored)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.0);
  REQUIRE(p.ptu->add_action(make_action("urgent look", {0, 0}, 2.0), 9.0).ok());
  p.loop.run_until(100);
  CHECK(p.ptu_ev.completed() == std::vector<std::string>{"urgent look", "look"});
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
  CHECK(p.base_ev.count(EventKind::Interrupted) == 0);
}

TEST_CASE("mutual: the original keeps its resource until the remote Action has finished") {
  TwoPools p;
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("point camera", {0, 0}, 5.0), 0, proto::RemoteKind::Mutual)});
  const auto task = p.base->add_task(t).value();
  const auto other = p.base->add_action(make_action("elsewhere", {3, 0}, 1.0), 0.5).value();
  p.loop.run_until(2.0);
  const auto orig = p.base->task(task)->actions.at(0);
  REQUIRE(p.base->running());
  CHECK(p.base->running()->id == orig);
  CHECK(p.base->action(other)->status == ActionStatus::Waiting);
  CHECK(p.base_res.calls.reserves.empty());  // holds the base where it is
  p.loop.run_until(100);
  CHECK(p.completed_at(p.base_ev, "point camera") == doctest::Approx(5.0));
  CHECK(p.started_at(p.base_ev, "elsewhere") > 5.0);
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
}

TEST_CASE("mutual: if the remote one is interrupted, the original is restarted") {
  TwoPools p;
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("point camera", {0, 0}, 5.0), 0, proto::RemoteKind::Mutual)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(2.0);
  const auto orig = p.base->task(task)->actions.at(0);
  REQUIRE(p.ptu->add_action(make_action("urgent look", {0, 0}, 1.0), 9.0).ok());
  p.loop.run_until(2.0);
  CHECK(p.base_ev.count(EventKind::Interrupted, orig) == 1);
  p.loop.run_until(100);
  CHECK(p.base_ev.count(EventKind::RemoteSent, orig) == 2);  // sent again after the restart
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
  CHECK(p.ptu->size() == 0);
}

TEST_CASE("mutual: removing the original removes the remote one") {
  TwoPools p;
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("point camera", {0, 0}, 5.0), 0, proto::RemoteKind::Mutual)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(2.0);
  REQUIRE(p.ptu->size() == 1);
  REQUIRE(p.base->remove_task(task).ok());
  p.loop.run_until(2.0);
  CHECK(p.ptu->size() == 0);
  p.loop.run_until(100);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 0);
}

TEST_CASE("remote send to a pool that is down fails the sending Action; other Tasks continue") {
  TwoPools p(0);
  p.net.set_down("ptu", true);
  auto t = make_task("needs ptu", 1.0, {TwoPools::remote(make_action("look", {0, 0}, 5.0), 0, proto::RemoteKind::Monitored)});
  const auto task = p.base->add_task(t).value();
  const auto other = p.base->add_task(make_task("base only", 0.5, {entry(make_action("drive", {1, 0}, 1.0), 0)})).value();
  const bool settled = p.loop.run_until_true([&] { return p.base->task(task)->status == TaskStatus::Failed; }, 10.0);
  CHECK(settled);
  CHECK(p.loop.now() < 0.1);  // answered at once, no hang
  REQUIRE(!p.base->errors().empty());
  CHECK(p.base->errors().front().error.message.find("pool 'ptu' is down") != std::string::npos);
  p.loop.run_until(100);
  CHECK(p.base->task(other)->status == TaskStatus::Completed);
}

TEST_CASE("remote Action failing in the remote pool fails the original") {
  TwoPools p(0);
  auto a = make_action("look", {0, 0}, 1.0);
  auto t = make_task("t", 1.0, {TwoPools::remote(a, 0, proto::RemoteKind::Monitored)});
  t.parameters.push_back({"fail", proto::ValueType::String, "fatal", "", 0});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(100);
  CHECK(p.base->task(task)->status == TaskStatus::Failed);
  CHECK(p.base->task(task)->error->message == "scripted fatal error");
}

TEST_CASE("a remote pool that goes down while running a monitored Action fails it at the origin") {
  TwoPools p(0);
  auto t = make_task("t", 1.0, {TwoPools::remote(make_action("look", {0, 0}, 50.0), 0, proto::RemoteKind::Monitored),
                                wall_entry(1), entry(make_action("drive", {0, 0}, 1.0), 2)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(5.0);
  REQUIRE(p.base->task(task)->status == TaskStatus::Active);
  p.net.set_down("ptu", true);
  p.loop.run_until(5.0);
  CHECK(p.base->task(task)->status == TaskStatus::Failed);
  CHECK(p.base->task(task)->error->message.find("went down") != std::string::npos);
}

TEST_CASE("mutual Actions chain across several pools: each holds its resource until the last one ends") {
  hal::VirtualLoop loop;
  TestResource base_res(loop), ptu_res(loop), arm_res(loop);
  ScriptedPlanRunner runner(loop);
  engine::InMemoryStatsStore stats;
  engine::PoolNetwork net;
  auto cb = PoolFixture::default_config();
  auto cp = cb, ca = cb;
  cp.name = "ptu";
  ca.name = "arm";
  engine::ActionPool base(cb, loop, base_res, runner, stats, nullptr, &net);
  engine::ActionPool ptu(cp, loop, ptu_res, runner, stats, nullptr, &net);
  engine::ActionPool arm(ca, loop, arm_res, runner, stats, nullptr, &net);
  RecordingObserver base_ev, arm_ev;
  base.add_observer(&base_ev);
  arm.add_observer(&arm_ev);
  net.attach(base);
  net.attach(ptu);
  net.attach(arm);
  auto grasp = make_action("grasp", {0, 0}, 5.0);
  grasp.pool = "arm";  // the Action sent to the ptu names the next pool of the chain
  auto t = make_task("t", 1.0, {TwoPools::remote(grasp, 0, proto::RemoteKind::Mutual)});
  const auto task = base.add_task(t).value();
  loop.run_until(2.0);
  REQUIRE(base.running());
  REQUIRE(ptu.running());
  CHECK(ptu.running()->remote == proto::RemoteKind::Mutual);
  CHECK(ptu.running()->remote_pool == "arm");
  CHECK(arm.running());
  CHECK(runner.records.size() == 1);  // only the last link runs an aPlan
  loop.run_until(100);
  CHECK(base.task(task)->status == TaskStatus::Completed);
  CHECK(ptu.size() == 0);
  CHECK(arm.size() == 0);
  double arm_done = -1, base_done = -1;
  for (const auto& e : arm_ev.events)
    if (e.kind == EventKind::Completed) arm_done = e.time;
  for (const auto& e : base_ev.events)
    if (e.kind == EventKind::Completed) base_done = e.time;
  CHECK(arm_done == doctest::Approx(5.0));
  CHECK(base_done >= arm_done);
  // removing the original removes the whole chain
  const auto t2 = base.add_task(t).value();
  loop.run_until(102);
  REQUIRE(arm.size() == 1);
  REQUIRE(base.remove_task(t2).ok());
  loop.run_until(102.1);
  CHECK(ptu.size() == 0);
  CHECK(arm.size() == 0);
}
