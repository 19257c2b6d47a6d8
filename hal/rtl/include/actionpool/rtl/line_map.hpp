#pragma once
// The vector line map of the walls (thesis Fig. 6.9, §7.2.1: "a simplified line map of the walls
// ... used to obtain an obstacle-free path"). Visibility between two points for a disc-shaped
// robot of radius r is "no wall segment closer than r to the line between them"; a uniform grid
// makes that test cost a few cells instead of every wall, because selection asks it thousands of
// times per re-selection (SPEC §9). Immutable after construction, so safe to share across threads.
#include <cstdint>
#include <vector>

#include "actionpool/rtl/vec2.hpp"

namespace actionpool::rtl {

struct Segment {
  Vec2 a, b;
};

// Squared distance between segments [p0,p1] and [q0,q1].
double segment_distance_sq(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1);
// Squared distance from point p to segment [a,b].
double point_segment_distance_sq(Vec2 p, Vec2 a, Vec2 b);

class LineMap {
 public:
  LineMap() = default;
  // grid_radius: the largest robot radius queries will use with the grid; larger radii fall
  // back to testing every wall (still correct).
  explicit LineMap(std::vector<Segment> walls, double grid_radius = 0.5, double cell = 0.7);

  const std::vector<Segment>& walls() const { return walls_; }
  bool empty() const { return walls_.empty(); }

  // True if a disc of `radius` can move along the straight line a→b without touching a wall.
  bool free_line(Vec2 a, Vec2 b, double radius) const;
  // The same, with a hint: `*wall` is a wall that blocked a similar line before (or kNoWall) and is
  // tested first; a blocked line leaves its blocking wall there. Exact either way; fast when
  // successive queries (a robot that moved a little, the same target) hit the same wall.
  static constexpr std::uint32_t kNoWall = 0xffffffffu;
  bool free_line(Vec2 a, Vec2 b, double radius, std::uint32_t* wall) const;
  // Distance from p to the nearest wall (infinity if there is none).
  double clearance(Vec2 p) const;
  // First hit of the ray origin + t*dir (|dir| = 1) with a wall, t in [0, max_range]; returns
  // max_range if nothing is hit.
  double ray_cast(Vec2 origin, Vec2 dir, double max_range) const;

  Vec2 min_corner() const { return lo_; }
  Vec2 max_corner() const { return hi_; }

 private:
  std::vector<Segment> walls_;
  double grid_radius_ = 0.5;
  double cell_ = 1.0;
  Vec2 lo_{0, 0}, hi_{0, 0};
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;  // CSR: walls of cell c are cell_walls_[start[c]..start[c+1])
  std::vector<std::uint32_t> cell_walls_;

  bool free_line_brute(Vec2 a, Vec2 b, double radius, std::uint32_t* wall) const;
  template <class F>
  void walk_cells(Vec2 a, Vec2 b, F&& visit) const;  // visit(cell index) along a→b; stops on true
};

}  // namespace actionpool::rtl
