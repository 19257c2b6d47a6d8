// Preemption and the abort stages (thesis §5.1.1, §5.7.2; SPEC §1.2, §1.6): an interrupted Action
// is undone, goes back to the pool unchanged and restarts from its reservation.
#include <doctest/doctest.h>

#include <cmath>

#include "engine/fixtures.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::ActionStatus;
using engine::EventKind;

namespace {
// An Action whose ELstart adds EL 5 and whose ELfinal adds EL 6.
proto::Action with_els(proto::Action a) {
  proto::ElDef def;
  def.exe_filename = "human_too_close";
  def.threshold = 1.0;
  proto::ElInteraction add5;
  add5.el_id = 5;
  add5.header = def;
  a.el_start.push_back(add5);
  proto::ElInteraction add6;
  add6.el_id = 6;
  add6.header = def;
  a.el_final.push_back(add6);
  return a;
}
}  // namespace

TEST_CASE("a newly added higher-value Action interrupts the running one, which later restarts from its reservation") {
  PoolFixture f;
  const auto low = f.add(make_action("low", {2, 0}, 5.0), 0.0);
  f.loop.run_until(3.0);  // reserved at t=2, aPlan running
  REQUIRE(f.status(low) == ActionStatus::Running);
  REQUIRE(f.resource.calls.reserves.size() == 1);
  const auto high = f.add(make_action("high", {2, 1}, 1.0), 2.0);
  f.loop.run_until(3.0);
  CHECK(f.status(low) == ActionStatus::Waiting);  // undone, back in the pool unchanged
  CHECK(f.runner.records[0].aborts == 1);          // its interruption routine ran
  CHECK(f.events.count(EventKind::Interrupted, low) == 1);
  CHECK(f.events.last(EventKind::Interrupted)->detail.find("stage aPlan") != std::string::npos);
  CHECK(f.status(high) == ActionStatus::Reserving);
  f.loop.run_until(100);
  CHECK(f.events.completed() == std::vector<std::string>{"high", "low"});
  // low asked for its reservation again (from (2,1) back to (2,0)) and ran its aPlan in full.
  REQUIRE(f.resource.calls.reserves.size() == 3);
  CHECK(f.resource.calls.reserves[2] == std::vector<double>{2, 0});
  REQUIRE(f.runner.records.size() == 3);
  CHECK(f.runner.records[2].finished);
  CHECK(f.runner.records[2].ended - f.runner.records[2].started == doctest::Approx(5.0));
}

TEST_CASE("the wind-down term keeps a running Action when the newcomer is only slightly better") {
  PoolFixture f;
  const auto run = f.add(make_action("running", {0, 0}, 2.0), 1.0);
  f.loop.run_until(0.1);
  REQUIRE(f.status(run) == ActionStatus::Running);
  const auto next = f.add(make_action("newcomer", {0, 0}, 0.5), 1.03);
  f.loop.run_until(0.1);
  const auto* sel = f.events.last(EventKind::Selected);
  REQUIRE(sel);
  engine::CandidateTerms R{}, N{};
  for (const auto& T : sel->candidates) {
    if (T.action == run) R = T;
    if (T.action == next) N = T;
  }
  CHECK(N.t_w == doctest::Approx(2.0));  // stopping "running" costs all of its expected time again
  CHECK(R.t_p == doctest::Approx(1.9));  // "running" is scored by what is left of it
  CHECK(R.lambda > N.lambda);
  // Without the wind-down term the newcomer would have won:
  const double without = N.p + std::exp(-(N.t_p + N.t_r + std::sqrt(N.v_p + N.v_r)) / N.t_ave);
  CHECK(without > R.lambda);
  CHECK(sel->chosen->action == run);
  f.loop.run_until(10);
  CHECK(f.events.count(EventKind::Interrupted) == 0);
  CHECK(f.events.completed() == std::vector<std::string>{"running", "newcomer"});
}

