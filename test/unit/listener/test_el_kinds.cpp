// Every registered EL kind's value on a hand-made world (the listener's replica of the world
// model), its drive (world changes or time) and the perception agents it demands.
#include <doctest/doctest.h>

#include <cmath>

#include "actionpool/listener/el_kind.hpp"

using namespace actionpool;
using listener::ElContext;
using listener::World;
namespace wm = proto::wire::wm;
namespace lw = proto::wire::listener;

namespace {

wm::ObjectRecord object(proto::Id id, const std::string& cls, double x, double y, double existence = 0.9) {
  wm::ObjectRecord o;
  o.id = id;
  o.cls = cls;
  o.node = 0;
  o.place = {x, y, 0, 0, 0, 0};
  o.world = wm::WorldPlace{o.place, {}, 0, 0, 0};
  o.existence = existence;
  return o;
}

struct Fixture {
  World world;
  lw::ElSpec spec;
  std::mt19937_64 random{1};
  double now = 10, started = 4;
  Fixture() {
    world[0] = object(0, "frame", 0, 0, 1);
    world[1] = object(1, "robot", 1, 1, 1);
  }
  proto::Result<double> value(const std::string& kind) {
    spec.kind = kind;
    auto k = listener::make_el_kind(kind);
    REQUIRE(k.ok());
    return k.value()->evaluate(ElContext{world, now, started, spec, random});
  }
};

}  // namespace

TEST_CASE("human kinds: distances, speed and counts of humans; a doubtful human is nobody") {
  Fixture f;
  CHECK(f.value("human_too_close").value() == listener::kFar);
  f.world[5] = object(5, "human", 4, 5);        // 5 m from the robot
  f.world[6] = object(6, "human", 1, 3);        // 2 m
  f.world[7] = object(7, "human", 1, 1.5, 0.2); // too unlikely to count
  CHECK(f.value("human_too_close").value() == doctest::Approx(2.0));
  CHECK(f.value("human_too_far").value() == doctest::Approx(2.0));  // the nearest human
  f.spec.object = 5;
  CHECK(f.value("human_too_far").value() == doctest::Approx(5.0));  // the EL's human
  f.world[5].speed = {0.3, 0.4, 0, 0};
  CHECK(f.value("human_stopped").value() == doctest::Approx(0.5));
  f.spec.object.reset();
  CHECK(f.value("human_stopped").value() == doctest::Approx(0.0));  // the nearest one stands
  CHECK(f.value("human_entered").value() == 2.0);
  f.world[9] = object(9, "place", 4, 4.5);
  f.world[9].size = 1.0;
  f.spec.object = 9;
  CHECK(f.value("human_entered").value() == 1.0);  // within 1.5 m of the place
  f.spec.object = 42;
  auto missing = f.value("human_too_close");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == proto::ErrorCode::NotFound);
  CHECK(missing.error().severity == proto::Severity::Recoverable);
  CHECK(missing.error().message == "no object 42 in the world model");
  f.world.clear();
  f.spec.object.reset();
  CHECK_FALSE(f.value("human_stopped").ok());
}

TEST_CASE("object_found, the generic attribute and distance kinds") {
  Fixture f;
  CHECK(f.value("object_found").value() == 0.0);  // no object named
  f.world[12] = object(12, "cup", 4, 5, 0.7);
  f.spec.object = 12;
  CHECK(f.value("object_found").value() == doctest::Approx(0.7));
  f.spec.object = 13;
  CHECK(f.value("object_found").value() == 0.0);  // not (yet) in the model
  f.spec.object = 12;
  CHECK(f.value("wm_attribute_x").value() == 4.0);
  CHECK(f.value("wm_attribute_y").value() == 5.0);
  CHECK(f.value("wm_attribute_existence").value() == doctest::Approx(0.7));
  CHECK(f.value("wm_attribute_size").value() == doctest::Approx(0.5));
  CHECK(f.value("wm_distance_1").value() == doctest::Approx(5.0));
  f.spec.object.reset();
  CHECK(f.value("wm_distance_12").value() == doctest::Approx(5.0));  // from the robot
  CHECK_FALSE(f.value("wm_distance_99").ok());
  CHECK_FALSE(listener::make_el_kind("wm_attribute_mood").ok());
  CHECK_FALSE(listener::make_el_kind("wm_distance_").ok());
  CHECK_FALSE(listener::make_el_kind("wm_distance_3x").ok());
  auto unknown = listener::make_el_kind("human_too_clsoe");
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().message.rfind("no EL kind 'human_too_clsoe' (known: human_too_close, ", 0) == 0);
}

TEST_CASE("time-driven kinds: the timer and the thesis' random test_EL") {
  Fixture f;
  f.spec.threshold = 8;
  CHECK(f.value("timer").value() == doctest::Approx(6.0));
  auto timer = listener::make_el_kind("timer").value();
  CHECK_FALSE(timer->world_driven());
  CHECK(timer->default_period() == 1.0);
  CHECK(timer->next_due(ElContext{f.world, f.now, f.started, f.spec, f.random}) == 12.0);
  f.now = 13;
  CHECK_FALSE(timer->next_due(ElContext{f.world, f.now, f.started, f.spec, f.random}).has_value());
  double lo = 1, hi = 0;
  for (int i = 0; i < 200; ++i) {
    const double v = f.value("test_EL").value();
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  CHECK(lo >= 0.0);
  CHECK(lo < 0.1);
  CHECK(hi < 1.0);
  CHECK(hi > 0.9);  // it does cross the thesis' threshold of 0.9
}

TEST_CASE("each kind says what drives it and which perception agents it needs") {
  for (const char* k : {"human_too_close", "human_too_far", "human_stopped", "human_entered"}) {
    auto kind = listener::make_el_kind(k).value();
    CHECK(kind->world_driven());
    CHECK(kind->demands() == std::vector<std::string>{"laser_human_detector", "pose_forwarder"});
  }
  CHECK(listener::make_el_kind("object_found").value()->demands() == std::vector<std::string>{"object_search"});
  CHECK(listener::make_el_kind("wm_attribute_x").value()->demands().empty());
  CHECK_FALSE(listener::make_el_kind("test_EL").value()->world_driven());
}
