#include "actionpool/rtl/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace actionpool::rtl {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
double heading_of(Vec2 a, Vec2 b) { return std::atan2(b.y - a.y, b.x - a.x); }
}  // namespace

int Roadmap::index_of(int id) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

Planner::Planner(LineMap map, Roadmap roadmap, double robot_radius)
    : map_(std::move(map)), roadmap_(std::move(roadmap)), radius_(robot_radius) {
  const int n = static_cast<int>(roadmap_.nodes.size());
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<std::size_t>(n));
  for (auto [a, b] : roadmap_.edges) {
    if (a < 0 || b < 0 || a >= n || b >= n || a == b) {
      ++dropped_edges_;
      continue;
    }
    const Vec2 pa = roadmap_.nodes[a].p, pb = roadmap_.nodes[b].p;
    if (!map_.free_line(pa, pb, radius_)) {  // an edge the robot does not fit along
      ++dropped_edges_;
      continue;
    }
    const double d = distance(pa, pb);
    adj[a].push_back({b, d});
    adj[b].push_back({a, d});
  }
  adj_start_.push_back(0);
  for (const auto& l : adj) {
    adj_.insert(adj_.end(), l.begin(), l.end());
    adj_start_.push_back(static_cast<int>(adj_.size()));
  }
}

GoalNodes Planner::visible_nodes(Vec2 p) const {
  GoalNodes out;
  for (std::size_t i = 0; i < roadmap_.nodes.size(); ++i) {
    const Vec2 q = roadmap_.nodes[i].p;
    if (map_.free_line(p, q, radius_)) out.push_back({static_cast<int>(i), distance(p, q), heading_of(q, p)});
  }
  return out;
}

Planner::Search Planner::search_from(Vec2 start) const {
  const std::size_t n = roadmap_.nodes.size();
  Search s{start, std::vector<double>(n, kInf), std::vector<int>(n, -1), std::vector<double>(n, 0.0),
           std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const NodeLink& l : visible_nodes(start)) {
    s.dist[l.node] = l.distance;
    s.heading[l.node] = s.first[l.node] = l.heading + (l.heading > 0 ? -M_PI : M_PI);  // start -> node
    open.push({l.distance, l.node});
  }
  std::vector<char> done(n, 0);
  while (!open.empty()) {
    auto [d, u] = open.top();
    open.pop();
    if (done[u]) continue;
    done[u] = 1;
    const Vec2 pu = roadmap_.nodes[u].p;
    for (int k = adj_start_[u]; k < adj_start_[u + 1]; ++k) {
      auto [v, w] = adj_[k];
      if (d + w < s.dist[v]) {
        s.dist[v] = d + w;
        s.prev[v] = u;
        s.heading[v] = heading_of(pu, roadmap_.nodes[v].p);
        s.turn[v] = s.turn[u] + std::abs(wrap_angle(s.heading[v] - s.heading[u]));
        s.first[v] = s.first[u];
        open.push({s.dist[v], v});
      }
    }
  }
  return s;
}

int Planner::best_goal_node(const Search& s, const GoalNodes& goal_nodes, double* total) const {
  int best = -1;
  double best_d = kInf;
  for (const NodeLink& l : goal_nodes) {
    const double d = s.dist[l.node] + l.distance;
    if (d < best_d) {
      best_d = d;
      best = l.node;
    }
  }
  *total = best_d;
  return best;
}

std::optional<PathCost> Planner::cost(const Search& s, Vec2 goal, std::span<const NodeLink> goal_nodes, bool check_direct) const {
  PathCost c;
  if (check_direct && distance(s.start, goal) < 1e-9) {
    c.direct = c.degenerate = true;
    return c;
  }
  if (check_direct && map_.free_line(s.start, goal, radius_)) {  // Algorithm 2, step 1
    c.direct = true;
    c.length = distance(s.start, goal);
    c.first_heading = c.last_heading = heading_of(s.start, goal);
    return c;
  }
  // Best goal node: argmin dist[n] + |n - goal| (the goal's visible nodes are cached by callers).
  const NodeLink* best = nullptr;
  double total = kInf;
  for (const NodeLink& l : goal_nodes) {
    const double d = s.dist[l.node] + l.distance;
    if (d < total) total = d, best = &l;
  }
  if (!best) return std::nullopt;
  const int g = best->node;
  c.length = total;
  const bool at_node = best->distance < 1e-9;
  c.last_heading = at_node ? s.heading[g] : best->heading;
  c.interior_turn = s.turn[g] + (at_node ? 0.0 : std::abs(wrap_angle(c.last_heading - s.heading[g])));
  c.first_heading = s.first[g];
  return c;
}

std::optional<Path> Planner::path(const Search& s, Vec2 goal, const GoalNodes& goal_nodes) const {
  Path p;
  if (distance(s.start, goal) < 1e-9 || map_.free_line(s.start, goal, radius_)) {
    p.points = {s.start, goal};
    p.length = distance(s.start, goal);
    p.direct = true;
    return p;
  }
  double total = 0;
  const int g = best_goal_node(s, goal_nodes, &total);
  if (g < 0) return std::nullopt;
  std::vector<Vec2> rev{goal};
  for (int n = g; n >= 0; n = s.prev[n]) rev.push_back(roadmap_.nodes[n].p);
  rev.push_back(s.start);
  p.points.assign(rev.rbegin(), rev.rend());
  // A goal placed on a node appears twice; drop the duplicate.
  p.points.erase(std::unique(p.points.begin(), p.points.end(),
                             [](Vec2 a, Vec2 b) { return distance(a, b) < 1e-9; }),
                 p.points.end());
  p.length = total;
  return p;
}

std::optional<Path> Planner::plan(Vec2 start, Vec2 goal) const {
  if (map_.free_line(start, goal, radius_) || distance(start, goal) < 1e-9) {
    Path p;
    p.points = {start, goal};
    p.length = distance(start, goal);
    p.direct = true;
    return p;
  }
  return path(search_from(start), goal, visible_nodes(goal));
}

}  // namespace actionpool::rtl
