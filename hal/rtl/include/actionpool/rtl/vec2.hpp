#pragma once
// A plain 2D vector for the planar geometry of the real-time layer (map frame, metres).
#include <cmath>

namespace actionpool::rtl {

struct Vec2 {
  double x = 0, y = 0;
  Vec2() = default;
  constexpr Vec2(double x_, double y_) : x(x_), y(y_) {}
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  double dot(Vec2 o) const { return x * o.x + y * o.y; }
  double cross(Vec2 o) const { return x * o.y - y * o.x; }
  double norm() const { return std::sqrt(x * x + y * y); }  // not hypot: 10x faster, no overflow here
  double norm_sq() const { return x * x + y * y; }
  bool operator==(const Vec2&) const = default;
};

inline double distance(Vec2 a, Vec2 b) { return (a - b).norm(); }
// Wrap an angle to (-pi, pi].
inline double wrap_angle(double a) {
  // The common cases (already wrapped, or a difference of two wrapped angles) without a division.
  if (a > M_PI) a -= 2 * M_PI;
  else if (a <= -M_PI) a += 2 * M_PI;
  if (a > M_PI || a <= -M_PI) {
    a = std::remainder(a, 2 * M_PI);
    if (a <= -M_PI) a += 2 * M_PI;
  }
  return a;
}

}  // namespace actionpool::rtl
