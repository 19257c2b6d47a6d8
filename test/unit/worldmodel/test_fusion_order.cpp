// Observations in order and in time (issue 14, points 1, 2 and 5): a batch gives exactly what its
// observations give one by one; older observations are fused at their own time or refused and
// counted; extrapolated variances grow with time. Checked against Kalman steps computed here.
#include <Eigen/Dense>

#include <cmath>
#include <numbers>

#include "actionpool/worldmodel/frames.hpp"
#include "actionpool/worldmodel/world_access.hpp"
#include "wm_fixture.hpp"

using doctest::Approx;

namespace {
wm::Observation seen(wm::Id id, double t, Eigen::Vector3d p, double var, wm::Id frame = wm::kWorldId) {
  wm::Observation o;
  o.object = id;
  o.time = t;
  o.position = wm::PositionMeasurement{wm::Gaussian3{{p.x(), p.y(), p.z()}, {var, 0, 0, 0, var, 0, 0, 0, var}}, frame};
  return o;
}

// Kalman update with H = I, written out here independently of the library.
void kalman(Eigen::Vector3d& x, Eigen::Matrix3d& p, const Eigen::Vector3d& z, const Eigen::Matrix3d& r) {
  Eigen::Matrix3d k = p * (p + r).inverse();
  x = x + k * (z - x);
  p = (Eigen::Matrix3d::Identity() - k) * p;
}

struct RobotAndCup {
  wm::Id cup = 0;
  std::vector<wm::Observation> batch;
};

RobotAndCup robot_and_cup(WmFixture& f) {
  REQUIRE(f.model.update(wm::kRobotId, [](wm::Object& r) {
    r.place = wm::Pose{0, 0, 0, 0, 0, 0};
    r.place_var = wm::PoseVariance{1, 1, 1, 0, 0, 0.5, 0, 0, 0};
    r.time = 1000;
  }).ok());
  wm::Object cup;
  cup.node = wm::kWorldId;
  cup.name = "cup";
  cup.time = 1000;
  cup.place_var = wm::PoseVariance{1, 1, 1, 0.1, 0.1, 0.1, 0, 0, 0};
  RobotAndCup s;
  s.cup = f.model.create(cup).value().id;
  wm::Observation pose = seen(wm::kRobotId, 1001, {2, 1, 0}, 0.01);
  pose.heading = wm::Gaussian1{std::numbers::pi / 2, 0.01};
  s.batch = {pose, seen(s.cup, 1001, {1, 0, 0}, 0.01, wm::kRobotId)};
  return s;
}
}  // namespace

