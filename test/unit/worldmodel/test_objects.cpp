// World-model objects: create / read / update / delete, queries, and refused input that
// changes nothing (thesis Appendix A, Table A.2).
#include <cmath>
#include <limits>

#include "wm_fixture.hpp"

using wm::ErrorCode;

TEST_CASE("a fresh world model holds the world (0) and the robot (1)") {
  WmFixture f("objects_fresh");
  auto world = f.model.get(0);
  REQUIRE(world.ok());
  CHECK(world->name == "world");
  auto robot = f.model.get(1);
  REQUIRE(robot.ok());
  CHECK(robot->name == "robot");
  CHECK(robot->node == 0);
  CHECK(f.model.count().value() == 2);
}

TEST_CASE("create fills Table A.2 defaults and assigns ids; read returns what was stored") {
  WmFixture f("objects_create");
  wm::Object o;
  o.cls = "human";
  o.node = 0;
  o.place = wm::Pose{1.5, -2.25, 0.9, 0, 0, 0.5};
  o.associations = {"door1", "kitchen"};
  o.weight = 70;
  auto c = f.model.create(o);
  REQUIRE_MESSAGE(c.ok(), c.error().message);
  CHECK(c->id >= 2);
  CHECK(c->name == "object" + std::to_string(c->id));
  CHECK(c->version == 1);
  CHECK(c->time == 1000.0);  // the model's clock
  CHECK(c->shape == "ball");
  CHECK(c->size == 0.5);
  CHECK(c->place_var.x == 99.9);
  CHECK(c->existence == 0.95);

  auto r = f.model.get(c->id);
  REQUIRE(r.ok());
  CHECK(r->cls == "human");
  CHECK(r->place.x == 1.5);
  CHECK(r->place.y == -2.25);
  CHECK(r->place.g == 0.5);
  CHECK(r->weight.value() == 70);
  CHECK(r->associations == std::vector<std::string>{"door1", "kitchen"});
  CHECK(r->world.pose.x == 1.5);  // under the world: world pose = local pose

  wm::Object second;
  second.node = 0;
  auto c2 = f.model.create(second);
  REQUIRE(c2.ok());
  CHECK(c2->id == c->id + 1);

  wm::Object explicit_id;
  explicit_id.id = 500;
  explicit_id.node = 0;
  explicit_id.name = "fridge";
  REQUIRE(f.model.create(explicit_id).ok());
  auto after = f.model.create(second);
  REQUIRE(after.ok());
  CHECK(after->id > 500);  // generated ids never collide with explicit ones
}

TEST_CASE("update is an atomic read-modify-write that bumps the version") {
  WmFixture f("objects_update");
  auto o = f.make("cup", 0, 1, 1);
  auto u = f.model.update(o.id, [](wm::Object& x) {
    x.name = "mug";
    x.shape = "cylinder";
    x.size = 0.12;
    x.shape_ratio = 0.4;
    x.place.x = 3;
    x.colour = 0.25;
  });
  REQUIRE_MESSAGE(u.ok(), u.error().message);
  CHECK(u->version == 2);
  auto r = f.model.get(o.id).value();
  CHECK(r.name == "mug");
  CHECK(r.shape == "cylinder");
  CHECK(r.size == 0.12);
  CHECK(r.place.x == 3);
  CHECK(r.world.pose.x == 3);
  CHECK(r.colour == 0.25);
  CHECK(r.version == 2);
}

TEST_CASE("queries by id, name and class") {
  WmFixture f("objects_query");
  auto a = f.make("alice", 0, 1, 0);
  auto b = f.make("bob", 0, 2, 0);
  f.make("alice", 0, 3, 0);
  REQUIRE(f.model.update(a.id, [](wm::Object& o) { o.cls = "human"; }).ok());
  REQUIRE(f.model.update(b.id, [](wm::Object& o) { o.cls = "human"; }).ok());
  auto alices = f.model.by_name("alice").value();
  REQUIRE(alices.size() == 2);
  CHECK(alices[0].place.x == 1);
  CHECK(alices[1].place.x == 3);
  auto humans = f.model.by_class("human").value();
  REQUIRE(humans.size() == 2);
  CHECK(humans[0].name == "alice");
  CHECK(humans[1].name == "bob");
  CHECK(f.model.by_class("dragon").value().empty());
  auto unknown = f.model.get(123456);
  REQUIRE(!unknown.ok());
  CHECK(unknown.error().code == ErrorCode::NotFound);
  CHECK(unknown.error().message == "object 123456 does not exist");
}

