// Roadmap path planning (thesis Algorithm 2) and the line map's visibility test.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "actionpool/rtl/planner.hpp"

using namespace actionpool::rtl;

namespace {

bool brute_free(const std::vector<Segment>& walls, Vec2 a, Vec2 b, double r) {
  for (const auto& w : walls)
    if (segment_distance_sq(a, b, w.a, w.b) < r * r) return false;
  return true;
}

std::vector<Segment> random_walls(std::mt19937& rng, int n, double size) {
  std::uniform_real_distribution<double> u(0, size), len(0.5, 3.0), ang(0, 2 * M_PI);
  std::vector<Segment> walls;
  for (int i = 0; i < n; ++i) {
    const Vec2 a{u(rng), u(rng)};
    const double l = len(rng), t = ang(rng);
    walls.push_back({a, a + Vec2{l * std::cos(t), l * std::sin(t)}});
  }
  return walls;
}

}  // namespace

TEST_CASE("segment distances") {
  CHECK(segment_distance_sq({0, 0}, {2, 0}, {1, -1}, {1, 1}) == 0.0);  // crossing
  CHECK(segment_distance_sq({0, 0}, {2, 0}, {0, 1}, {2, 1}) == doctest::Approx(1.0));
  CHECK(segment_distance_sq({0, 0}, {1, 0}, {2, 0}, {3, 0}) == doctest::Approx(1.0));  // collinear, apart
  CHECK(point_segment_distance_sq({1, 2}, {0, 0}, {2, 0}) == doctest::Approx(4.0));
  CHECK(point_segment_distance_sq({3, 1}, {0, 0}, {2, 0}) == doctest::Approx(2.0));
}

TEST_CASE("the grid visibility test agrees with testing every wall") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 11);
  const auto walls = random_walls(rng, 40, 10);
  const LineMap map(walls, 0.5, 0.7);
  int blocked = 0, free = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    const double r = (i % 3) * 0.2;  // 0, 0.2, 0.4 (all within the grid radius)
    const bool expect = brute_free(walls, a, b, r);
    REQUIRE(map.free_line(a, b, r) == expect);
    (expect ? free : blocked)++;
  }
  CHECK(free > 1000);
  CHECK(blocked > 1000);
  // With a blocking-wall hint carried from query to query (as the base Resource does per target):
  // the same answers, and a blocked line leaves a wall that really blocks it.
  std::uint32_t hint = LineMap::kNoWall;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    const bool expect = brute_free(walls, a, b, 0.3);
    REQUIRE(map.free_line(a, b, 0.3, &hint) == expect);
    if (!expect) REQUIRE(segment_distance_sq(a, b, walls[hint].a, walls[hint].b) < 0.09);
  }
  // A radius beyond the grid's falls back to the exhaustive test, still right.
  for (int i = 0; i < 2000; ++i) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    REQUIRE(map.free_line(a, b, 0.8) == brute_free(walls, a, b, 0.8));
  }
}

TEST_CASE("ray casting hits the nearest wall") {
  const LineMap map({{{2, -1}, {2, 1}}, {{4, -1}, {4, 1}}});
  CHECK(map.ray_cast({0, 0}, {1, 0}, 10) == doctest::Approx(2.0));
  CHECK(map.ray_cast({3, 0}, {1, 0}, 10) == doctest::Approx(1.0));
  CHECK(map.ray_cast({0, 0}, {0, 1}, 10) == 10);
  CHECK(map.clearance({3, 0}) == doctest::Approx(1.0));
}

TEST_CASE("Algorithm 2 step 1: the direct line when it is free") {
  Roadmap rm;
  rm.nodes = {{1, {0, 5}, ""}, {2, {10, 5}, ""}};
  rm.edges = {{0, 1}};
  const Planner p(LineMap({{{5, -2}, {5, 2}}}), rm, 0.2);
  auto direct = p.plan({0, 3}, {10, 3});
  REQUIRE(direct);
  CHECK(direct->direct);
  CHECK(direct->points.size() == 2);
  CHECK(direct->length == doctest::Approx(10.0));
  // Blocked: over the roadmap, around the wall; one node suffices since (0, 5) sees the goal.
  auto around = p.plan({0, 0}, {10, 0});
  REQUIRE(around);
  CHECK_FALSE(around->direct);
  REQUIRE(around->points.size() == 3);
  CHECK(around->length == doctest::Approx(std::sqrt(125.0) + 5));
}

