// Action selection (thesis eq. 5.1, SPEC §1.2): the λ terms, the policies, focus, aging,
// placeholders, batch estimates and object targets.
#include <doctest/doctest.h>

#include <cmath>
#include <map>

#include "engine/fixtures.hpp"
#include "engine/map_locator.hpp"

using namespace actionpool;
using namespace actionpool::test;
using engine::EventKind;

TEST_CASE("eq. 5.1: λ terms of an idle pool's candidate") {
  PoolFixture f;
  const auto id = f.add(make_action("A", {3, 4}, 2.0), 1.0);
  f.loop.run_until(0.0);
  const auto* sel = f.events.last(EventKind::Selected);
  REQUIRE(sel);
  REQUIRE(sel->candidates.size() == 1);
  const auto& T = sel->candidates[0];
  CHECK(T.action == id);
  CHECK(T.p == doctest::Approx(1.0));
  CHECK(T.t_p == doctest::Approx(2.0));
  CHECK(T.v_p == doctest::Approx(0.0));
  CHECK(T.t_r == doctest::Approx(5.0));    // distance 5 at 1 m/s
  CHECK(T.v_r == doctest::Approx(0.25));   // (0.1 · 5)²
  CHECK(T.t_w == doctest::Approx(0.0));    // idle pool: no wind-down
  CHECK(T.t_ave == doctest::Approx(5.0));
  CHECK(T.t == doctest::Approx(2.0 + 5.0 + std::sqrt(0.25)));
  CHECK(T.lambda == doctest::Approx(1.0 + std::exp(-7.5 / 5.0)));
  CHECK(f.status(id) == engine::ActionStatus::Reserving);
}

TEST_CASE("eq. 5.1: the running Action has t_r = 0 once reserved; the others pay the wind-down") {
  PoolFixture f;
  const auto a = f.add(make_action("A", {1, 0}, 10.0), 1.0);
  f.loop.run_until(2.0);  // reserved at t=1, aPlan running since
  REQUIRE(f.status(a) == engine::ActionStatus::Running);
  const auto b = f.add(make_action("B", {0, 2}, 1.0), 0.0);
  f.loop.run_until(2.0);
  const auto* sel = f.events.last(EventKind::Selected);
  REQUIRE(sel);
  REQUIRE(sel->candidates.size() == 2);
  std::map<proto::Id, engine::CandidateTerms> by;
  for (const auto& T : sel->candidates) by[T.action] = T;
  CHECK(by[a].running);
  CHECK(by[a].t_r == 0.0);
  CHECK(by[a].t_w == 0.0);
  // A is scored by what is left of it: t_p (10) − 1 s of its aPlan = 9
  CHECK(by[a].t_p == doctest::Approx(9.0));
  CHECK(by[a].t == doctest::Approx(9.0));
  // the others pay the cost of stopping A: all of its expected time, t_r at start (1) + t_p (10)
  CHECK(by[b].t_w == doctest::Approx(11.0));
  CHECK(by[b].t_r == doctest::Approx(std::sqrt(1.0 + 4.0)));
  CHECK(by[b].t == doctest::Approx(1.0 + std::sqrt(5.0) + 11.0 + std::sqrt(0.0 + 0.01 * 5.0 + 0.01 * 1.0)));
  CHECK(sel->chosen->action == a);
}

TEST_CASE("wind-down: static fallback when the running Action has no expected time") {
  auto cfg = PoolFixture::default_config();
  cfg.static_wind_down = 3.0;
  cfg.static_wind_down_var = 1.0;
  PoolFixture f(cfg);
  auto slow = make_action("Unknown", {0, 0}, 5.0);
  slow.time_mean = 0;  // no prior: nothing known about how long it takes
  f.add(slow, 1.0);
  f.loop.run_until(1.0);
  const auto b = f.add(make_action("B", {0, 0}, 1.0), 0.0);
  f.loop.run_until(1.0);
  const auto* sel = f.events.last(EventKind::Selected);
  REQUIRE(sel);
  for (const auto& T : sel->candidates)
    if (T.action == b) {
      CHECK(T.t_w == doctest::Approx(3.0));
      CHECK(T.v_w == doctest::Approx(1.0));
    }
}

TEST_CASE("greedy: max λ, ties broken by age then id") {
  PoolFixture f;
  f.pool->pause();  // collect candidates first
  const auto a = f.add(make_action("A", {2, 0}, 1.0), 0.5);
  const auto b = f.add(make_action("B", {0, 2}, 1.0), 0.5);  // same λ as A, younger id
  const auto c = f.add(make_action("C", {10, 0}, 1.0), 0.5);  // farther: lower λ
  f.pool->resume();
  f.loop.run_until(0.0);
  const auto* sel = f.events.last(EventKind::Selected);
  REQUIRE(sel);
  CHECK(sel->chosen->action == a);
  f.loop.run_until(100);
  CHECK(f.events.completed() == std::vector<std::string>{"A", "B", "C"});
  (void)b;
  (void)c;
}

