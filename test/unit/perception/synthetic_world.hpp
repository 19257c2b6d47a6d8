#pragma once
// Test support (not a test): a tiny planar world of circles (legs, pillars, chair legs) and wall
// segments, ray-cast into hal::LaserScan like a Hokuyo URG, and scripted walking humans whose two
// legs swing. Independent of the simulator so the perception tests never wait for it; the
// simulator-driven tests live in test_sim_*.cpp.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "actionpool/hal/sensors.hpp"

namespace synth {

struct Circle {
  Eigen::Vector2d c;
  double r;
};
struct Wall {
  Eigen::Vector2d a, b;
};

struct Scene {
  std::vector<Circle> circles;
  std::vector<Wall> walls;
};

// Straight walk a -> b -> a ... at `speed`, with legs 0.2 m apart sideways swinging +-0.2 m.
struct Walker {
  Eigen::Vector2d a, b;
  double speed = 1.0;
  double phase = 0;  // [s] offset along the path
  double leg_radius = 0.06;

  Eigen::Vector2d centre(double t) const {
    const double len = (b - a).norm();
    double s = std::fmod(speed * (t + phase), 2 * len);
    if (s < 0) s += 2 * len;
    const double along = s <= len ? s : 2 * len - s;
    return a + (b - a) / len * along;
  }
  Eigen::Vector2d heading(double t) const {
    const double len = (b - a).norm();
    double s = std::fmod(speed * (t + phase), 2 * len);
    if (s < 0) s += 2 * len;
    return (s <= len ? (b - a) : (a - b)) / len;
  }
  std::vector<Circle> legs(double t) const {
    const Eigen::Vector2d c = centre(t), h = heading(t), n(-h.y(), h.x());
    const double swing = 0.2 * std::sin(2 * std::numbers::pi * 0.9 * speed * t);
    return {{c + 0.1 * n + swing * h, leg_radius}, {c - 0.1 * n - swing * h, leg_radius}};
  }
};

struct LaserModel {
  double angle_min = -2.0944;      // URG-04LX: 240 degrees
  double angle_increment = 0.006136;  // 0.35 degrees
  int rays = 683;
  double range_max = 5.6;
  double noise = 0.01;             // [m] range noise sigma
};

inline double ray_circle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Circle& c) {
  const Eigen::Vector2d oc = o - c.c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - c.r * c.r;
  const double disc = b * b - cc;
  if (disc < 0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t > 1e-6 ? t : INFINITY;
}

inline double ray_wall(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Wall& w) {
  const Eigen::Vector2d e = w.b - w.a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < 1e-12) return INFINITY;
  const Eigen::Vector2d ao = w.a - o;
  const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;
  const double u = (ao.x() * d.y() - ao.y() * d.x()) / den;
  return (t > 1e-6 && u >= 0 && u <= 1) ? t : INFINITY;
}

inline actionpool::hal::LaserScan cast(const Scene& scene, const actionpool::hal::Pose2& robot, double stamp,
                                       std::mt19937& rng, const LaserModel& m = {}) {
  actionpool::hal::LaserScan s;
  s.stamp = stamp;
  s.angle_min = m.angle_min;
  s.angle_increment = m.angle_increment;
  s.range_max = m.range_max;
  s.robot_pose = robot;
  s.ranges.resize(static_cast<std::size_t>(m.rays));
  std::normal_distribution<double> noise(0, m.noise);
  const Eigen::Vector2d o(robot.x, robot.y);
  for (int i = 0; i < m.rays; ++i) {
    const double a = robot.theta + m.angle_min + i * m.angle_increment;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double best = INFINITY;
    for (const auto& c : scene.circles) best = std::min(best, ray_circle(o, d, c));
    for (const auto& w : scene.walls) best = std::min(best, ray_wall(o, d, w));
    s.ranges[static_cast<std::size_t>(i)] =
        best < m.range_max ? static_cast<float>(best + noise(rng)) : static_cast<float>(m.range_max);
  }
  return s;
}

// A room with four walls around (0,0)-(w,h).
inline std::vector<Wall> room(double w, double h) {
  return {{{0, 0}, {w, 0}}, {{w, 0}, {w, h}}, {{w, h}, {0, h}}, {{0, h}, {0, 0}}};
}

// Four chair legs of radius r in a square of side `side` centred at c.
inline std::vector<Circle> chair(const Eigen::Vector2d& c, double side = 0.4, double r = 0.015) {
  const double h = side / 2;
  return {{c + Eigen::Vector2d(h, h), r}, {c + Eigen::Vector2d(-h, h), r}, {c + Eigen::Vector2d(h, -h), r},
          {c + Eigen::Vector2d(-h, -h), r}};
}

}  // namespace synth
