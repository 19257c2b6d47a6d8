// Schema migrations: applied once each, in order, in one transaction each; applying again is a
// no-op; processes starting at once are safe (advisory lock); an edited applied migration is refused.
#include <thread>

#include "actionpool/worldmodel/migrations.hpp"
#include <doctest/doctest.h>

#include "pg_cluster.hpp"
#include "refusing_port.hpp"

namespace wm = actionpool::worldmodel;

namespace {
std::string schema_fingerprint(const actionpool::test::PgTestDatabase& db) {
  return db.scalar(
      "SELECT md5(string_agg(table_name || '.' || column_name || ':' || data_type, ',' ORDER BY table_name, column_name))"
      " FROM information_schema.columns WHERE table_schema = 'public'") +
         "/" + db.scalar("SELECT string_agg(version || name || checksum, ',' ORDER BY version) FROM schema_migrations") +
         "/" + db.scalar("SELECT count(*) FROM objects");
}
}  // namespace

TEST_CASE("migrations applied twice are a no-op") {
  actionpool::test::PgTestDatabase db("migrate_twice");
  auto first = wm::migrate(db.url()).value();
  CHECK(first.applied == std::vector<std::string>{"001_world_model.sql", "002_learned_stats.sql", "003_execution_log.sql",
                                                 "005_archive.sql"});
  CHECK(first.version == 5);
  const std::string after_first = schema_fingerprint(db);
  auto second = wm::migrate(db.url()).value();
  CHECK(second.applied.empty());
  CHECK(second.version == 5);
  CHECK(schema_fingerprint(db) == after_first);
  CHECK(db.scalar("SELECT count(*) FROM schema_migrations") == "4");
}

TEST_CASE("processes migrating at the same moment apply each migration exactly once") {
  actionpool::test::PgTestDatabase db("migrate_race");
  std::vector<std::thread> threads;
  std::vector<std::size_t> applied(4);
  std::vector<std::string> errors(4);
  for (std::size_t i = 0; i < 4; ++i)
    threads.emplace_back([&, i] {
      auto r = wm::migrate(db.url());
      if (r.ok()) applied[i] = r->applied.size();
      else errors[i] = r.error().message;
    });
  for (auto& t : threads) t.join();
  for (const auto& e : errors) CHECK_MESSAGE(e.empty(), e);
  CHECK(applied[0] + applied[1] + applied[2] + applied[3] == 4);
  CHECK(db.scalar("SELECT count(*) FROM schema_migrations") == "4");
  CHECK(db.scalar("SELECT count(*) FROM objects") == "2");
}

TEST_CASE("an applied migration that changed is refused") {
  actionpool::test::PgTestDatabase db("migrate_changed");
  REQUIRE(wm::migrate(db.url()).ok());
  db.exec("UPDATE schema_migrations SET checksum = 'feedface' WHERE version = 2");
  auto r = wm::migrate(db.url());
  REQUIRE(!r.ok());
  CHECK(r.error().message == "migration 002_learned_stats.sql was changed after it was applied; add a new migration instead");
}

TEST_CASE("an unreachable database is a clear error, not a crash") {
  const actionpool::test::RefusingPort refusing;  // bound, never listening: nothing can answer
  auto r = wm::migrate("postgresql://postgres@127.0.0.1:" + std::to_string(refusing.port()) + "/nothing?connect_timeout=2");
  REQUIRE(!r.ok());
  CHECK(r.error().code == wm::ErrorCode::Unavailable);
  CHECK(r.error().message.find("connecting to the world-model database") == 0);
}
