// Change events: gap-free sequence numbers in commit order, snapshot + changes for late joiners,
// a feed woken by NOTIFY, pruning that tells a reader it fell behind.
#include <atomic>
#include <thread>

#include "actionpool/worldmodel/change_feed.hpp"
#include "wm_fixture.hpp"

TEST_CASE("every change gets the next sequence number with its kind and the object's version") {
  WmFixture f("changes_seq");
  CHECK(f.model.sequence().value() == 0);
  auto a = f.make("a", 0, 1, 1);
  REQUIRE(f.model.update(a.id, [](wm::Object& o) { o.name = "a2"; }).ok());
  REQUIRE(f.model.remove(a.id).ok());
  auto c = f.model.changes_since(0).value();
  REQUIRE(c.size() == 3);
  CHECK(c[0].seq == 1);
  CHECK(c[0].kind == wm::ChangeKind::Created);
  CHECK(c[0].version == 1);
  CHECK(c[1].seq == 2);
  CHECK(c[1].kind == wm::ChangeKind::Updated);
  CHECK(c[1].version == 2);
  CHECK(c[2].kind == wm::ChangeKind::Deleted);
  CHECK(c[2].object == a.id);
  CHECK(f.model.changes_since(2).value().size() == 1);
  CHECK(f.model.sequence().value() == 3);

  // Refused writes take no number.
  CHECK(!f.model.update(a.id, [](wm::Object&) {}).ok());
  CHECK(f.model.sequence().value() == 3);
}

TEST_CASE("a late joiner takes a snapshot, then applies the changes after its sequence number") {
  WmFixture f("changes_snapshot");
  f.make("a", 0, 1, 1);
  auto b = f.make("b", 0, 2, 2);
  auto snap = f.model.snapshot().value();
  CHECK(snap.seq == 2);
  CHECK(snap.objects.size() == 4);
  REQUIRE(f.model.update(b.id, [](wm::Object& o) { o.place.x = 5; }).ok());
  auto after = f.model.changes_since(snap.seq).value();
  REQUIRE(after.size() == 1);
  CHECK(after[0].object == b.id);
  CHECK(after[0].version == 2);

  REQUIRE(f.model.prune_changes(2).ok());
  auto behind = f.model.changes_since(0);
  REQUIRE(!behind.ok());
  CHECK(behind.error().code == wm::ErrorCode::Conflict);
  CHECK(behind.error().message.find("were pruned; take a snapshot") != std::string::npos);
  CHECK(f.model.changes_since(2).value().size() == 1);
}

TEST_CASE("the change feed wakes on NOTIFY and returns every change of another connection in order") {
  WmFixture f("changes_feed");
  auto feed = wm::ChangeFeed::open(f.db.url(), f.model.sequence().value()).value();
  auto none = feed.next(std::chrono::milliseconds(20));
  REQUIRE(none.ok());
  CHECK(none->empty());

  const std::string url = f.db.url();
  constexpr int kWrites = 50;
  // The writer starts once the reader is about to wait, and the reader waits far longer than the
  // whole test may take: only a NOTIFY can wake it in time. (With LISTEN broken, next() returned
  // on its short timeout and read the table, so the old version passed anyway.)
  constexpr auto kWait = std::chrono::seconds(120);
  std::atomic<bool> reader_waiting{false};
  std::string writer_error;
  std::thread writer([&] {
    auto m = wm::WorldModel::open(url);
    if (!m.ok()) {
      writer_error = m.error().message;
      return;
    }
    while (!reader_waiting) std::this_thread::yield();
    for (int i = 0; i < kWrites && writer_error.empty(); ++i) {
      wm::Object o;
      o.node = 0;
      if (auto r = m->create(o); !r.ok()) writer_error = r.error().message;
    }
  });
  std::vector<wm::Change> seen;
  const auto started = std::chrono::steady_clock::now();
  while (seen.size() < kWrites && std::chrono::steady_clock::now() - started < kWait) {
    reader_waiting = true;
    auto r = feed.next(kWait);
    if (!r.ok()) {
      FAIL_CHECK(r.error().message);
      break;
    }
    seen.insert(seen.end(), r->begin(), r->end());
  }
  const auto took = std::chrono::steady_clock::now() - started;
  writer.join();
  CHECK_MESSAGE(writer_error.empty(), writer_error);
  CHECK(took < kWait / 2);  // woken by NOTIFY, not by the timeout
  REQUIRE(seen.size() == kWrites);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    CHECK(seen[i].seq == static_cast<std::int64_t>(i + 1));
    CHECK(seen[i].kind == wm::ChangeKind::Created);
  }
  CHECK(feed.last_seq() == kWrites);
}

TEST_CASE("old change records are pruned automatically beyond keep_changes") {
  actionpool::test::PgTestDatabase db("changes_keep");
  wm::WorldModel::Options opt;
  opt.keep_changes = 1500;
  auto m = wm::WorldModel::open(db.url(), opt).value();
  std::vector<wm::Object> many(2500);
  for (auto& o : many) o.node = 0;
  REQUIRE(m.create_all(many).ok());
  CHECK(m.sequence().value() == 2500);
  CHECK(db.scalar("SELECT count(*) FROM wm_changes") == "1500");
  auto behind = m.changes_since(999);
  REQUIRE(!behind.ok());
  CHECK(behind.error().code == wm::ErrorCode::Conflict);
  auto kept = m.changes_since(1000).value();
  REQUIRE(kept.size() == 1500);
  CHECK(kept.front().seq == 1001);
  CHECK(kept.back().seq == 2500);
}
