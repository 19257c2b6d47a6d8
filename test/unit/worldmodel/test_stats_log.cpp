// Learned statistics (SPEC §1.7) persist by key and survive a new connection; the execution log
// is append-only: the database refuses UPDATE, DELETE and TRUNCATE.
#include <cmath>

#include "actionpool/worldmodel/execution_log.hpp"
#include "actionpool/worldmodel/stats_store.hpp"
#include <doctest/doctest.h>

#include "pg_cluster.hpp"

namespace wm = actionpool::worldmodel;

TEST_CASE("learned statistics: save, load by key and scope, survive reopening, bad values refused") {
  actionpool::test::PgTestDatabase db("stats");
  {
    auto s = wm::PgStatsStore::open(db.url()).value();
    CHECK(!s.load(wm::StatScope::Action, "goto_kitchen").value());
    REQUIRE(s.save(wm::StatScope::Action, "goto_kitchen", {12.5, 4.0, 3}).ok());
    REQUIRE(s.save(wm::StatScope::Resource, "goto_kitchen", {1.0, 0.5, 7}).ok());  // same key, other scope
    REQUIRE(s.save(wm::StatScope::Action, "goto_kitchen", {13.0, 3.5, 4}).ok());   // overwrite
    REQUIRE(s.save(wm::StatScope::Action, "take_image", {2.0, 0.1, 1}).ok());
  }
  auto s = wm::PgStatsStore::open(db.url()).value();
  auto g = s.load(wm::StatScope::Action, "goto_kitchen").value();
  REQUIRE(g);
  CHECK(g->mean == 13.0);
  CHECK(g->variance == 3.5);
  CHECK(g->count == 4);
  CHECK(s.load(wm::StatScope::Resource, "goto_kitchen").value()->count == 7);
  auto all = s.load_all(wm::StatScope::Action).value();
  CHECK(all.size() == 2);
  CHECK(all.at("take_image").mean == 2.0);

  const std::string before = db.scalar("SELECT string_agg(t::text, '|' ORDER BY key, scope) FROM learned_stats t");
  auto e = s.save(wm::StatScope::Action, "goto_kitchen", {std::nan(""), 1, 1});
  REQUIRE(!e.ok());
  CHECK(e.error().message == "statistics of 'goto_kitchen': mean is not finite");
  CHECK(s.save(wm::StatScope::Action, "goto_kitchen", {1, -1, 1}).error().code == wm::ErrorCode::InvalidArgument);
  CHECK(!s.save(wm::StatScope::Action, "", {1, 1, 1}).ok());
  CHECK(!s.save(wm::StatScope::Action, "x", {1, 1, -3}).ok());
  CHECK(db.scalar("SELECT string_agg(t::text, '|' ORDER BY key, scope) FROM learned_stats t") == before);
  REQUIRE(s.erase(wm::StatScope::Action, "take_image").ok());
  CHECK(!s.load(wm::StatScope::Action, "take_image").value());
}

TEST_CASE("the execution log appends and reads in order, and refuses UPDATE, DELETE and TRUNCATE") {
  actionpool::test::PgTestDatabase db("exelog");
  auto log = wm::ExecutionLog::open(db.url()).value();
  wm::LogEntry e;
  e.time = 12.5;
  e.resource = "base";
  e.task_id = 7;
  e.action_id = 3;
  e.event = "selected";
  e.detail = R"({"value": 0.8, "estimate": [4.2, 0.3]})";
  auto id1 = log.append(e).value();
  e.event = "started";
  e.action_id.reset();
  e.detail = "{}";
  auto id2 = log.append(e).value();
  CHECK(id2 > id1);
  auto rows = log.read().value();
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].event == "selected");
  CHECK(rows[0].task_id == 7);
  CHECK(rows[0].action_id == 3);
  CHECK(rows[0].detail.find("\"value\": 0.8") != std::string::npos);
  CHECK(!rows[1].action_id);
  CHECK(log.read(id1).value().size() == 1);

  const std::string before = db.scalar("SELECT string_agg(t::text, '|' ORDER BY id) FROM execution_log t");
  auto refused = [&](const std::string& sql) {
    try {
      db.exec(sql);
      FAIL("the database accepted: " << sql);
    } catch (const std::exception& ex) {
      CHECK_MESSAGE(std::string(ex.what()).find("execution_log is append-only") != std::string::npos, ex.what());
    }
  };
  refused("UPDATE execution_log SET event = 'forged'");
  refused("DELETE FROM execution_log");
  refused("TRUNCATE execution_log");
  CHECK(db.scalar("SELECT string_agg(t::text, '|' ORDER BY id) FROM execution_log t") == before);

  wm::LogEntry bad = e;
  bad.detail = "[1, 2";
  auto r = log.append(bad);
  REQUIRE(!r.ok());
  CHECK(r.error().message == "execution log: detail is not a JSON object");
  bad = e;
  bad.time = std::nan("");
  CHECK(!log.append(bad).ok());
  CHECK(log.read().value().size() == 2);
}

TEST_CASE("text with NUL or invalid UTF-8 is refused by the statistics store and the execution log") {
  actionpool::test::PgTestDatabase db("stats_text");
  auto store = wm::PgStatsStore::open(db.url());
  REQUIRE(store.ok());
  REQUIRE(store->save(wm::StatScope::Action, "goto", wm::LearnedStat{1.0, 0.5, 3}).ok());
  // "goto\0evil" used to be truncated to "goto" and overwrite its statistics.
  auto evil = store->save(wm::StatScope::Action, std::string_view("goto\0evil", 9), wm::LearnedStat{99.0, 0.5, 1});
  REQUIRE(!evil.ok());
  CHECK(evil.error().code == wm::ErrorCode::InvalidArgument);
  CHECK(evil.error().message.find("statistics key contains a NUL byte") != std::string::npos);
  auto kept = store->load(wm::StatScope::Action, "goto");
  REQUIRE(kept.ok());
  REQUIRE(kept->has_value());
  CHECK((*kept)->mean == 1.0);
  CHECK_FALSE(store->save(wm::StatScope::Action, "bad\xc3", wm::LearnedStat{1.0, 0.5, 1}).ok());
  CHECK_FALSE(store->load(wm::StatScope::Action, std::string_view("goto\0", 5)).ok());
  std::string key;
  for (int i = 0; i < 400; ++i) key += "\xc3\xa4";  // 400 characters, 800 bytes: within 500 characters
  CHECK(store->save(wm::StatScope::Action, key, wm::LearnedStat{1.0, 0.5, 1}).ok());

  auto log = wm::ExecutionLog::open(db.url());
  REQUIRE(log.ok());
  wm::LogEntry e;
  e.time = 1;
  e.resource = "base";
  e.event = std::string("start\0x", 7);
  auto r = log->append(e);
  REQUIRE(!r.ok());
  CHECK(r.error().message == "execution log: event contains a NUL byte (at byte 5)");
  e.event = "start";
  e.resource = "b\xff" "ase";
  CHECK_FALSE(log->append(e).ok());
  e.resource = "base";
  e.detail = R"({"note": "a\u0000b"})";
  auto nul_detail = log->append(e);
  REQUIRE(!nul_detail.ok());
  CHECK(nul_detail.error().message.find("NUL") != std::string::npos);
  CHECK(nul_detail.error().message.find("jsonb") == std::string::npos);  // our words, not the server's
  e.detail = "{}";
  e.time = 1e300;
  CHECK_FALSE(log->append(e).ok());
  auto all = log->read(0, 10);
  REQUIRE(all.ok());
  CHECK(all->empty());
}
