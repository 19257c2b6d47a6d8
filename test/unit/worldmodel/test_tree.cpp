// The object tree: poses relative to the parent, world poses resolved through it with the
// covariance propagated (first order), objects that move with their parent.
#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <random>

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

// ---- full pose covariance (issue 14, point 3), against a reference computed here ----------------
namespace {
struct Local {
  wm::Pose pose;
  wm::PoseVariance var;
};

Eigen::Matrix3d rot(double a, double b, double g) {
  return (Eigen::AngleAxisd(g, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Monte Carlo over a chain world -> l[0] -> l[1] -> ...: every local pose sampled from its own
// Gaussian, composed exactly; the covariance of the last one's world position about the sample
// mean, and the variance of its world heading about the nominal one.
struct Sampled {
  Eigen::Matrix3d cov;
  double var_g;
};
Sampled monte_carlo(const std::vector<Local>& chain, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0, 1);
  Eigen::Matrix3d nominal_r = Eigen::Matrix3d::Identity();
  for (const Local& l : chain) nominal_r = nominal_r * rot(l.pose.a, l.pose.b, l.pose.g);
  const double nominal_g = std::atan2(nominal_r(1, 0), nominal_r(0, 0));
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<std::size_t>(n));
  double sum_g2 = 0;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (const Local& l : chain) {
      Eigen::Matrix3d c;
      c << l.var.x, l.var.xy, l.var.xz, l.var.xy, l.var.y, l.var.yz, l.var.xz, l.var.yz, l.var.z;
      Eigen::Matrix3d chol = c.llt().matrixL();
      Eigen::Vector3d d = chol * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      Eigen::Vector3d lp(l.pose.x + d.x(), l.pose.y + d.y(), l.pose.z + d.z());
      Eigen::Matrix3d lr = rot(l.pose.a + std::sqrt(l.var.a) * unit(rng), l.pose.b + std::sqrt(l.var.b) * unit(rng),
                               l.pose.g + std::sqrt(l.var.g) * unit(rng));
      p = p + r * lp;
      r = r * lr;
    }
    pts.push_back(p);
    double dg = std::remainder(std::atan2(r(1, 0), r(0, 0)) - nominal_g, 2 * std::numbers::pi);
    sum_g2 += dg * dg;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  return {cov / (n - 1), sum_g2 / n};
}

wm::Object chain_in_model(WmFixture& f, const std::vector<Local>& chain) {
  wm::Id parent = wm::kWorldId;
  wm::Object last;
  for (const Local& l : chain) {
    wm::Object o;
    o.node = parent;
    o.place = l.pose;
    o.place_var = l.var;
    last = f.model.create(o).value();
    parent = last.id;
  }
  return last;
}
const wm::PoseVariance kExact{0, 0, 0, 0, 0, 0, 0, 0, 0};
}  // namespace

TEST_CASE("a parent's angular variance acts on the whole lever arm below it (world -> A -> B -> C)") {
  WmFixture f("tree_lever");
  wm::PoseVariance yaw_only = kExact;
  yaw_only.g = 0.01;
  auto c = chain_in_model(f, {{{0, 0, 0, 0, 0, 0}, yaw_only}, {{1, 0, 0, 0, 0, 0}, kExact}, {{1, 0, 0, 0, 0, 0}, kExact}});
  CHECK(c.world.position_cov[4] == Approx(0.04).epsilon(1e-12));  // (2 m)² · 0.01, not 0.02
  CHECK(c.world.position_cov[0] == Approx(0).scale(1));
  CHECK(c.world.var_g == Approx(0.01).epsilon(1e-12));
}

TEST_CASE("world covariance of a 3-D chain three levels deep equals Monte Carlo") {
  WmFixture f("tree_mc");
  std::vector<Local> chain{
      {{1, 2, 0.5, 0.10, -0.20, 0.7}, {0.004, 0.003, 0.002, 0.002, 0.0015, 0.003, 0.001, 0, 0.0005}},
      {{0.8, -0.3, 0.4, -0.15, 0.25, -0.4}, {0.002, 0.001, 0.001, 0.003, 0.002, 0.002, 0, 0.0003, 0}},
      {{0.6, 0.5, -0.2, 0.2, 0.1, 1.1}, {0.001, 0.002, 0.001, 0.001, 0.001, 0.001, 0, 0, 0}}};
  auto c = chain_in_model(f, chain);
  auto mc = monte_carlo(chain, 200000, 77);
  const double scale = mc.cov.diagonal().maxCoeff();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double lib = c.world.position_cov[static_cast<std::size_t>(3 * i + j)];
      CHECK_MESSAGE(std::abs(lib - mc.cov(i, j)) <= 0.03 * scale, "cov(" << i << "," << j << ") " << lib << " vs " << mc.cov(i, j));
    }
  CHECK(c.world.var_g == Approx(mc.var_g).epsilon(0.03));
}

