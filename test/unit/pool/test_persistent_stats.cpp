// Learned execution statistics persist in PostgreSQL and survive restarts (SPEC §1.7): a pool
// learns aPlan and reservation times; a new store over the same database (a restarted service)
// gives a new pool those values as its t_p and t_ave.
#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <unistd.h>

#include "actionpool/pool/persistent_stats_store.hpp"
#include "engine/fixtures.hpp"
#include "pg_cluster.hpp"
#include "refusing_port.hpp"

using namespace actionpool;
using namespace actionpool::test;

TEST_CASE("learned statistics written by one pool are the start values of the next, through PostgreSQL") {
  PgTestDatabase db("poolstats");
  const auto measure = [] {
    auto a = make_action("Measure", {3, 4}, 10.0);  // prior time 10 s; it really takes 4 s
    a.lambda = 0.5;
    a.source_file = "tasks/actions/Measure.xml";
    return a;
  };
  double learned_plan = 0, learned_tave = 0;
  {
    auto store = pool::PersistentStatsStore::open(db.url()).value();
    hal::VirtualLoop loop;
    TestResource res(loop);
    ScriptedPlanRunner runner(loop);
    engine::ActionPool p(PoolFixture::default_config(), loop, res, runner, *store);
    engine::TaskStart s;
    s.parameters["duration"] = proto::Value(4.0);
    for (int i = 0; i < 8; ++i) {
      REQUIRE(p.add_task(make_task("m", 1.0, {entry(measure(), 0)}), s).ok());
      loop.run_until(loop.now() + 30);
    }
    auto st = p.plan_stats("Measure.xml");  // keyed by the Action file name
    REQUIRE(st);
    CHECK(st->count == 8);
    CHECK(st->mean == doctest::Approx(4.0).epsilon(0.01));
    learned_plan = st->mean;
    learned_tave = p.t_ave();
    CHECK(learned_tave != doctest::Approx(5.0));  // moved away from the configured initial value
    CHECK(store->failed_writes() == 0);
  }
  // what is in the database, read beside the library
  CHECK(std::stod(db.scalar("SELECT count(*) FROM learned_stats")) >= 2);

  auto store = pool::PersistentStatsStore::open(db.url()).value();
  REQUIRE(store->plan_time("Measure.xml"));
  CHECK(store->plan_time("Measure.xml")->mean == doctest::Approx(learned_plan));
  CHECK(store->plan_time("Measure.xml")->count == 8);
  hal::VirtualLoop loop;
  TestResource res(loop);
  ScriptedPlanRunner runner(loop);
  RecordingObserver obs;
  engine::ActionPool again(PoolFixture::default_config(), loop, res, runner, *store);
  again.add_observer(&obs);
  CHECK(again.t_ave() == doctest::Approx(learned_tave));
  REQUIRE(again.add_action(measure(), 1.0).ok());
  loop.run_until(loop.now());
  auto sel = obs.last(engine::EventKind::Selected);
  REQUIRE(sel);
  CHECK(sel->chosen->t_p == doctest::Approx(learned_plan));
}

TEST_CASE("a database that cannot be reached is an error naming it, not a crash") {
  const RefusingPort refusing;  // held for the whole test: nothing else can listen there
  const std::string url = "postgresql://postgres@127.0.0.1:" + std::to_string(refusing.port()) + "/nowhere?connect_timeout=2";
  auto r = pool::PersistentStatsStore::open(url);
  REQUIRE(!r.ok());
  CHECK(r.error().code == worldmodel::ErrorCode::Unavailable);
  CHECK(r.error().message.find("connecting to the world-model database") != std::string::npos);
}