TEST_CASE("greedy: higher priority wins over a shorter context switch") {
  PoolFixture f;
  f.pool->pause();
  f.add(make_action("near", {0.5, 0}, 1.0), 0.0);
  const auto far = f.add(make_action("far", {10, 0}, 1.0), 1.0);
  f.pool->resume();
  f.loop.run_until(0.0);
  CHECK(f.events.last(EventKind::Selected)->chosen->action == far);
}

namespace {
std::vector<std::string> roulette_order(std::uint64_t seed) {
  auto cfg = PoolFixture::default_config();
  cfg.policy = engine::SelectionPolicy::Roulette;
  cfg.seed = seed;
  PoolFixture f(cfg);
  f.pool->pause();
  for (int i = 0; i < 8; ++i) f.add(make_action("R" + std::to_string(i), {0, 0}, 1.0), 1.0 + 0.01 * i);
  f.pool->resume();
  f.loop.run_until(1000);
  return f.events.completed();
}
}  // namespace

TEST_CASE("roulette: reproducible with a seed, different with another, not just greedy") {
  const auto a = roulette_order(42);
  const auto b = roulette_order(42);
  const auto c = roulette_order(7);
  REQUIRE(a.size() == 8);
  CHECK(a == b);
  CHECK(a != c);
  std::vector<std::string> greedy{"R7", "R6", "R5", "R4", "R3", "R2", "R1", "R0"};
  CHECK((a != greedy || c != greedy));
}

TEST_CASE("exploratory: λ is reduced by how often that Action definition was selected") {
  auto cfg = PoolFixture::default_config();
  cfg.policy = engine::SelectionPolicy::Exploratory;
  cfg.exploration_weight = 0.2;
  PoolFixture f(cfg);
  for (int i = 0; i < 3; ++i) f.add(make_action("Often", {0, 0}, 1.0), 0.0);
  f.loop.run_until(10);
  REQUIRE(f.events.completed().size() == 3);
  f.pool->pause();
  const auto often = f.add(make_action("Often", {0, 0}, 1.0), 0.1);   // λ higher by 0.1 ...
  const auto rare = f.add(make_action("Rare", {0, 0}, 1.0), 0.0);
  f.pool->resume();
  f.loop.run_until(10);
  const auto* sel = f.events.last(EventKind::Selected);
  REQUIRE(sel);
  std::map<proto::Id, engine::CandidateTerms> by;
  for (const auto& T : sel->candidates) by[T.action] = T;
  CHECK(by[often].lambda > by[rare].lambda);
  CHECK(by[often].score == doctest::Approx(by[often].lambda - 0.2 * std::log1p(3.0)));
  CHECK(by[rare].score == doctest::Approx(by[rare].lambda));
  CHECK(sel->chosen->action == rare);  // ... but it was picked three times already

  // The same situation under greedy picks the higher λ.
  f.pool->set_policy(engine::SelectionPolicy::Greedy);
  CHECK(f.events.last(EventKind::PolicyChanged)->detail == "greedy");
}

namespace {
// A high-priority Action arrives every second (each takes 2 s); one low-priority Action waits.
double starved_completion(double aging_rate) {
  auto cfg = PoolFixture::default_config();
  cfg.aging_rate = aging_rate;
  PoolFixture f(cfg);
  const auto low = f.add(make_action("low", {0, 0}, 2.0), 0.0);
  for (int i = 0; i < 60; ++i)
    f.loop.call_at(i, [&f, i] { CHECK(f.pool->add_action(make_action("high" + std::to_string(i), {0, 0}, 2.0), 1.0).ok()); });
  double done = -1;
  f.loop.run_until_true([&] {
    if (!f.present(low) && done < 0) done = f.loop.now();
    return done >= 0;
  }, 60.0);
  return done;
}
}  // namespace

TEST_CASE("aging lets a starved Action run") {
  CHECK(starved_completion(0.0) < 0);  // never within 60 s
  const double t = starved_completion(0.1);
  CHECK(t > 0);
  CHECK(t < 40.0);
}