TEST_CASE("a batch fuses with the frames as the observations before it in the batch left them") {
  WmFixture batched("order_batch");
  auto b = robot_and_cup(batched);
  auto r = batched.model.observe(b.batch, false);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CHECK(r->applied == 2);
  auto cup_b = batched.model.get(b.cup).value();
  auto robot_b = batched.model.get(wm::kRobotId).value();

  WmFixture single("order_single");
  auto s = robot_and_cup(single);
  for (const auto& o : s.batch) REQUIRE(single.model.observe(o).ok());
  auto cup_s = single.model.get(s.cup).value();

  // The reference: the robot's Kalman step (position and heading), then the cup measured from
  // the updated robot: z = p_r + R(g) m, R_z = Σ_r + R Σ_m Rᵀ + J σ_g² Jᵀ, J = ∂(R(g) m)/∂g.
  Eigen::Vector3d xr(0, 0, 0);
  Eigen::Matrix3d pr = Eigen::Matrix3d::Identity();
  kalman(xr, pr, {2, 1, 0}, 0.01 * Eigen::Matrix3d::Identity());
  const double g = (std::numbers::pi / 2 * 0.5) / 0.51, var_g = 0.5 * 0.01 / 0.51;
  CHECK(robot_b.place.g == Approx(g).epsilon(1e-12));
  Eigen::Matrix3d rot = Eigen::AngleAxisd(g, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d m(1, 0, 0), jac(-std::sin(g), std::cos(g), 0);
  Eigen::Vector3d z = xr + rot * m;
  Eigen::Matrix3d rz = pr + rot * (0.01 * Eigen::Matrix3d::Identity()) * rot.transpose() + jac * var_g * jac.transpose();
  Eigen::Vector3d xc(0, 0, 0);
  Eigen::Matrix3d pc = Eigen::Matrix3d::Identity();
  kalman(xc, pc, z, rz);

  for (const auto* c : {&cup_b, &cup_s}) {
    CHECK(c->place.x == Approx(xc.x()).epsilon(1e-12));
    CHECK(c->place.y == Approx(xc.y()).epsilon(1e-12));
    CHECK(c->place_var.x == Approx(pc(0, 0)).epsilon(1e-12));
    CHECK(c->place_var.y == Approx(pc(1, 1)).epsilon(1e-12));
    CHECK(c->place_var.xy == Approx(pc(0, 1)).epsilon(1e-9).scale(1));
  }
  CHECK(cup_b.place.x == Approx(cup_s.place.x).epsilon(1e-14));  // batch = one by one
  CHECK(cup_b.place.y == Approx(cup_s.place.y).epsilon(1e-14));
  CHECK(cup_b.place_var.x == Approx(cup_s.place_var.x).epsilon(1e-14));
  CHECK(cup_b.place.x > 1.9);  // (2, 1) + 1 m along +y is about (2, 2), not the old frame's (1, 0)
  CHECK(cup_b.place.y > 1.9);
}

TEST_CASE("an older observation is fused at its own time under a deterministic motion model") {
  WmFixture f("order_old");
  wm::Object o;
  o.node = wm::kWorldId;
  o.time = 4010;
  o.place = wm::Pose{10, 0, 0, 0, 0, 0};
  o.place_var = wm::PoseVariance{1, 1, 1, 0.1, 0.1, 0.1, 0, 0, 0};
  o.speed = wm::Velocity{1, 0, 0, 0};
  auto id = f.model.create(o).value().id;
  // Seen at t = 4005 at x = 5, the truth: 5 + 1 m/s · 5 s = 10 at 4010, so the estimate stays 10.
  auto r = f.model.observe(seen(id, 4005, {5, 0, 0}, 1)).value();
  CHECK(r.place.x == Approx(10).epsilon(1e-14));
  CHECK(r.place_var.x == Approx(0.5));
  CHECK(r.time == 4010);  // the last evidence is still the newest

  auto id2 = f.model.create(o).value().id;
  std::vector<wm::Observation> batch{seen(id2, 4020, {20, 0, 0}, 1), seen(id2, 4015, {15, 0, 0}, 1)};
  REQUIRE(f.model.observe(batch, false)->applied == 2);
  auto r2 = f.model.get(id2).value();
  CHECK(r2.place.x == Approx(20).epsilon(1e-14));  // not 18.125
  CHECK(r2.time == 4020);
}

TEST_CASE("with process noise an older observation is refused as out of order and counted") {
  actionpool::test::PgTestDatabase db("order_refuse");
  double now = 4010;
  wm::WorldModel::Options opt;
  opt.clock = [&] { return now; };
  opt.process_noise = 0.1;
  auto m = wm::WorldModel::open(db.url(), opt).value();
  wm::Object o;
  o.node = wm::kWorldId;
  o.time = 4010;
  o.place = wm::Pose{10, 0, 0, 0, 0, 0};
  o.place_var = wm::PoseVariance{1, 1, 1, 0.1, 0.1, 0.1, 0, 0, 0};
  o.speed = wm::Velocity{1, 0, 0, 0};
  auto id = m.create(o).value().id;
  auto size_only = wm::Observation{};
  size_only.object = id;
  size_only.time = 4004;
  size_only.size = wm::Gaussian1{0.5, 0.01};
  std::vector<wm::Observation> batch{seen(id, 4020, {20, 0, 0}, 1), seen(id, 4015, {15, 0, 0}, 1), size_only};
  auto r = m.observe(batch, false).value();
  CHECK(r.applied == 2);  // the newest and the size (no motion in it)
  CHECK(r.out_of_order == 1);
  REQUIRE(r.rejected.size() == 1);
  CHECK(r.rejected[0].first == 1);
  CHECK(r.rejected[0].second.code == wm::ErrorCode::Conflict);
  CHECK_MESSAGE(r.rejected[0].second.message.find("out of order") != std::string::npos, r.rejected[0].second.message);
  // Only the t = 4020 one was fused: prediction 20 with var 1 + 0.1 · 10 = 2, measurement 20 var 1.
  auto got = m.get(id).value();
  CHECK(got.place.x == Approx(20).epsilon(1e-14));
  CHECK(got.place_var.x == Approx(2.0 / 3));
  CHECK(got.size_var == Approx(99.9 * 0.01 / 99.91));
}

TEST_CASE("extrapolated variances grow with time: position and heading, when fusing and when reading") {
  actionpool::test::PgTestDatabase db("order_noise");
  double now = 1000;
  wm::WorldModel::Options opt;
  opt.clock = [&] { return now; };
  opt.process_noise = 0.02;
  opt.heading_noise = 0.01;
  auto m = wm::WorldModel::open(db.url(), opt).value();
  wm::Object o;
  o.node = wm::kWorldId;
  o.time = 1000;
  o.place_var = wm::PoseVariance{0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0, 0, 0};
  o.speed = wm::Velocity{0.5, 0, 0, 0.1};
  auto id = m.create(o).value().id;
  wm::Observation h;
  h.object = id;
  h.time = 1010;
  h.heading = wm::Gaussian1{1.0, 0.1};
  auto r = m.observe(h).value();
  // predicted heading 0 + 0.1 · 10 = 1.0 with 0.1 + 0.01 · 10 = 0.2; measured 1.0 with 0.1
  CHECK(r.place.g == Approx(1.0).epsilon(1e-12));
  CHECK(r.place_var.g == Approx(0.2 * 0.1 / 0.3).epsilon(1e-12));

  auto stored = m.get(id).value();
  auto w = wm::extrapolate_world(stored, 1020, opt.process_noise, opt.heading_noise);
  CHECK(w.var_g == Approx(stored.world.var_g + 0.1).epsilon(1e-12));
  CHECK(w.position_cov[0] == Approx(stored.world.position_cov[0] + 0.2).epsilon(1e-12));
  now = 1030;
  auto access = wm::WorldModelAccess::info(stored, now, opt);
  CHECK(access.pose.var_x == Approx(stored.world.position_cov[0] + 0.02 * 20).epsilon(1e-12));
}
