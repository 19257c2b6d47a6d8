// Two writers on two connections lose no update; the batched observation writer applies every
// observation, in fewer transactions, with the same result as one by one; change numbers stay
// gap-free under concurrency.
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
  auto worker = [&](int which) {
    auto m = wm::WorldModel::open(url).value();
    for (int i = 0; i < kEach; ++i) {
      auto r = m.update(counter.id, [](wm::Object& x) { *x.weight += 1; });
      REQUIRE(r.ok());
      wm::Observation obs;
      obs.object = target.id;
      obs.time = 2000 + i;
      obs.sensor = wm::ExistenceModel{0.9, 0.1};
      obs.detected = (i + which) % 2 == 0;
      REQUIRE(m.observe(obs).ok());
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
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