TEST_CASE("remove: leaves go, parents with children are refused unless the subtree goes") {
  WmFixture f("objects_remove");
  auto table = f.make("table", 0, 1, 1);
  auto cup = f.make("cup", table.id, 0, 0, 0.8);
  auto spoon = f.make("spoon", cup.id, 0.05, 0, 0);
  auto lone = f.make("lone", 0, 5, 5);

  REQUIRE(f.model.remove(lone.id).ok());
  CHECK(f.model.get(lone.id).error().code == ErrorCode::NotFound);

  std::string before = f.fingerprint();
  auto refused = f.model.remove(table.id);
  REQUIRE(!refused.ok());
  CHECK(refused.error().code == ErrorCode::Conflict);
  CHECK(refused.error().message.find("has 2 objects below it") != std::string::npos);
  CHECK(f.fingerprint() == before);

  REQUIRE(f.model.remove(table.id, wm::RemoveMode::Subtree).ok());
  CHECK(f.model.count().value() == 2);
  CHECK(!f.model.get(spoon.id).ok());

  for (wm::Id reserved : {0, 1}) {
    auto e = f.model.remove(reserved);
    REQUIRE(!e.ok());
    CHECK(e.error().code == ErrorCode::Conflict);
  }
  auto missing = f.model.remove(99999);
  REQUIRE(!missing.ok());
  CHECK(missing.error().code == ErrorCode::NotFound);
}