TEST_CASE("no path: nothing visible, or the roadmap is cut") {
  Roadmap rm;
  rm.nodes = {{1, {0, 5}, ""}, {2, {10, 5}, ""}};
  rm.edges = {{0, 1}};
  // A wall cuts the only edge: the planner drops it.
  const Planner p(LineMap({{{5, -10}, {5, 10}}}), rm, 0.2);
  CHECK(p.dropped_edges() == 1);
  CHECK_FALSE(p.plan({0, 0}, {10, 0}).has_value());
  // Nothing visible: the start is boxed in by walls, so neither the goal nor any roadmap node can
  // be seen from it, while the roadmap itself is intact.
  Roadmap open_rm;
  open_rm.nodes = {{1, {-5, 5}, ""}, {2, {5, 5}, ""}};
  open_rm.edges = {{0, 1}};
  const Planner boxed(LineMap({{{-1, -1}, {1, -1}}, {{1, -1}, {1, 1}}, {{1, 1}, {-1, 1}}, {{-1, 1}, {-1, -1}}}), open_rm, 0.2);
  CHECK(boxed.dropped_edges() == 0);
  CHECK_FALSE(boxed.plan({0, 0}, {5, 6}).has_value());
  CHECK(boxed.plan({-5, 6}, {5, 6}).has_value());  // from outside the box the same goal is reachable
}

TEST_CASE("the planner's path is the shortest over the roadmap (brute force on random graphs)") {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0, 10);
  int checked = 0, via_roadmap = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto walls = random_walls(rng, 6, 10);
    const double r = 0.15;
    Roadmap rm;
    const int n = 5 + static_cast<int>(rng() % 8);
    for (int i = 0; i < n; ++i) rm.nodes.push_back({i + 1, {u(rng), u(rng)}, ""});
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (rng() % 3 == 0) rm.edges.push_back({i, j});
    const Planner p(LineMap(walls, 0.5), rm, r);
    const Vec2 s{u(rng), u(rng)}, g{u(rng), u(rng)};
    // Floyd-Warshall over start, goal and nodes with every free connection Algorithm 2 may use.
    const int m = n + 2, S = n, G = n + 1;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<std::vector<double>> d(m, std::vector<double>(m, inf));
    for (int k = 0; k < m; ++k) d[k][k] = 0;
    for (auto [a, b] : rm.edges)
      if (brute_free(walls, rm.nodes[a].p, rm.nodes[b].p, r)) d[a][b] = d[b][a] = distance(rm.nodes[a].p, rm.nodes[b].p);
    for (int k = 0; k < n; ++k) {
      if (brute_free(walls, s, rm.nodes[k].p, r)) d[S][k] = distance(s, rm.nodes[k].p);
      if (brute_free(walls, rm.nodes[k].p, g, r)) d[k][G] = distance(rm.nodes[k].p, g);
    }
    if (brute_free(walls, s, g, r)) d[S][G] = distance(s, g);
    for (int k = 0; k < m; ++k)
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
    const auto path = p.plan(s, g);
    CAPTURE(trial);
    if (d[S][G] == inf) {
      CHECK_FALSE(path.has_value());
      continue;
    }
    REQUIRE(path.has_value());
    CHECK(path->length == doctest::Approx(d[S][G]).epsilon(1e-9));
    double sum = 0;
    for (std::size_t k = 0; k + 1 < path->points.size(); ++k) {
      CHECK(brute_free(walls, path->points[k], path->points[k + 1], r));
      sum += distance(path->points[k], path->points[k + 1]);
    }
    CHECK(sum == doctest::Approx(path->length).epsilon(1e-9));
    CHECK(path->points.front() == s);
    CHECK(path->points.back() == g);
    // The batch form (one search, cached goal nodes) gives the same length.
    const auto search = p.search_from(s);
    const auto c = p.cost(search, g, p.visible_nodes(g));
    REQUIRE(c.has_value());
    CHECK(c->length == doctest::Approx(path->length).epsilon(1e-12));
    ++checked;
    via_roadmap += path->direct ? 0 : 1;
  }
  CHECK(checked > 150);
  CHECK(via_roadmap > 50);  // the roadmap was really needed in many of them
}