TEST_CASE("focus bonus: once a Task's first Action starts, the Task sticks") {
  for (double bonus : {0.0, 0.1}) {
    auto cfg = PoolFixture::default_config();
    cfg.focus_bonus = bonus;
    PoolFixture f(cfg);
    auto t1 = make_task("T1", 0.5, {entry(make_action("A", {0, 0}, 2.0), 0), wall_entry(1), entry(make_action("B", {0, 0}, 2.0), 2)});
    const auto task1 = f.add_task(t1);
    f.loop.run_until(0.5);
    f.add(make_action("C", {0, 0}, 2.0), 0.55);
    f.loop.run_until(100);
    const auto order = f.events.completed();
    REQUIRE(order.size() == 3);
    if (bonus > 0) {
      CHECK(order == std::vector<std::string>{"A", "B", "C"});
      CHECK(f.events.count(EventKind::PriorityChanged) >= 1);
    } else {
      CHECK(order == std::vector<std::string>{"A", "C", "B"});
    }
    (void)task1;
  }
}

TEST_CASE("placeholder Actions are never selected") {
  PoolFixture f;
  const auto task = f.add_task(make_task("T", 5.0, {}));  // empty tPlan: completes at once
  CHECK(f.pool->task(task)->status == engine::TaskStatus::Completed);
  const auto t2 = f.add_task(make_task("hold", 5.0, {entry(make_action("work", {1, 0}, 1.0), 0)}));
  const auto ph = f.pool->add_placeholder(t2, "waiting for remote").value();
  const auto low = f.add(make_action("low", {1, 0}, 1.0), 0.0);
  f.loop.run_until(100);
  CHECK(f.status(ph) == engine::ActionStatus::Placeholder);
  for (const auto& e : f.events.events)
    if (e.kind == EventKind::Selected) {
      CHECK(e.chosen->action != ph);
      for (const auto& T : e.candidates) CHECK(T.action != ph);
    }
  CHECK(!f.present(low));  // the rest ran
  CHECK(f.pool->task(t2)->status == engine::TaskStatus::Active);  // held by the placeholder
  CHECK(f.pool->remove_action(ph).ok());
  f.loop.run_until(101);
  CHECK(f.pool->task(t2)->status == engine::TaskStatus::Completed);
}

TEST_CASE("one estimate_batch call per selection over all candidates") {
  PoolFixture f;
  std::vector<proto::TaskEntry> es;
  for (int i = 0; i < 5; ++i) es.push_back(entry(make_action("A" + std::to_string(i), {double(i + 1), 0}, 1.0), i));
  f.add_task(make_task("five", 1.0, es));
  f.loop.run_until(0.0);
  CHECK(f.events.count(EventKind::Selected) == 1);  // five additions, one selection
  CHECK(f.resource.calls.batches == 1);
  CHECK(f.resource.calls.batch_size == 5);
}

TEST_CASE("object targets are resolved by the resource; objectID=1 needs no reservation; unknown objects are skipped") {
  MapLocator loc;
  loc.poses[7] = hal::ObjectPose{6, 8, 0, 0};
  hal::VirtualLoop loop;
  TestResource res(loop, {0, 0}, &loc);
  ScriptedPlanRunner runner(loop);
  engine::InMemoryStatsStore stats;
  RecordingObserver obs;
  engine::ActionPool pool(PoolFixture::default_config(), loop, res, runner, stats);
  pool.add_observer(&obs);

  auto self = make_action("compute", {}, 1.0);
  self.object_id = 1;
  auto obj = make_action("visit", {}, 1.0);
  obj.object_id = 7;
  auto ghost = make_action("ghost", {}, 1.0);
  ghost.object_id = 99;
  pool.pause();
  const auto s = pool.add_action(self, 0.0).value();
  const auto o = pool.add_action(obj, 1.0).value();
  const auto g = pool.add_action(ghost, 5.0).value();
  pool.resume();
  loop.run_until(0.0);
  const auto* sel = obs.last(EventKind::Selected);
  REQUIRE(sel);
  std::map<proto::Id, engine::CandidateTerms> by;
  for (const auto& T : sel->candidates) by[T.action] = T;
  CHECK(by[o].t_r == doctest::Approx(10.0));  // |(6, 8)| from the world model
  CHECK(by[s].t_r == 0.0);
  CHECK(!by[g].reachable);
  CHECK(sel->chosen->action == o);  // the unreachable one is not selectable despite p = 5
  loop.run_until(11.5);
  REQUIRE(res.calls.reserve_objects.size() == 1);
  CHECK(res.calls.reserve_objects[0] == std::optional<proto::Id>(7));
  CHECK(res.state().pose[0] == doctest::Approx(6.0));
  loop.run_until(20);
  CHECK(!pool.action(s).has_value());     // ran without a reservation
  CHECK(res.calls.reserves.size() == 1);  // only the object target was reserved
  CHECK(pool.action(g).has_value());
}
