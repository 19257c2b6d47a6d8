// The object tree: poses relative to the parent, world poses resolved through it with the
// covariance propagated (first order), objects that move with their parent.
#include <cmath>
#include <numbers>

#include "actionpool/worldmodel/frames.hpp"
#include "wm_fixture.hpp"

using doctest::Approx;

namespace {
bool contains(const std::vector<wm::Object>& v, wm::Id id) {
  return std::any_of(v.begin(), v.end(), [&](const wm::Object& o) { return o.id == id; });
}
}  // namespace

TEST_CASE("a child moves with its parent: world pose and near-query follow") {
  WmFixture f("tree_move");
  auto tray = f.make("tray", wm::kRobotId, 0.5, 0, 1);
  auto cup = f.make("cup", tray.id, 0.1, 0, 0.05);
  CHECK(f.model.get(cup.id)->world.pose.x == Approx(0.6));
  CHECK(contains(f.model.near({0.6, 0, 1.05}, 0.01).value(), cup.id));

  auto moved = f.model.update(wm::kRobotId, [](wm::Object& r) {
    r.place = wm::Pose{2, 3, 0, 0, 0, std::numbers::pi / 2};
  });
  REQUIRE_MESSAGE(moved.ok(), moved.error().message);

  auto t = f.model.get(tray.id).value();
  CHECK(t.place.x == 0.5);  // local pose unchanged
  CHECK(t.world.pose.x == Approx(2).epsilon(1e-12));
  CHECK(t.world.pose.y == Approx(3.5).epsilon(1e-12));
  CHECK(t.world.pose.z == Approx(1).epsilon(1e-12));
  CHECK(t.world.pose.g == Approx(std::numbers::pi / 2));
  CHECK(t.version == 2);  // its world pose changed: a new version and a change event

  auto c = f.model.get(cup.id).value();
  CHECK(c.world.pose.x == Approx(2).epsilon(1e-12));
  CHECK(c.world.pose.y == Approx(3.6).epsilon(1e-12));
  CHECK(c.world.pose.z == Approx(1.05).epsilon(1e-12));

  CHECK(!contains(f.model.near({0.6, 0, 1.05}, 0.05).value(), cup.id));
  auto near = f.model.near({2, 3.6, 1.05}, 0.01).value();
  REQUIRE(near.size() == 1);
  CHECK(near[0].id == cup.id);

  auto changes = f.model.changes_since(0).value();
  REQUIRE(changes.size() >= 3);
  // The last transaction changed robot, tray and cup.
  std::vector<wm::Id> last(3);
  for (int i = 0; i < 3; ++i) last[static_cast<std::size_t>(i)] = changes[changes.size() - 3 + static_cast<std::size_t>(i)].object;
  std::sort(last.begin(), last.end());
  CHECK(last == std::vector<wm::Id>{wm::kRobotId, tray.id, cup.id});
}

TEST_CASE("world covariance: parent's plus the rotated local one plus the heading term") {
  WmFixture f("tree_cov");
  REQUIRE(f.model.update(wm::kRobotId, [](wm::Object& r) {
    r.place = wm::Pose{0, 0, 0, 0, 0, std::numbers::pi / 2};
    r.place_var = wm::PoseVariance{0.04, 0.01, 0.0, 0, 0, 0.01, 0, 0, 0};
  }).ok());
  wm::Object o;
  o.node = wm::kRobotId;
  o.place = wm::Pose{0.5, 0, 1, 0, 0, 0};
  o.place_var = wm::PoseVariance{0.09, 0.02, 0.01, 0, 0, 0, 0, 0, 0};
  auto c = f.model.create(o).value();
  const auto& cov = c.world.position_cov;
  // R(π/2) swaps the local x and y variances; the heading variance 0.01 acts on the lever
  // arm 0.5 along world x: 0.5² · 0.01.
  CHECK(cov[0] == Approx(0.04 + 0.02 + 0.25 * 0.01).epsilon(1e-12));
  CHECK(cov[4] == Approx(0.01 + 0.09).epsilon(1e-12));
  CHECK(cov[8] == Approx(0.01).epsilon(1e-12));
  CHECK(cov[1] == Approx(0).epsilon(1e-12));
  CHECK(c.world.var_g == Approx(0.01));
}

TEST_CASE("reparent keeping the world pose: the robot picks up a cup, then carries it") {
  WmFixture f("tree_reparent");
  REQUIRE(f.model.update(wm::kRobotId, [](wm::Object& r) { r.place = wm::Pose{1, 1, 0, 0, 0, std::numbers::pi}; }).ok());
  auto cup = f.make("cup", wm::kWorldId, 1.5, 1, 0.8);
  auto held = f.model.reparent(cup.id, wm::kRobotId, true);
  REQUIRE_MESSAGE(held.ok(), held.error().message);
  CHECK(held->node == wm::kRobotId);
  CHECK(held->place.x == Approx(-0.5).epsilon(1e-12));  // behind the robot, which faces -x
  CHECK(held->place.y == Approx(0).scale(1));
  CHECK(held->world.pose.x == Approx(1.5).epsilon(1e-12));
  CHECK(held->world.pose.y == Approx(1).epsilon(1e-12));

  REQUIRE(f.model.update(wm::kRobotId, [](wm::Object& r) { r.place.x = 4; }).ok());
  auto carried = f.model.get(cup.id).value();
  CHECK(carried.world.pose.x == Approx(4.5).epsilon(1e-12));
  CHECK(carried.world.pose.z == Approx(0.8).epsilon(1e-12));

  auto moved_plain = f.model.reparent(cup.id, wm::kWorldId, false);  // local pose kept as is
  REQUIRE(moved_plain.ok());
  CHECK(moved_plain->world.pose.x == Approx(-0.5).epsilon(1e-12));
}

TEST_CASE("frames: compose and relative_to are inverse; extrapolation uses the parent's axes") {
  wm::WorldPose parent;
  parent.pose = wm::Pose{1, 2, 3, 0.1, -0.2, 0.7};
  wm::Pose local{0.3, -0.4, 0.5, 0.2, 0.1, -1.0};
  auto w = wm::compose(parent, local, wm::PoseVariance{});
  auto back = wm::relative_to(parent, w.pose);
  CHECK(back.x == Approx(local.x).epsilon(1e-12));
  CHECK(back.y == Approx(local.y).epsilon(1e-12));
  CHECK(back.z == Approx(local.z).epsilon(1e-12));
  CHECK(back.a == Approx(local.a).epsilon(1e-12));
  CHECK(back.b == Approx(local.b).epsilon(1e-12));
  CHECK(back.g == Approx(local.g).epsilon(1e-12));

  wm::Object o;
  o.place = wm::Pose{1, 0, 0, 0, 0, 0};
  o.speed = wm::Velocity{0.5, 0, 0, 0.1};
  o.time = 10;
  o.world.pose = wm::Pose{0, 1, 0, 0, 0, std::numbers::pi / 2};  // parent turned by π/2
  auto p = wm::extrapolate(o, 12);
  CHECK(p.x == Approx(2));
  CHECK(p.g == Approx(0.2));
  auto pw = wm::extrapolate_world(o, 12, 0.5);
  CHECK(pw.pose.x == Approx(0).scale(1));
  CHECK(pw.pose.y == Approx(2));  // the parent's x axis is the world's y axis
  CHECK(pw.pose.g == Approx(std::numbers::pi / 2 + 0.2));
  CHECK(pw.position_cov[0] == Approx(1.0));  // 0.5 m²/s for 2 s
}