TEST_CASE("visibility graph: around a wall's end at the shortest length, never longer than the roadmap") {
  // A wall from (5, -3) to (5, 2); no roadmap at all: the corner nodes alone find the way round.
  const double r = 0.3;
  PlannerOptions opt;
  opt.visibility_graph = true;
  const Planner p(LineMap({{{5, -3}, {5, 2}}}), Roadmap{}, r, opt);
  CHECK(p.nodes().size() >= 5);
  auto path = p.plan({0, 0}, {10, 0});
  REQUIRE(path);
  // The shortest way for a disc of radius r: tangent to the circle of radius r round (5, 2).
  const double d = std::hypot(5.0, 2.0), t = std::sqrt(d * d - r * r);
  const double ang = 2 * M_PI - 2 * std::atan2(5.0, 2.0) - 2 * std::acos(r / d);  // arc between the tangents
  const double optimal = 2 * t + r * ang;
  CHECK(path->length >= optimal - 1e-9);
  CHECK(path->length <= optimal * 1.01);
  for (std::size_t k = 0; k + 1 < path->points.size(); ++k) CHECK(p.free_line(path->points[k], path->points[k + 1]));

  // Random worlds: never longer than Algorithm 2 on a random roadmap, every leg free.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0, 10);
  int compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const auto walls = random_walls(rng, 6, 10);
    Roadmap rm;
    for (int i = 0; i < 10; ++i) rm.nodes.push_back({i + 1, {u(rng), u(rng)}, ""});
    for (int i = 0; i < 10; ++i)
      for (int j = i + 1; j < 10; ++j) rm.edges.push_back({i, j});
    const Planner plain(LineMap(walls, 0.5), rm, 0.15);
    const Planner vis(LineMap(walls, 0.5), rm, 0.15, opt);
    const Vec2 s{u(rng), u(rng)}, g{u(rng), u(rng)};
    const auto a = plain.plan(s, g);
    const auto b = vis.plan(s, g);
    if (!a) continue;
    CAPTURE(trial);
    REQUIRE(b.has_value());
    CHECK(b->length <= a->length + 1e-9);
    for (std::size_t k = 0; k + 1 < b->points.size(); ++k) CHECK(brute_free(walls, b->points[k], b->points[k + 1], 0.15));
    ++compared;
  }
  CHECK(compared > 50);
}

TEST_CASE("a start or goal inside the inflation, where the body fits, is escaped; where it does not, no path") {
  Roadmap rm;
  rm.nodes = {{1, {2, 2}, ""}, {2, {8, 2}, ""}};
  rm.edges = {{0, 1}};
  PlannerOptions opt;
  opt.body_radius = 0.25;  // planning radius 0.3: 5 cm of inflation
  const std::vector<Segment> walls = {{{0, 0}, {10, 0}}, {{5, 0}, {5, 1.5}}};
  const Planner p(LineMap(walls), rm, 0.3, opt);
  const Planner strict(LineMap(walls), rm, 0.3);
  const Vec2 start{1, 0.27}, goal{9, 0.28};  // 27 and 28 cm from the wall: the body fits
  CHECK_FALSE(strict.plan(start, goal).has_value());
  auto e = p.escape(start);
  REQUIRE(e);
  CHECK(p.point_free(*e));
  CHECK(distance(*e, start) < 0.06);
  auto path = p.plan(start, goal);
  REQUIRE(path);
  CHECK(path->points.front() == start);
  CHECK(path->points.back() == goal);
  CHECK(path->points[1] == *e);
  // Every leg is free for the body; the inner legs for the planning radius.
  for (std::size_t k = 0; k + 1 < path->points.size(); ++k) {
    CHECK(brute_free(walls, path->points[k], path->points[k + 1], 0.25));
    if (k > 0 && k + 2 < path->points.size()) CHECK(brute_free(walls, path->points[k], path->points[k + 1], 0.3));
  }
  // 20 cm from the wall the body itself does not fit: no path, no escape.
  CHECK_FALSE(p.escape({1, 0.2}).has_value());
  CHECK_FALSE(p.plan({1, 0.2}, goal).has_value());
}
