#include "actionpool/rtl/line_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace actionpool::rtl {

double point_segment_distance_sq(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = ab.norm_sq();
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + ab * t - p).norm_sq();
}

namespace {
// Proper or touching intersection of two segments.
bool segments_intersect(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  const Vec2 r = p1 - p0, s = q1 - q0;
  const double d1 = r.cross(q0 - p0), d2 = r.cross(q1 - p0);
  const double d3 = s.cross(p0 - q0), d4 = s.cross(p1 - q0);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return false;  // collinear / touching cases are covered by the endpoint distances (0)
}
}  // namespace

double segment_distance_sq(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  if (segments_intersect(p0, p1, q0, q1)) return 0.0;
  return std::min({point_segment_distance_sq(p0, q0, q1), point_segment_distance_sq(p1, q0, q1),
                   point_segment_distance_sq(q0, p0, p1), point_segment_distance_sq(q1, p0, p1)});
}

LineMap::LineMap(std::vector<Segment> walls, double grid_radius, double cell)
    : walls_(std::move(walls)), grid_radius_(grid_radius), cell_(cell > 0 ? cell : 1.0) {
  if (walls_.empty()) return;
  lo_ = hi_ = walls_.front().a;
  for (const auto& w : walls_) {
    for (Vec2 p : {w.a, w.b}) {
      lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)};
      hi_ = {std::max(hi_.x, p.x), std::max(hi_.y, p.y)};
    }
  }
  // Margin so that every point within grid_radius of a wall lies inside the grid.
  const double m = grid_radius_ + cell_;
  lo_ = lo_ - Vec2{m, m};
  hi_ = hi_ + Vec2{m, m};
  nx_ = std::max(1, static_cast<int>(std::ceil((hi_.x - lo_.x) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi_.y - lo_.y) / cell_)));
  // A wall is listed in every cell that holds a point within grid_radius of it, so a line that
  // comes that close passes through a cell listing it.
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) * ny_);
  const double reach = grid_radius_ + cell_ * 0.7072;  // cell centre to corner = cell/sqrt(2)
  for (std::uint32_t i = 0; i < walls_.size(); ++i) {
    const auto& w = walls_[i];
    const int x0 = std::max(0, static_cast<int>((std::min(w.a.x, w.b.x) - grid_radius_ - lo_.x) / cell_));
    const int x1 = std::min(nx_ - 1, static_cast<int>((std::max(w.a.x, w.b.x) + grid_radius_ - lo_.x) / cell_));
    const int y0 = std::max(0, static_cast<int>((std::min(w.a.y, w.b.y) - grid_radius_ - lo_.y) / cell_));
    const int y1 = std::min(ny_ - 1, static_cast<int>((std::max(w.a.y, w.b.y) + grid_radius_ - lo_.y) / cell_));
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) {
        const Vec2 c{lo_.x + (cx + 0.5) * cell_, lo_.y + (cy + 0.5) * cell_};
        if (point_segment_distance_sq(c, w.a, w.b) <= reach * reach) cells[static_cast<std::size_t>(cy) * nx_ + cx].push_back(i);
      }
  }
  cell_start_.reserve(cells.size() + 1);
  cell_start_.push_back(0);
  for (const auto& c : cells) {
    cell_walls_.insert(cell_walls_.end(), c.begin(), c.end());
    cell_start_.push_back(static_cast<std::uint32_t>(cell_walls_.size()));
  }
}

