// Learned execution statistics (thesis §5.2, SPEC §1.7): exponentially weighted mean and variance
// of aPlan times per Action definition (XML lambda = weight, time = prior) and of reservation
// times per resource (t_ave), kept behind StatsStore.
#include <doctest/doctest.h>

#include <cmath>

#include "engine/fixtures.hpp"

using namespace actionpool;
using namespace actionpool::test;

TEST_CASE("RunningStat: exponentially weighted mean and variance") {
  engine::RunningStat s{10.0, 4.0, 0};
  s.add(20.0, 0.5);
  CHECK(s.mean == doctest::Approx(15.0));
  CHECK(s.var == doctest::Approx(0.5 * (4.0 + 0.5 * 100.0)));
  CHECK(s.count == 1);
}

TEST_CASE("the learned mean converges to the observed aPlan times, from the XML prior") {
  PoolFixture f;
  auto a = make_action("Measure", {0, 0}, 10.0);  // prior: time="10, 0"
  a.lambda = 0.3;
  engine::TaskStart s;
  s.parameters["duration"] = proto::Value(4.0);  // it really takes 4 s
  auto t = make_task("m", 1.0, {entry(a, 0)});
  for (int i = 0; i < 30; ++i) {
    REQUIRE(f.pool->add_task(t, s).ok());
    f.loop.run_until(f.loop.now() + 10);
  }
  auto st = f.pool->plan_stats("Measure");
  REQUIRE(st);
  CHECK(st->count == 30);
  CHECK(st->mean == doctest::Approx(4.0).epsilon(0.01));
  CHECK(st->var < 0.1);
  // written through to the store (the PostgreSQL store implements the same interface)
  CHECK(f.stats.plan_time("Measure")->mean == doctest::Approx(st->mean));
  // and it is what selection uses as t_p
  REQUIRE(f.pool->add_task(t, s).ok());
  f.loop.run_until(f.loop.now());
  CHECK(f.events.last(engine::EventKind::Selected)->chosen->t_p == doctest::Approx(st->mean));
}

TEST_CASE("t_ave follows the resource's reservation times; stored statistics are the start values") {
  engine::InMemoryStatsStore store;
  store.put_plan_time("Known.xml", {7.0, 1.0, 12});
  {
    hal::VirtualLoop loop;
    TestResource res(loop);
    ScriptedPlanRunner runner(loop);
    auto cfg = PoolFixture::default_config();
    cfg.t_ave_initial = 5.0;
    cfg.reservation_lambda = 0.5;
    engine::ActionPool pool(cfg, loop, res, runner, store);
    CHECK(pool.t_ave() == doctest::Approx(5.0));
    REQUIRE(pool.add_action(make_action("go", {2, 0}, 1.0), 1.0).ok());  // reservation takes 2 s
    loop.run_until(10);
    CHECK(pool.t_ave() == doctest::Approx(3.5));
    CHECK(store.reservation_time("base")->mean == doctest::Approx(3.5));
    auto known = make_action("Known", {0, 0}, 1.0);  // prior 1 s, but 7 s were learned before
    known.source_file = "tasks/actions/Known.xml";
    RecordingObserver obs;
    pool.add_observer(&obs);
    REQUIRE(pool.add_action(known, 1.0).ok());
    loop.run_until(10);
    CHECK(obs.last(engine::EventKind::Selected)->chosen->t_p == doctest::Approx(7.0));
    CHECK(obs.last(engine::EventKind::Selected)->chosen->v_p == doctest::Approx(1.0));
  }
  // a new pool over the same store starts from what was learned (survives restarts)
  hal::VirtualLoop loop2;
  TestResource res2(loop2);
  ScriptedPlanRunner runner2(loop2);
  engine::ActionPool again(PoolFixture::default_config(), loop2, res2, runner2, store);
  CHECK(again.t_ave() == doctest::Approx(store.reservation_time("base")->mean));
}
