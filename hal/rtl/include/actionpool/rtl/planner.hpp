#pragma once
// Roadmap path planning, thesis Algorithm 2: (1) the direct line if it is free; else (2) roadmap
// nodes with a free line from the start and (3) with a free line to the goal, and (4) Dijkstra
// between them. Where the thesis takes the single nearest node at each end, we consider every
// visible node at each end with its straight-line cost (a multi-source Dijkstra), which is never
// longer and costs the same. "Free" = a disc of the robot's radius clears every wall.
//
// Selection asks for thousands of path lengths from one start: search_from() runs ONE Dijkstra,
// cost() then needs only the goal's visible nodes, which callers cache per target (GoalNodes).
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "actionpool/rtl/line_map.hpp"
#include "actionpool/rtl/roadmap.hpp"

namespace actionpool::rtl {

struct Path {
  std::vector<Vec2> points;  // start, [roadmap nodes ...], goal
  double length = 0;
  bool direct = false;
};

// A roadmap node seen from a point, with the straight-line distance to it.
struct NodeLink {
  int node = 0;
  double distance = 0;
  double heading = 0;  // of the line from the node to the point
};
using GoalNodes = std::vector<NodeLink>;

// Cost of a planned path without the points: length and the turning it needs.
struct PathCost {
  double length = 0;
  double interior_turn = 0;  // sum of |heading changes| at the path's inner points [rad]
  double first_heading = 0;  // of the first leg (start → next point)
  double last_heading = 0;   // of the last leg (→ goal)
  bool direct = false;
  bool degenerate = false;   // start == goal: no headings
};

class Planner {
 public:
  Planner(LineMap map, Roadmap roadmap, double robot_radius);

  const LineMap& map() const { return map_; }
  const Roadmap& roadmap() const { return roadmap_; }
  double radius() const { return radius_; }
  int dropped_edges() const { return dropped_edges_; }  // roadmap edges that cross a wall

  bool free_line(Vec2 a, Vec2 b) const { return map_.free_line(a, b, radius_); }
  bool free_line(Vec2 a, Vec2 b, std::uint32_t* wall_hint) const { return map_.free_line(a, b, radius_, wall_hint); }
  GoalNodes visible_nodes(Vec2 p) const;

  // Dijkstra from every node visible from `start` (cost = straight line to it).
  struct Search {
    Vec2 start;
    std::vector<double> dist;      // per node; infinity when unreachable
    std::vector<int> prev;         // previous node, -1 for a node entered from the start
    std::vector<double> turn;      // sum of turns at inner points before arriving at the node
    std::vector<double> heading;   // heading of the leg arriving at the node
    std::vector<double> first;     // heading of the path's first leg (start -> first node)
  };
  Search search_from(Vec2 start) const;

  // Cost / path from the search's start to goal; nullopt if there is no path. check_direct = false
  // when the caller already knows the direct line is blocked.
  std::optional<PathCost> cost(const Search& s, Vec2 goal, std::span<const NodeLink> goal_nodes, bool check_direct = true) const;
  std::optional<Path> path(const Search& s, Vec2 goal, const GoalNodes& goal_nodes) const;

  // Algorithm 2 in one call.
  std::optional<Path> plan(Vec2 start, Vec2 goal) const;

 private:
  LineMap map_;
  Roadmap roadmap_;
  double radius_;
  int dropped_edges_ = 0;
  // Adjacency (CSR) of edges that are free for the robot.
  std::vector<int> adj_start_;
  std::vector<std::pair<int, double>> adj_;

  // Best goal node: argmin dist[n] + |n - goal|; -1 if none.
  int best_goal_node(const Search& s, const GoalNodes& goal_nodes, double* total) const;
};

}  // namespace actionpool::rtl
