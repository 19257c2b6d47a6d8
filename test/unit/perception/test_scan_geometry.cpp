// Algorithm 3 steps 1 and 4: scan clustering, circle fit and the leg heuristics.
#include <doctest/doctest.h>

#include <random>

#include "actionpool/perception/leg_detector.hpp"
#include "actionpool/perception/scan_segmentation.hpp"
#include "synthetic_world.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {
hal::LaserScan scan_of(const synth::Scene& scene, hal::Pose2 robot = {}, double noise = 0.01) {
  std::mt19937 rng(7);
  synth::LaserModel m;
  m.noise = noise;
  return synth::cast(scene, robot, 0, rng, m);
}

// The segment whose points are nearest to p (the tests place one object there).
const ScanSegment* segment_near(const std::vector<ScanSegment>& segs, const Eigen::Vector2d& p, double within = 0.5) {
  const ScanSegment* best = nullptr;
  double bd = within;
  for (const auto& s : segs)
    for (const auto& q : s.points)
      if ((q - p).norm() < bd) {
        bd = (q - p).norm();
        best = &s;
      }
  return best;
}
}  // namespace

TEST_CASE("segmentation cuts at range jumps and keeps world coordinates") {
  synth::Scene scene;
  scene.walls = {{{3, -3}, {3, 3}}};
  scene.circles = {{{1.5, 0}, 0.06}, {{1.5, 0.25}, 0.06}};
  hal::Pose2 robot{1.0, 2.0, 0.0};
  scene.walls = {{{4, -1}, {4, 5}}};
  scene.circles = {{{2.5, 2.0}, 0.06}, {{2.5, 2.25}, 0.06}};
  const auto scan = scan_of(scene, robot, 0.0);
  const auto segs = segment_scan(scan);
  // The wall is cut into three pieces by the two legs in front of it, plus the two legs.
  CHECK(segs.size() == 5);
  const auto* leg = segment_near(segs, {2.44, 2.0});
  REQUIRE(leg != nullptr);
  for (const auto& p : leg->points) CHECK((p - Eigen::Vector2d(2.5, 2.0)).norm() == doctest::Approx(0.06).epsilon(0.01));
  CHECK(sensor_position(scan).isApprox(Eigen::Vector2d(1.0, 2.0)));
}

TEST_CASE("a no-return ray separates clusters") {
  hal::LaserScan scan;
  scan.angle_min = 0;
  scan.angle_increment = 0.01;
  scan.range_max = 5.6;
  scan.ranges = {2.0f, 2.0f, 5.6f, 2.0f, 2.0f};
  CHECK(segment_scan(scan).size() == 2);
}

TEST_CASE("circle fit recovers centre and radius of a noisy half arc") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.003);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 12; ++i) {
    const double a = std::numbers::pi / 2 + i * std::numbers::pi / 12;
    pts.emplace_back(1 + 0.07 * std::cos(a) + n(rng), 2 + 0.07 * std::sin(a) + n(rng));
  }
  const auto fit = fit_circle(pts);
  REQUIRE(fit.ok);
  CHECK(fit.radius == doctest::Approx(0.07).epsilon(0.1));
  CHECK((fit.centre - Eigen::Vector2d(1, 2)).norm() < 0.01);
  CHECK(fit.rms < 0.005);
  std::vector<Eigen::Vector2d> line{{0, 0}, {1, 1}};
  CHECK_FALSE(fit_circle(line).ok);
}

TEST_CASE("leg heuristics: legs pass, pillars, chair legs and walls do not") {
  const Eigen::Vector2d origin(0, 0);
  auto verdict_at = [&](const synth::Scene& scene, Eigen::Vector2d where) {
    const auto segs = segment_scan(scan_of(scene));
    const auto* s = segment_near(segs, where);
    REQUIRE(s != nullptr);
    return classify_leg(*s, origin, LegHeuristics{});
  };
  for (double d : {1.0, 2.5, 4.0}) {
    CAPTURE(d);
    synth::Scene leg;
    leg.circles = {{{d, 0.3}, 0.06}};
    LegCandidate c;
    const auto segs = segment_scan(scan_of(leg));
    const auto* s = segment_near(segs, {d - 0.06, 0.3});
    REQUIRE(s != nullptr);
    CHECK(classify_leg(*s, origin, LegHeuristics{}, &c) == LegVerdict::Leg);
    CHECK((c.centre - Eigen::Vector2d(d, 0.3)).norm() < 0.05);
  }
  synth::Scene pillar;
  pillar.circles = {{{2.0, 0.0}, 0.15}};
  CHECK(verdict_at(pillar, {1.85, 0.0}) == LegVerdict::TooWide);
  synth::Scene chair;
  chair.circles = {{{1.5, 0.0}, 0.015}};
  const auto v = verdict_at(chair, {1.485, 0.0});
  CHECK((v == LegVerdict::TooThin || v == LegVerdict::TooFewPoints));
  synth::Scene wall;
  wall.walls = {{{2, -2}, {2, 2}}};
  CHECK(verdict_at(wall, {2.0, 0.0}) == LegVerdict::TooWide);
  // A short flat board (a box edge) is leg-sized but flat.
  synth::Scene board;
  board.walls = {{{1.5, -0.06}, {1.5, 0.06}}};
  CHECK(verdict_at(board, {1.5, 0.0}) == LegVerdict::NotConvex);
}