TEST_CASE("bad input is refused with a clear error and changes nothing") {
  WmFixture f("objects_bad");
  auto parent = f.make("parent", 0, 1, 1);
  auto child = f.make("child", parent.id, 1, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string before = f.fingerprint();

  auto refused_create = [&](wm::Object o, ErrorCode code, const std::string& words) {
    auto r = f.model.create(o);
    REQUIRE(!r.ok());
    CHECK(r.error().code == code);
    CHECK_MESSAGE(r.error().message.find(words) != std::string::npos, r.error().message);
    CHECK(f.fingerprint() == before);
  };
  wm::Object o;
  o.node = 0;

  SUBCASE("unknown parent") {
    o.node = 4242;
    refused_create(o, ErrorCode::InvalidArgument, "parent node 4242 does not exist");
  }
  SUBCASE("NaN pose") {
    o.place.y = nan;
    refused_create(o, ErrorCode::InvalidArgument, "placeY is not a finite number");
  }
  SUBCASE("infinite pose") {
    o.place.g = std::numeric_limits<double>::infinity();
    refused_create(o, ErrorCode::InvalidArgument, "placeG is not a finite number");
  }
  SUBCASE("negative variance") {
    o.place_var.z = -0.5;
    refused_create(o, ErrorCode::InvalidArgument, "placeZ_var is negative");
  }
  SUBCASE("covariance that is no covariance") {
    o.place_var = wm::PoseVariance{1, 1, 1, 1, 1, 1, 5, 0, 0};
    refused_create(o, ErrorCode::InvalidArgument, "not positive semi-definite");
  }
  SUBCASE("unknown shape") {
    o.shape = "pyramid";
    refused_create(o, ErrorCode::InvalidArgument, "shape 'pyramid' is not one of cube, box, ball, cone, plane, cylinder");
  }
  SUBCASE("existence out of range") {
    o.existence = 1.5;
    refused_create(o, ErrorCode::InvalidArgument, "existence must be a probability");
  }
  SUBCASE("an explicit id above the bound (it would exhaust the id sequence)") {
    o.id = std::numeric_limits<wm::Id>::max() - 1;
    refused_create(o, ErrorCode::InvalidArgument, "explicit object id 9223372036854775806 is above 2147483647");
    wm::Object later;
    later.node = 0;
    auto r = f.model.create(later);  // generated ids still work
    REQUIRE(r.ok());
    CHECK(r->id < 1000);
  }
  SUBCASE("NUL and invalid UTF-8 in text fields") {
    o.name = std::string("lamp\0evil", 9);
    refused_create(o, ErrorCode::InvalidArgument, "name contains a NUL byte");
    o.name = "ok";
    o.cls = "obj\xff";
    refused_create(o, ErrorCode::InvalidArgument, "class is not valid UTF-8");
    o.cls = "object";
    o.associations = {std::string("a\0b", 3)};
    refused_create(o, ErrorCode::InvalidArgument, "association contains a NUL byte");
  }
  SUBCASE("lengths count characters, not bytes") {
    std::string cjk;
    for (int i = 0; i < 100; ++i) cjk += "\xe6\x97\xa5";  // U+65E5, 3 bytes each
    o.name = cjk;
    auto r = f.model.create(o);
    REQUIRE_MESSAGE(r.ok(), r.error().message);
    CHECK(r->name == cjk);
    return;  // this one changes the model
  }
  SUBCASE("finite values that would overflow later") {
    o.speed.x = 1e300;
    refused_create(o, ErrorCode::InvalidArgument, "speedX is outside");
    o.speed.x = 0;
    o.place.x = 1e300;
    refused_create(o, ErrorCode::InvalidArgument, "placeX is outside");
    o.place.x = 0;
    o.time = 1e308;
    refused_create(o, ErrorCode::InvalidArgument, "time is outside");
    o.time = 0;
    o.size_var = 1e300;
    refused_create(o, ErrorCode::InvalidArgument, "size_var is larger than");
  }
  SUBCASE("the robot's id") {
    o.id = 1;
    refused_create(o, ErrorCode::Conflict, "reserved");
  }
  SUBCASE("an id in use") {
    o.id = parent.id;
    refused_create(o, ErrorCode::Conflict, "already exists");
  }
  SUBCASE("update to NaN, unknown parent, unknown shape, changed id, the world") {
    auto check_update = [&](wm::Id id, std::function<void(wm::Object&)> edit, ErrorCode code, const std::string& words) {
      auto r = f.model.update(id, edit);
      REQUIRE(!r.ok());
      CHECK(r.error().code == code);
      CHECK_MESSAGE(r.error().message.find(words) != std::string::npos, r.error().message);
      CHECK(f.fingerprint() == before);
    };
    check_update(child.id, [&](wm::Object& x) { x.place.x = nan; }, ErrorCode::InvalidArgument, "placeX is not a finite");
    check_update(child.id, [](wm::Object& x) { x.node = 777; }, ErrorCode::InvalidArgument, "parent node 777 does not exist");
    check_update(child.id, [](wm::Object& x) { x.shape = "blob"; }, ErrorCode::InvalidArgument, "shape 'blob'");
    check_update(child.id, [](wm::Object& x) { x.size_var = -1; }, ErrorCode::InvalidArgument, "size_var is negative");
    check_update(child.id, [](wm::Object& x) { x.id = 3000; }, ErrorCode::InvalidArgument, "cannot change the id");
    check_update(0, [](wm::Object& x) { x.name = "moon"; }, ErrorCode::Conflict, "fixed root frame");
    check_update(31337, [](wm::Object& x) { x.name = "x"; }, ErrorCode::NotFound, "object 31337 does not exist");
  }
  SUBCASE("cycles") {
    auto to_child = f.model.update(parent.id, [&](wm::Object& x) { x.node = child.id; });
    REQUIRE(!to_child.ok());
    CHECK(to_child.error().code == ErrorCode::Conflict);
    CHECK(to_child.error().message.find("would make a cycle") != std::string::npos);
    auto to_self = f.model.update(parent.id, [&](wm::Object& x) { x.node = parent.id; });
    REQUIRE(!to_self.ok());
    CHECK(to_self.error().message.find("would make a cycle") != std::string::npos);
    auto reparent = f.model.reparent(parent.id, child.id);
    REQUIRE(!reparent.ok());
    CHECK(reparent.error().code == ErrorCode::Conflict);
    CHECK(f.fingerprint() == before);
  }
  SUBCASE("the database itself refuses what bypasses the library") {
    CHECK_THROWS(f.db.exec("UPDATE objects SET shape = 'pyramid' WHERE id = " + std::to_string(child.id)));
    CHECK_THROWS(f.db.exec("UPDATE objects SET place_x = 'NaN' WHERE id = " + std::to_string(child.id)));
    CHECK_THROWS(f.db.exec("UPDATE objects SET place_x_var = -1 WHERE id = " + std::to_string(child.id)));
    CHECK_THROWS(f.db.exec("UPDATE objects SET node = 999 WHERE id = " + std::to_string(child.id)));
    CHECK_THROWS(f.db.exec("UPDATE objects SET pic_front = 'hello'::bytea WHERE id = " + std::to_string(child.id)));
    CHECK(f.fingerprint() == before);
  }
}

TEST_CASE("a refusal by the database is said in the library's words, not the server's") {
  WmFixture f("objects_words");
  // A rule the library does not know (as a DBA might add): the server refuses the row.
  f.db.exec("ALTER TABLE objects ADD CONSTRAINT dba_rule CHECK (place_x < 100)");
  const std::string before = f.fingerprint();
  wm::Object o;
  o.node = 0;
  o.place.x = 200;
  auto r = f.model.create(o);
  REQUIRE(!r.ok());
  CHECK(r.error().code == ErrorCode::InvalidArgument);
  CHECK_MESSAGE(r.error().message == "creating objects: refused: a value breaks a rule of the world model", r.error().message);
  CHECK(r.error().message.find("dba_rule") == std::string::npos);
  CHECK(r.error().message.find("violates") == std::string::npos);
  CHECK(f.fingerprint() == before);
}
