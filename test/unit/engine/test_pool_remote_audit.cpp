// What the audit of remote Actions found (issue 12, points 1, 2, 4, 5, 11): OR alternatives across
// pools, "sent and forgotten", pausing a Task with remote Actions, a set's remote entries sent when
// it opens, and remote notices that must match an outstanding remote Action.
#include <doctest/doctest.h>

#include <functional>
#include <map>
#include <vector>

#include "actionpool/engine/pool_network.hpp"
#include "engine/fixtures.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::ActionStatus;
using engine::EventKind;
using engine::TaskStatus;

namespace {

// The base pool's RemotePort: the PoolNetwork, with every send counted and, while `hold` is set,
// the acceptance held back until release() (the moment "while it is being sent").
class HoldingPort final : public engine::RemotePort {
 public:
  explicit HoldingPort(engine::PoolNetwork& net) : net_(net) {}
  void send(const engine::RemoteRequest& r, std::function<void(proto::Result<proto::Id>)> accepted) override {
    ++sends[r.action.name];
    if (!hold) {
      net_.send(r, std::move(accepted));
      return;
    }
    net_.send(r, [this, accepted](proto::Result<proto::Id> res) { held.push_back([accepted, res] { accepted(res); }); });
  }
  void remove(const std::string& pool, proto::Id id) override { net_.remove(pool, id); }
  void notify(const engine::RemoteNotice& n) override { net_.notify(n); }
  void release() {
    auto h = std::move(held);
    held.clear();
    for (auto& f : h) f();
  }
  std::map<std::string, int> sends;
  bool hold = false;
  std::vector<std::function<void()>> held;