TEST_CASE("abort stage: during reservation the motion is stopped") {
  PoolFixture f;
  const auto a = f.add(make_action("far", {10, 0}, 1.0), 0.0);
  f.loop.run_until(4.0);
  REQUIRE(f.status(a) == ActionStatus::Reserving);
  f.add(make_action("urgent", {0, 1}, 1.0), 5.0);
  f.loop.run_until(4.0);
  CHECK(f.resource.calls.cancels == 1);
  CHECK(f.resource.state().pose[0] == doctest::Approx(4.0));  // stopped where it was
  CHECK(f.runner.records.empty());                          // no aPlan ever started
  CHECK(f.events.last(EventKind::Interrupted)->detail.find("stage reservation") != std::string::npos);
  CHECK(f.status(a) == ActionStatus::Waiting);
}

TEST_CASE("abort stage: during ELstart it is finished, then undone as an aPlan abort") {
  PoolFixture f;
  f.els.hold = true;
  const auto a = f.add(with_els(make_action("guarded", {0, 0}, 3.0)), 0.0);
  f.loop.run_until(0.5);
  REQUIRE(f.status(a) == ActionStatus::ElStart);
  REQUIRE(f.els.starts(5) == 1);
  const auto urgent = f.add(make_action("urgent", {0, 0}, 1.0), 5.0);
  f.loop.run_until(1.0);
  CHECK(f.status(a) == ActionStatus::ElStart);  // blocking: not interrupted yet
  CHECK(f.status(urgent) == ActionStatus::Waiting);
  f.els.hold = false;
  f.els.release();
  f.loop.run_until(1.0);
  CHECK(f.runner.records.empty() == false);  // urgent's aPlan started ...
  CHECK(f.runner.records.size() == 1);       // ... and guarded's never did
  CHECK(f.els.stops(5) == 1);                // its ELstart interaction was reversed
  CHECK(f.els.running.count({f.pool->action(a)->task, 5}) == 0);
  CHECK(f.events.last(EventKind::Interrupted)->detail.find("stage ELstart") != std::string::npos);
  CHECK(f.status(a) == ActionStatus::Waiting);
}

TEST_CASE("abort stage: during the aPlan its interruption routine is called and ELstart is undone") {
  PoolFixture f;
  const auto a = f.add(with_els(make_action("guarded", {0, 0}, 3.0)), 0.0);
  f.loop.run_until(1.0);
  REQUIRE(f.status(a) == ActionStatus::Running);
  const auto task = f.pool->action(a)->task;
  REQUIRE(f.els.running.count({task, 5}) == 1);
  f.add(make_action("urgent", {0, 0}, 1.0), 5.0);
  f.loop.run_until(1.0);
  CHECK(f.runner.records[0].aborts == 1);
  CHECK(f.els.running.count({task, 5}) == 0);
  CHECK(f.els.starts(6) == 0);  // no ELfinal for an undone Action
  CHECK(f.status(a) == ActionStatus::Waiting);
}

TEST_CASE("abort stage: in the window after the aPlan it is not aborted and ELfinal runs") {
  PoolFixture f;
  const auto a = f.add(with_els(make_action("guarded", {0, 0}, 1.0)), 0.0);
  f.loop.run_until(0.5);
  f.els.hold = true;
  f.loop.run_until(1.01);  // aPlan done at 1.0, ELfinal waits for its acknowledgement
  REQUIRE(f.status(a) == ActionStatus::ElFinal);
  const auto urgent = f.add(make_action("urgent", {0, 0}, 1.0), 5.0);
  CHECK(f.pool->remove_action(a).ok());  // even removing it does not abort it now
  f.loop.run_until(1.02);
  CHECK(f.status(a) == ActionStatus::ElFinal);
  CHECK(f.status(urgent) == ActionStatus::Waiting);
  f.els.hold = false;
  f.els.release();
  f.loop.run_until(1.03);
  CHECK(!f.present(a));
  CHECK(f.events.count(EventKind::Completed, a) == 1);  // the effect is there
  CHECK(f.events.count(EventKind::Interrupted, a) == 0);
  CHECK(f.els.starts(6) == 1);
  CHECK(f.status(urgent) != ActionStatus::Waiting);  // and then the newcomer runs
}
