// Two writers on two connections lose no update; the batched observation writer applies every
// observation, in fewer transactions, with the same result as one by one; change numbers stay
// gap-free under concurrency.
#include <mutex>
#include <thread>

#include "actionpool/worldmodel/observation_writer.hpp"
#include "wm_fixture.hpp"

using doctest::Approx;

TEST_CASE("two concurrent writers (two threads, two connections) lose no update") {
  WmFixture f("conc_writers");
  wm::Object o;
  o.node = 0;
  o.weight = 0;
  auto counter = f.model.create(o).value();
  auto target = f.make("shared", 0, 0, 0);
  const std::string url = f.db.url();
  constexpr int kEach = 150;
  // No REQUIRE or .value() on a thread: a failure there aborts the binary instead of being
  // reported. Each worker records its first error; the test checks them after join().
  std::string errors[2];
  auto worker = [&](int which) {
    auto opened = wm::WorldModel::open(url);
    if (!opened.ok()) {
      errors[which] = opened.error().message;
      return;
    }
    auto& m = opened.value();
    for (int i = 0; i < kEach; ++i) {
      auto r = m.update(counter.id, [](wm::Object& x) { *x.weight += 1; });
      if (!r.ok()) {
        errors[which] = r.error().message;
        return;
      }
      wm::Observation obs;
      obs.object = target.id;
      obs.time = 2000 + i;
      obs.sensor = wm::ExistenceModel{0.9, 0.1};
      obs.detected = (i + which) % 2 == 0;
      if (auto seen = m.observe(obs); !seen.ok()) {
        errors[which] = seen.error().message;
        return;
      }
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  CHECK_MESSAGE(errors[0].empty(), errors[0]);
  CHECK_MESSAGE(errors[1].empty(), errors[1]);
  auto c = f.model.get(counter.id).value();
  CHECK(*c.weight == 2 * kEach);
  CHECK(c.version == 1 + 2 * kEach);
  CHECK(f.model.get(target.id)->version == 1 + 2 * kEach);

  auto changes = f.model.changes_since(0, 100000).value();
  REQUIRE(!changes.empty());
  for (std::size_t i = 0; i < changes.size(); ++i) CHECK(changes[i].seq == static_cast<std::int64_t>(i + 1));
  CHECK(f.model.sequence().value() == static_cast<std::int64_t>(changes.size()));
}

TEST_CASE("the observation writer batches commits and applies every observation in order") {
  WmFixture f("conc_batch");
  std::vector<wm::Object> targets;
  for (int i = 0; i < 20; ++i) {
    wm::Object o;
    o.node = 0;
    o.existence = 0.5;
    o.time = 1000;
    o.place_var = wm::PoseVariance{1, 1, 1, 1, 1, 1, 0, 0, 0};
    targets.push_back(o);
  }
  targets = f.model.create_all(targets).value();

  wm::ObservationWriter::Options opt;
  opt.max_batch = 250;
  opt.max_delay = std::chrono::milliseconds(50);
  std::vector<std::string> rejected;
  opt.on_reject = [&](const wm::Observation&, const wm::Error& e) { rejected.push_back(e.message); };
  auto writer = wm::ObservationWriter::start(f.db.url(), opt).value();

  // Expected result, computed here with the pure functions, one observation at a time.
  std::map<wm::Id, double> existence, x, var_x;
  for (const auto& t : targets) {
    existence[t.id] = 0.5;
    x[t.id] = 0;
    var_x[t.id] = 1;
  }
  constexpr int kCount = 2000;
  for (int i = 0; i < kCount; ++i) {
    wm::Observation o;
    o.object = targets[static_cast<std::size_t>(i) % targets.size()].id;
    o.time = 1000 + i * 0.01;
    o.detected = i % 7 != 0;
    o.sensor = wm::ExistenceModel{0.8, 0.05};
    if (o.detected) {
      double m = (i % 10) * 0.1;
      o.position = wm::PositionMeasurement{wm::Gaussian3{{m, 0, 0}, {0.5, 0, 0, 0, 0.5, 0, 0, 0, 0.5}}, wm::kWorldId};
      auto g = wm::fuse(wm::Gaussian1{x[o.object], var_x[o.object]}, wm::Gaussian1{m, 0.5});
      x[o.object] = g.mean;
      var_x[o.object] = g.var;
    }
    existence[o.object] = wm::update_existence(existence[o.object], o.detected, o.sensor);
    REQUIRE(writer->submit(o).ok());
  }
  wm::Observation unknown;
  unknown.object = 99999;
  unknown.time = 1;
  REQUIRE(writer->submit(unknown).ok());
  REQUIRE(writer->flush().ok());
  auto stats = writer->stats();
  CHECK(stats.submitted == kCount + 1);
  CHECK(stats.applied == kCount);
  CHECK(stats.rejected == 1);
  CHECK(stats.batches >= kCount / opt.max_batch);
  CHECK(stats.batches < 100);  // batched, not one transaction per observation
  REQUIRE(rejected.size() == 1);
  CHECK(rejected[0].find("99999") != std::string::npos);

  for (const auto& t : targets) {
    auto o = f.model.get(t.id).value();
    CHECK(o.existence == Approx(existence[t.id]).epsilon(1e-12));
    CHECK(o.place.x == Approx(x[t.id]).epsilon(1e-9));
    CHECK(o.place_var.x == Approx(var_x[t.id]).epsilon(1e-9));
  }
}

TEST_CASE("when the database goes away, every observation the writer drops reaches on_reject") {
  WmFixture f("conc_outage");
  auto target = f.make("seen", 0, 0, 0);
  wm::ObservationWriter::Options opt;
  opt.max_batch = 50;
  std::mutex m;
  std::size_t rejected = 0;
  std::string last;
  opt.on_reject = [&](const wm::Observation&, const wm::Error& e) {
    std::lock_guard lk(m);
    ++rejected;
    last = e.message;
  };
  auto writer = wm::ObservationWriter::start(f.db.url(), opt);
  REQUIRE(writer.ok());
  // The outage: the server ends the writer's connection (as when it is killed).
  f.db.exec("SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname = current_database()"
            " AND pid <> pg_backend_pid()");
  constexpr std::size_t kCount = 120;
  for (std::size_t i = 0; i < kCount; ++i) {
    wm::Observation o;
    o.object = target.id;
    o.time = 2000 + static_cast<double>(i);
    o.sensor = wm::ExistenceModel{0.9, 0.1};
    REQUIRE((*writer)->submit(o).ok());
  }
  const auto flushed = (*writer)->flush();
  REQUIRE(!flushed.ok());  // the batch that met the outage failed as a whole
  CHECK(flushed.error().code == wm::ErrorCode::Unavailable);
  const auto stats = (*writer)->stats();
  CHECK(stats.rejected > 0);
  CHECK(stats.applied + stats.rejected == kCount);  // later batches may go through a new connection
  std::lock_guard lk(m);
  CHECK(rejected == stats.rejected);  // was 0: the count went up, the callback never came
  CHECK_FALSE(last.empty());
}