 private:
  engine::PoolNetwork& net_;
};

struct Pools {
  hal::VirtualLoop loop;
  TestResource base_res{loop}, ptu_res{loop};
  ScriptedPlanRunner base_run{loop}, ptu_run{loop};
  engine::InMemoryStatsStore stats;
  engine::PoolNetwork net;
  HoldingPort port{net};
  RecordingObserver base_ev, ptu_ev;
  std::unique_ptr<engine::ActionPool> base, ptu;
  Pools() {
    auto cb = PoolFixture::default_config();
    auto cp = cb;
    cp.name = "ptu";
    base = std::make_unique<engine::ActionPool>(cb, loop, base_res, base_run, stats, nullptr, &port);
    ptu = std::make_unique<engine::ActionPool>(cp, loop, ptu_res, ptu_run, stats, nullptr, &net);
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
  static double at(const RecordingObserver& ev, EventKind kind, const std::string& name) {
    for (const auto& e : ev.events)
      if (e.kind == kind && e.name == name) return e.time;
    return -1;
  }
  proto::Id local_action(proto::Id task, const std::string& name) const {
    const auto info = base->task(task);
    for (auto id : info->actions)
      if (base->action(id)->name == name) return id;
    return 0;
  }
};

}  // namespace

// ---- point 1 -----------------------------------------------------------------------------------

TEST_CASE("OR across pools: the remote alternative completes while the local one runs its aPlan; the local one is aborted") {
  Pools p;
  auto t = make_task("t", 1.0, {entry(make_action("drive", {0, 0}, 10.0), 0),
                                Pools::remote(make_action("look", {0, 0}, 2.0), 0, proto::RemoteKind::Monitored)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.5);
  const auto drive = p.local_action(task, "drive");
  REQUIRE(drive != 0);
  REQUIRE(p.base->action(drive)->status == ActionStatus::Running);
  p.loop.run_until(3.0);  // look completed in the ptu at t=2
  CHECK(!p.base->action(drive));
  CHECK(!p.base->running());
  REQUIRE(p.base_run.records.size() == 1);
  CHECK(p.base_run.records[0].aborts == 1);  // its interruption routine ran
  CHECK(p.base_ev.count(EventKind::Interrupted, drive) == 1);
  p.loop.run_until(30);  // no crash when the aborted aPlan's time has come
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
  CHECK(p.base_ev.count(EventKind::Completed, drive) == 0);
}

TEST_CASE("OR across pools: the remote alternative completes while the local one is reserving; the reservation is cancelled") {
  Pools p;
  auto t = make_task("t", 1.0, {entry(make_action("drive far", {8, 0}, 1.0), 0),
                                Pools::remote(make_action("look", {0, 0}, 2.0), 0, proto::RemoteKind::Monitored)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.5);
  const auto drive = p.local_action(task, "drive far");
  REQUIRE(drive != 0);
  REQUIRE(p.base->action(drive)->status == ActionStatus::Reserving);
  p.loop.run_until(3.0);
  CHECK(!p.base->action(drive));
  CHECK(p.base_res.calls.cancels == 1);                       // the base stops driving
  CHECK(p.base_res.state().pose[0] == doctest::Approx(2.0).epsilon(0.05));  // where it stopped
  p.loop.run_until(30);
  CHECK(p.base_res.state().pose[0] < 3.0);
  CHECK(p.base_run.records.empty());
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
}

// ---- point 2 -----------------------------------------------------------------------------------

TEST_CASE("unmonitored: a Task paused while its Action is being sent, then resumed, sends it once") {
  Pools p;
  p.port.hold = true;
  auto t = make_task("t", 1.0, {Pools::remote(make_action("look", {0, 0}, 3.0), 0, proto::RemoteKind::Unmonitored),
                                wall_entry(1), entry(make_action("drive", {0, 0}, 1.0), 2)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(0.5);
  REQUIRE(p.port.sends["look"] == 1);
  REQUIRE(p.port.held.size() == 1);  // being sent
  REQUIRE(p.base->pause_task(task).ok());
  p.port.hold = false;
  p.port.release();  // the other pool accepted it: sent, and so done here
  p.loop.run_until(1.0);
  REQUIRE(p.base->resume_task(task).ok());
  p.loop.run_until(30);
  CHECK(p.port.sends["look"] == 1);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 1);
  CHECK(p.ptu_run.records.size() == 1);
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
}

// ---- point 4 -----------------------------------------------------------------------------------

TEST_CASE("pausing a Task aborts its monitored Action in the other pool; the Task holds its wall; resume runs it again") {
  Pools p;
  auto t = make_task("t", 1.0, {Pools::remote(make_action("look", {0, 0}, 5.0), 0, proto::RemoteKind::Monitored),
                                wall_entry(1), entry(make_action("drive", {0, 0}, 1.0), 2)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.0);
  REQUIRE(p.ptu->running());
  REQUIRE(p.base->pause_task(task).ok());
  p.loop.run_until(1.5);
  CHECK(!p.ptu->running());
  REQUIRE(p.ptu_run.records.size() == 1);
  CHECK(p.ptu_run.records[0].aborts == 1);  // aborted there
  p.loop.run_until(20);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 0);
  CHECK(p.base_ev.count(EventKind::Completed) == 0);  // did not pass its wall
  CHECK(p.base->task(task)->set == 0);
  REQUIRE(p.base->resume_task(task).ok());
  p.loop.run_until(40);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 1);  // re-run from the start
  CHECK(Pools::at(p.ptu_ev, EventKind::Completed, "look") == doctest::Approx(25.0));
  CHECK(p.base_ev.completed() == std::vector<std::string>{"look", "drive"});
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
}

TEST_CASE("pausing a Task aborts its mutual Action in the other pool; resume runs it again") {
  Pools p;
  auto t = make_task("t", 1.0, {Pools::remote(make_action("point", {0, 0}, 5.0), 0, proto::RemoteKind::Mutual),
                                wall_entry(1), entry(make_action("drive", {0, 0}, 1.0), 2)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.0);
  REQUIRE(p.ptu->running());
  REQUIRE(p.base->pause_task(task).ok());
  p.loop.run_until(1.5);
  CHECK(!p.ptu->running());
  CHECK(!p.base->running());
  p.loop.run_until(20);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 0);
  CHECK(p.base->task(task)->set == 0);
  REQUIRE(p.base->resume_task(task).ok());
  p.loop.run_until(40);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 1);
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
}

// ---- point 5 -----------------------------------------------------------------------------------

TEST_CASE("a set's remote entries are sent when it opens and run in parallel with the origin's own Action") {
  Pools p;
  auto t = make_task("t", 1.0, {entry(make_action("drive", {0, 0}, 1.0), 0),
                                Pools::remote(make_action("look", {0, 0}, 5.0), 1, proto::RemoteKind::Monitored),
                                Pools::remote(make_action("beep", {0, 0}, 8.0), 2, proto::RemoteKind::Unmonitored),
                                wall_entry(3), entry(make_action("next", {0, 0}, 1.0), 4)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(0.0);
  CHECK(p.port.sends["look"] == 1);  // at once, without waiting for the base to select them
  CHECK(p.port.sends["beep"] == 1);
  p.loop.run_until(40);
  // drive (1 s) ran on the base while the ptu ran look, then beep
  CHECK(Pools::at(p.base_ev, EventKind::Completed, "drive") == doctest::Approx(1.0));
  CHECK(Pools::at(p.ptu_ev, EventKind::Completed, "look") == doctest::Approx(5.0));
  CHECK(Pools::at(p.base_ev, EventKind::Started, "next") == doctest::Approx(5.0));
  CHECK(p.base->task(task)->status == TaskStatus::Completed);
  // the monitored placeholder never competed for the base
  for (const auto& e : p.base_ev.events)
    if (e.kind == EventKind::Selected)
      for (const auto& c : e.candidates) CHECK(p.base->action(c.action).value_or(engine::ActionInfo{}).name != "look");
}

TEST_CASE("a set's monitored entry sent at once still holds the wall, and its placeholder is removed with the Task") {
  Pools p;
  auto t = make_task("t", 1.0, {Pools::remote(make_action("look", {0, 0}, 5.0), 0, proto::RemoteKind::Monitored),
                                wall_entry(1), entry(make_action("next", {0, 0}, 1.0), 2)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(2.0);
  REQUIRE(p.ptu->size() == 1);
  REQUIRE(p.base->remove_task(task).ok());
  p.loop.run_until(2.5);
  CHECK(p.ptu->size() == 0);
  p.loop.run_until(30);
  CHECK(p.ptu_ev.count(EventKind::Completed) == 0);
  CHECK(p.base_ev.count(EventKind::Started) == 0);
}

// ---- point 11 ----------------------------------------------------------------------------------

TEST_CASE("a completion notice naming a local running Action is ignored") {
  PoolFixture f;
  const auto a = f.add(make_action("local", {0, 0}, 10.0), 1.0);
  f.loop.run_until(1.0);
  REQUIRE(f.status(a) == ActionStatus::Running);
  engine::RemoteNotice n;
  n.kind = engine::RemoteNotice::Kind::Completed;
  n.from_pool = "ptu";
  n.to_pool = "base";
  n.origin_action = a;
  n.remote_action = 0;
  f.pool->remote_notice(n);
  n.kind = engine::RemoteNotice::Kind::Failed;
  f.pool->remote_notice(n);
  f.loop.run_until(1.5);
  CHECK(f.present(a));
  CHECK(f.status(a) == ActionStatus::Running);
  CHECK(f.events.count(EventKind::Completed) == 0);
  CHECK(f.events.count(EventKind::Failed) == 0);
  f.loop.run_until(20);
  REQUIRE(f.runner.records.size() == 1);
  CHECK(f.runner.records[0].finished);  // ran to its own end
}

TEST_CASE("a remote notice from a pool other than the one that runs the Action is ignored") {
  Pools p;
  auto t = make_task("t", 1.0, {Pools::remote(make_action("look", {0, 0}, 5.0), 0, proto::RemoteKind::Monitored)});
  const auto task = p.base->add_task(t).value();
  p.loop.run_until(1.0);
  REQUIRE(p.ptu->size() == 1);
  const auto ph = p.base->task(task)->actions.at(0);
  const auto there = p.ptu->actions().at(0).id;
  engine::RemoteNotice n;
  n.kind = engine::RemoteNotice::Kind::Completed;
  n.from_pool = "arm";  // not where it was sent
  n.to_pool = "base";
  n.origin_action = ph;
  n.remote_action = there;
  p.base->remote_notice(n);
  n.from_pool = "ptu";
  n.remote_action = there + 100;  // not the Action it runs as
  p.base->remote_notice(n);
  p.loop.run_until(2.0);
  CHECK(p.base->action(ph));
  CHECK(p.base->action(ph)->status == ActionStatus::RemotePending);
  p.loop.run_until(20);
  CHECK(p.base->task(task)->status == TaskStatus::Completed);  // by the real notice, at t=5
  CHECK(Pools::at(p.base_ev, EventKind::Completed, "look") == doctest::Approx(5.0));
}