TEST_CASE("an unknown parent angle (Table A.2's 99.9) puts the child on its circle, not at 99.9 lever²") {
  WmFixture f("tree_unknown");
  wm::PoseVariance unknown_yaw = kExact;
  unknown_yaw.g = 99.9;
  std::vector<Local> chain{{{2, 1, 0, 0, 0, 0.3}, unknown_yaw}, {{0.3, 0.2, 0.1, 0, 0, 0}, kExact}};
  auto c = chain_in_model(f, chain);
  auto mc = monte_carlo(chain, 200000, 78);
  double trace = c.world.position_cov[0] + c.world.position_cov[4] + c.world.position_cov[8];
  CHECK(trace == Approx(mc.cov.trace()).epsilon(0.03));  // 0.13 = |lever|², not 13
  CHECK(trace <= 0.3 * 0.3 + 0.2 * 0.2 + 1e-12);        // never more than the lever arm allows
  CHECK(c.world.var_g == 99.9);                         // and its heading is unknown too
  CHECK(c.world.position_cov[8] == Approx(0).scale(1));  // a rotation about z leaves z alone
}

TEST_CASE("a world-frame measurement of a child includes its uncertain parent's uncertainty") {
  WmFixture f("tree_measure");
  wm::Object a;
  a.node = wm::kWorldId;
  a.place = wm::Pose{1, 0, 0, 0, 0, 0};
  a.place_var = wm::PoseVariance{0.04, 0.04, 0.0, 0, 0, 0.01, 0, 0, 0};
  a = f.model.create(a).value();
  wm::Object c;
  c.node = a.id;
  c.place = wm::Pose{0, 0, 0, 0, 0, 0};
  c.place_var = wm::PoseVariance{1, 1, 1, 0.1, 0.1, 0.1, 0, 0, 0};
  c.time = 1000;
  c = f.model.create(c).value();
  wm::Observation o;
  o.object = c.id;
  o.time = 1001;
  o.position = wm::PositionMeasurement{wm::Gaussian3{{2, 0, 0}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}}, wm::kWorldId};
  auto r = f.model.observe(o).value();
  // In A's frame: z = R_Aᵀ (m − p_A) = (1, 0, 0); R = Σ_m + Σ_pA + J σ_g² Jᵀ with J = ∂z/∂g_A =
  // (0, −1, 0) for the 1 m arm: diag(0.05, 0.06, 0.01). Then the Kalman step from (0, 0, 0), I.
  const double rx = 0.05, ry = 0.06, rz = 0.01;
  CHECK(r.place.x == Approx(1 / (1 + rx)).epsilon(1e-12));
  CHECK(r.place_var.x == Approx(rx / (1 + rx)).epsilon(1e-12));
  CHECK(r.place_var.y == Approx(ry / (1 + ry)).epsilon(1e-12));
  CHECK(r.place_var.z == Approx(rz / (1 + rz)).epsilon(1e-12));
}
