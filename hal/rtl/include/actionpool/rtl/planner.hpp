#pragma once
// Roadmap path planning, thesis Algorithm 2: (1) the direct line if it is free; else (2) roadmap
// nodes with a free line from the start and (3) with a free line to the goal, and (4) Dijkstra
// between them. Where the thesis takes the single nearest node at each end, we consider every
// visible node at each end with its straight-line cost (a multi-source Dijkstra), which is never
// longer and costs the same. "Free" = a disc of the robot's radius clears every wall.
//
// Selection asks for thousands of path lengths from one start: search_from() runs ONE Dijkstra,
// cost() then needs only the goal's visible nodes, which callers cache per target (GoalNodes).
//
// With PlannerOptions::visibility_graph the hand-drawn roadmap detours (up to 3x in the shipped
// worlds, issue 11) are gone: corner nodes on a polygon around every convex vertex of the map join
// the roadmap nodes, and every pair of nodes that see each other is an edge, so a path is within a
// few per cent of the shortest one. A start or goal where the robot's body fits but that lies within
// the planner's (larger) radius of a wall is first escaped to the nearest free point.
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

struct PlannerOptions {
  bool visibility_graph = false;  // corner nodes + every free node pair as an edge (else roadmap edges)
  double corner_step = 0.7854;    // angular step of the corner polygons [rad] (45°)
  bool inside_extent = false;     // corner nodes only inside the walls' bounding box (a building)
  double corner_clearance = 0.0;  // corner nodes this much beyond the planning radius where it fits [m]
  double body_radius = 0;         // the robot's own radius (<= planning radius); 0: the same
  double escape_max = 0.6;        // how far to look for a free point from inside the inflation [m]
};

class Planner {
 public:
  Planner(LineMap map, Roadmap roadmap, double robot_radius, PlannerOptions options = {});

  const LineMap& map() const { return map_; }
  const Roadmap& roadmap() const { return roadmap_; }
  double radius() const { return radius_; }
  int dropped_edges() const { return dropped_edges_; }  // roadmap edges that cross a wall
  const PlannerOptions& options() const { return opt_; }
  // Every graph node: the roadmap's (same indices) followed by the corner nodes.
  const std::vector<Vec2>& nodes() const { return nodes_; }
  std::size_t edges() const { return adj_.size() / 2; }

  // The planning disc fits at p (no wall within the planning radius).
  bool point_free(Vec2 p) const { return map_.free_line(p, p, radius_); }
  // p itself if the planning disc fits there; else the nearest point within escape_max where it
  // does, reachable from p on a straight line free for the body radius; nullopt if none.
  std::optional<Vec2> escape(Vec2 p) const;

  bool free_line(Vec2 a, Vec2 b) const { return map_.free_line(a, b, radius_); }
  bool free_line(Vec2 a, Vec2 b, std::uint32_t* wall_hint) const { return map_.free_line(a, b, radius_, wall_hint); }
  // The nodes seen from p (from its escape point, with the distance to p added, if p lies in the
  // inflation); empty if none.
  GoalNodes visible_nodes(Vec2 p) const;

  // Dijkstra from every node visible from `start` (cost = straight line to it).
  struct Search {
    Vec2 start;
    std::vector<double> dist;      // per node; infinity when unreachable
    std::vector<int> prev;         // previous node, -1 for a node entered from the start
    std::vector<double> turn;      // sum of turns at inner points before arriving at the node
    std::vector<double> heading;   // heading of the leg arriving at the node
    std::vector<double> first;     // heading of the path's first leg (start -> first node)
    std::optional<Vec2> escaped;   // the free point the start was escaped to (start in the inflation)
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
  PlannerOptions opt_;
  std::vector<Vec2> nodes_;
  std::vector<Vec2> outward_;  // per node: a corner node's direction from its vertex; (0, 0) for roadmap nodes
  double taut_sin_ = 1;
  int dropped_edges_ = 0;
  // Adjacency (CSR) of edges that are free for the robot.
  std::vector<int> adj_start_;
  std::vector<std::pair<int, double>> adj_;

  void add_corner_nodes();
  bool taut(int node, Vec2 p) const;
  // Best goal node: argmin dist[n] + |n - goal|; -1 if none.
  int best_goal_node(const Search& s, const GoalNodes& goal_nodes, double* total) const;
};

}  // namespace actionpool::rtl