// Amanatides & Woo traversal of the cells the line a→b passes through.
template <class F>
void LineMap::walk_cells(Vec2 a, Vec2 b, F&& visit) const {
  const Vec2 d = b - a;
  auto cell_of = [&](double v, double lo) { return static_cast<int>(std::floor((v - lo) / cell_)); };
  int cx = cell_of(a.x, lo_.x), cy = cell_of(a.y, lo_.y);
  const int ex = cell_of(b.x, lo_.x), ey = cell_of(b.y, lo_.y);
  const int sx = d.x > 0 ? 1 : (d.x < 0 ? -1 : 0), sy = d.y > 0 ? 1 : (d.y < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = sx ? cell_ / std::abs(d.x) : inf, tdy = sy ? cell_ / std::abs(d.y) : inf;
  double tmx = sx ? ((lo_.x + (cx + (sx > 0 ? 1 : 0)) * cell_) - a.x) / d.x : inf;
  double tmy = sy ? ((lo_.y + (cy + (sy > 0 ? 1 : 0)) * cell_) - a.y) / d.y : inf;
  for (int guard = 0; guard < nx_ + ny_ + 4; ++guard) {
    if (cx >= 0 && cy >= 0 && cx < nx_ && cy < ny_ && visit(cy * nx_ + cx)) return;
    if (cx == ex && cy == ey) return;
    if (tmx < tmy) {
      if (tmx > 1.0) return;
      tmx += tdx;
      cx += sx;
    } else {
      if (tmy > 1.0) return;
      tmy += tdy;
      cy += sy;
    }
  }
}

namespace {
// Cheap exact rejection before the full segment distance: a wall whose two ends lie farther than
// r on the same side of the query line, or both beyond one of its ends, cannot be within r.
struct Query {
  Vec2 a, d;
  double len, inv, r;
  Query(Vec2 a_, Vec2 b_, double r_) : a(a_), d(b_ - a_), len(d.norm()), inv(len > 0 ? 1 / len : 0), r(r_) {}
  bool far(const Segment& w) const {
    if (len == 0) return false;
    const double s0 = d.cross(w.a - a) * inv, s1 = d.cross(w.b - a) * inv;
    if ((s0 > r && s1 > r) || (s0 < -r && s1 < -r)) return true;
    const double t0 = d.dot(w.a - a) * inv, t1 = d.dot(w.b - a) * inv;
    return (t0 < -r && t1 < -r) || (t0 > len + r && t1 > len + r);
  }
};
}  // namespace

bool LineMap::free_line_brute(Vec2 a, Vec2 b, double radius, std::uint32_t* wall) const {
  const double r2 = radius * radius;
  const Query q(a, b, radius);
  for (std::uint32_t i = 0; i < walls_.size(); ++i)
    if (!q.far(walls_[i]) && segment_distance_sq(a, b, walls_[i].a, walls_[i].b) < r2) {
      *wall = i;
      return false;
    }
  return true;
}

bool LineMap::free_line(Vec2 a, Vec2 b, double radius) const {
  std::uint32_t none = kNoWall;
  return free_line(a, b, radius, &none);
}

bool LineMap::free_line(Vec2 a, Vec2 b, double radius, std::uint32_t* wall) const {
  if (walls_.empty()) return true;
  if (*wall < walls_.size() && segment_distance_sq(a, b, walls_[*wall].a, walls_[*wall].b) < radius * radius)
    return false;  // still blocked by the same wall
  if (radius > grid_radius_ || a.x < lo_.x || a.y < lo_.y || a.x > hi_.x || a.y > hi_.y || b.x < lo_.x ||
      b.y < lo_.y || b.x > hi_.x || b.y > hi_.y)
    return free_line_brute(a, b, radius, wall);
  const double r2 = radius * radius;
  const Query q(a, b, radius);
  bool blocked = false;
  walk_cells(a, b, [&](int c) {
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t w = cell_walls_[k];  // a wall seen in an earlier cell is re-tested: cheap
      if (!q.far(walls_[w]) && segment_distance_sq(a, b, walls_[w].a, walls_[w].b) < r2) {
        blocked = true;
        *wall = w;
        return true;
      }
    }
    return false;
  });
  return !blocked;
}

double LineMap::clearance(Vec2 p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& w : walls_) best = std::min(best, point_segment_distance_sq(p, w.a, w.b));
  return std::sqrt(best);
}

double LineMap::ray_cast(Vec2 o, Vec2 dir, double max_range) const {
  double best = max_range;
  for (const auto& w : walls_) {
    const Vec2 s = w.b - w.a;
    const double den = dir.cross(s);
    if (std::abs(den) < 1e-12) continue;
    const Vec2 q = w.a - o;
    const double t = q.cross(s) / den;
    const double u = q.cross(dir) / den;
    if (t >= 0 && t < best && u >= 0 && u <= 1) best = t;
  }
  return best;
}

}  // namespace actionpool::rtl
