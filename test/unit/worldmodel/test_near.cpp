// "Within r of a point" in world coordinates on 10,000 random objects, some under rotated
// parents: exactly the brute-force set, nearest first, through the index.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "wm_fixture.hpp"

TEST_CASE("near-point query returns exactly the brute-force set on 10,000 random objects") {
  WmFixture f("near_10k");
  std::mt19937_64 rng(20101);
  std::uniform_real_distribution<double> coord(-50, 50), height(0, 2), heading(-3.14, 3.14), local(-3, 3);

  // Parents: the robot and five tables, each turned about z (planar, as in the office worlds).
  struct Frame { wm::Id id; double x, y, z, g; };
  std::vector<Frame> frames;
  REQUIRE(f.model.update(wm::kRobotId, [](wm::Object& r) { r.place = wm::Pose{3, -4, 0, 0, 0, 0.8}; }).ok());
  frames.push_back({wm::kRobotId, 3, -4, 0, 0.8});
  std::vector<wm::Object> tables;
  for (int i = 0; i < 5; ++i) {
    wm::Object t;
    t.id = 100 + i;
    t.node = 0;
    t.name = "table" + std::to_string(i);
    t.place = wm::Pose{coord(rng), coord(rng), 0.7, 0, 0, heading(rng)};
    tables.push_back(t);
    frames.push_back({t.id, t.place.x, t.place.y, t.place.z, t.place.g});
  }
  REQUIRE(f.model.create_all(tables).ok());

  // Where each object is in the world, computed here independently of the library.
  std::vector<wm::Object> objs;
  std::vector<std::array<double, 3>> where;
  for (int i = 0; i < 10000; ++i) {
    wm::Object o;
    o.id = 1000 + i;
    o.cls = i % 3 == 0 ? "human" : "object";
    if (i % 4 == 0) {
      const Frame& p = frames[static_cast<std::size_t>(i / 4) % frames.size()];
      double lx = local(rng), ly = local(rng), lz = height(rng);
      o.node = p.id;
      o.place = wm::Pose{lx, ly, lz, 0, 0, 0};
      where.push_back({p.x + std::cos(p.g) * lx - std::sin(p.g) * ly, p.y + std::sin(p.g) * lx + std::cos(p.g) * ly,
                       p.z + lz});
    } else {
      o.node = 0;
      o.place = wm::Pose{coord(rng), coord(rng), height(rng), 0, 0, 0};
      where.push_back({o.place.x, o.place.y, o.place.z});
    }
    objs.push_back(o);
  }
  auto created = f.model.create_all(objs);
  REQUIRE_MESSAGE(created.ok(), created.error().message);
  CHECK(f.model.count().value() == 2 + 5 + 10000);

  f.db.exec("ANALYZE objects");
  std::string plan = f.db.lines(
      "EXPLAIN SELECT id FROM objects WHERE point(world_x, world_y) <@ box(point(0, 0), point(1, 1))");
  CHECK_MESSAGE(plan.find("objects_world_xy") != std::string::npos, plan);

  int nonempty = 0;
  for (int q = 0; q < 40; ++q) {
    wm::Point3 p{coord(rng), coord(rng), height(rng)};
    double r = q < 30 ? 0.5 + q * 0.2 : 8.0;
    std::string cls = q % 5 == 4 ? "human" : "";
    std::set<wm::Id> expected;
    for (std::size_t i = 0; i < objs.size(); ++i) {
      double dx = where[i][0] - p.x, dy = where[i][1] - p.y, dz = where[i][2] - p.z;
      if (dx * dx + dy * dy + dz * dz <= r * r && (cls.empty() || objs[i].cls == cls)) expected.insert(objs[i].id);
    }
    for (const auto& t : tables) {  // the tables themselves are objects too
      double dx = t.place.x - p.x, dy = t.place.y - p.y, dz = t.place.z - p.z;
      if (dx * dx + dy * dy + dz * dz <= r * r && cls.empty()) expected.insert(t.id);
    }
    {
      double dx = 3 - p.x, dy = -4 - p.y, dz = -p.z;
      if (dx * dx + dy * dy + dz * dz <= r * r && cls.empty()) expected.insert(wm::kRobotId);
    }
    auto got = f.model.near(p, r, cls);
    REQUIRE_MESSAGE(got.ok(), got.error().message);
    std::set<wm::Id> ids;
    double last = -1;
    for (const auto& o : *got) {
      ids.insert(o.id);
      double d = wm::distance(p, o.world.pose);
      CHECK(d >= last - 1e-12);  // nearest first
      last = d;
    }
    CHECK(ids.size() == got->size());
    CHECK(ids == expected);
    if (!expected.empty()) ++nonempty;
  }
  CHECK(nonempty >= 20);  // the queries really found something

  for (const auto& o : f.model.near({0, 0, 0}, 1000).value()) CHECK(o.id != wm::kWorldId);  // the frame itself
  auto bad = f.model.near({0, 0, 0}, -1);
  REQUIRE(!bad.ok());
  CHECK(bad.error().message == "near: the radius must be a finite number >= 0");
  CHECK(!f.model.near({std::nan(""), 0, 0}, 1).ok());
}

TEST_CASE("near() edges: an object 1 ulp inside the radius is found; a huge radius is clamped") {
  WmFixture f("near_edges");
  std::mt19937_64 rng(424242);
  std::uniform_real_distribution<double> centre(-50, 50), radius(0.1, 5);
  // Find cases where the largest x with (x - px)² <= r² lies beyond the rounded box corner px + r.
  struct Case { double px, py, r, x; };
  std::vector<Case> cases;
  for (int i = 0; i < 20000 && cases.size() < 20; ++i) {
    double px = centre(rng), py = centre(rng), r = radius(rng);
    double corner = px + r, x = corner;
    while ((std::nextafter(x, 1e9) - px) * (std::nextafter(x, 1e9) - px) <= r * r) x = std::nextafter(x, 1e9);
    if (x > corner && (x - px) * (x - px) <= r * r) cases.push_back({px, py, r, x});
  }
  REQUIRE(cases.size() >= 1);
  std::vector<wm::Object> objs;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    wm::Object o;
    o.id = 100 + static_cast<wm::Id>(i);
    o.node = wm::kWorldId;
    o.place = wm::Pose{cases[i].x, cases[i].py, 0, 0, 0, 0};
    objs.push_back(o);
  }
  REQUIRE(f.model.create_all(objs).ok());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    auto got = f.model.near({cases[i].px, cases[i].py, 0}, cases[i].r).value();
    bool found = std::any_of(got.begin(), got.end(), [&](const wm::Object& o) { return o.id == objs[i].id; });
    CHECK_MESSAGE(found, "object at x = " << cases[i].x << " for centre " << cases[i].px << " radius " << cases[i].r);
  }
  for (double r : {1e300, std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity()}) {
    auto all = f.model.near({0, 0, 0}, r);
    REQUIRE_MESSAGE(all.ok(), all.error().message);
    CHECK(all->size() == cases.size() + 1);  // and the robot
  }
}

TEST_CASE("objects that stopped existing leave the answers and are archived") {
  WmFixture f("near_gone");
  auto a = f.make("there", wm::kWorldId, 1, 0);
  auto b = f.make("gone", wm::kWorldId, 1.2, 0);
  wm::ExistenceModel s{0.9, 0.1};
  for (int i = 0; i < 12; ++i) {
    wm::Observation miss;
    miss.object = b.id;
    miss.time = 1000 + i;
    miss.detected = false;
    miss.sensor = s;
    REQUIRE(f.model.observe(miss).ok());
  }
  CHECK(f.model.get(b.id)->existence == doctest::Approx(0.001));
  auto ids = [](const std::vector<wm::Object>& v) {
    std::set<wm::Id> out;
    for (const auto& o : v) out.insert(o.id);
    return out;
  };
  CHECK(ids(f.model.near({1.1, 0, 0}, 0.5).value()) == std::set<wm::Id>{a.id});          // default 0.5
  CHECK(ids(f.model.near({1.1, 0, 0}, 0.5, "", 0).value()) == std::set<wm::Id>{a.id, b.id});  // asked for all
  CHECK(ids(f.model.by_class("object").value()) == std::set<wm::Id>{a.id});
  CHECK(!f.model.near({1, 0, 0}, 1, "", 1.5).ok());

  CHECK(f.model.archive().value() == 0);  // not long enough without evidence
  f.clock = 2000;
  const auto seq = f.model.sequence().value();
  CHECK(f.model.archive().value() == 1);
  CHECK(f.model.get(b.id).error().code == wm::ErrorCode::NotFound);
  CHECK(f.model.get(a.id).ok());
  CHECK(f.db.scalar("SELECT count(*) FROM objects_archive WHERE id = " + std::to_string(b.id)) == "1");
  auto changes = f.model.changes_since(seq).value();
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].object == b.id);
  CHECK(changes[0].kind == wm::ChangeKind::Deleted);
}
