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

Planner::Planner(LineMap map, Roadmap roadmap, double robot_radius, PlannerOptions options)
    : map_(std::move(map)), roadmap_(std::move(roadmap)), radius_(robot_radius), opt_(options) {
  for (const auto& nd : roadmap_.nodes) nodes_.push_back(nd.p), outward_.push_back({0, 0});
  if (opt_.visibility_graph) add_corner_nodes();
  const int n = static_cast<int>(nodes_.size());
  const int nr = static_cast<int>(roadmap_.nodes.size());
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<std::size_t>(n));
  for (auto [a, b] : roadmap_.edges) {
    if (a < 0 || b < 0 || a >= nr || b >= nr || a == b) {
      ++dropped_edges_;
      continue;
    }
    const Vec2 pa = nodes_[a], pb = nodes_[b];
    if (!map_.free_line(pa, pb, radius_)) {  // an edge the robot does not fit along
      ++dropped_edges_;
      continue;
    }
    if (opt_.visibility_graph) continue;  // every free pair is an edge below
    const double d = distance(pa, pb);
    adj[a].push_back({b, d});
    adj[b].push_back({a, d});
  }
  if (opt_.visibility_graph) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (taut(a, nodes_[b]) && taut(b, nodes_[a]) && map_.free_line(nodes_[a], nodes_[b], radius_)) {
          const double d = distance(nodes_[a], nodes_[b]);
          adj[a].push_back({b, d});
          adj[b].push_back({a, d});
        }
  }
  adj_start_.push_back(0);
  for (const auto& l : adj) {
    adj_.insert(adj_.end(), l.begin(), l.end());
    adj_start_.push_back(static_cast<int>(adj_.size()));
  }
}

// Around every convex vertex of the map (a wall's free end, the outside of a corner), nodes on a
// polygon whose edges clear the vertex by the planning radius: the taut shortest path bends only
// there. Nodes where the planning disc does not fit (or, with inside_extent, outside the map's
// bounding box: not around the outside of a building) are dropped.
void Planner::add_corner_nodes() {
  struct Vertex {
    Vec2 p;
    std::vector<double> dirs;  // directions of the walls leaving it
  };
  std::vector<Vertex> verts;
  auto add = [&](Vec2 p, Vec2 other) {
    const double a = heading_of(p, other);
    for (auto& v : verts)
      if (distance(v.p, p) < 1e-6) {
        v.dirs.push_back(a);
        return;
      }
    verts.push_back({p, {a}});
  };
  Vec2 lo{kInf, kInf}, hi{-kInf, -kInf};
  for (const auto& w : map_.walls()) {
    if (distance(w.a, w.b) < 1e-9) continue;
    add(w.a, w.b);
    add(w.b, w.a);
    for (Vec2 p : {w.a, w.b}) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const double step = std::clamp(opt_.corner_step, 0.05, M_PI / 2);
  taut_sin_ = std::sin(step / 2);
  // Nodes keep corner_clearance more than the planning radius where they can (a path that grazes
  // a door jamb at the planning radius sets the avoidance off); else just the planning radius.
  const double R = (radius_ + 0.005) / std::cos(step / 2);
  const double R_wide = (radius_ + std::max(0.0, opt_.corner_clearance)) / std::cos(step / 2);
  for (auto& v : verts) {
    std::sort(v.dirs.begin(), v.dirs.end());
    // The largest free sector between consecutive wall directions (cyclic).
    double gap = 2 * M_PI, from = v.dirs.front();
    for (std::size_t k = 0; k < v.dirs.size() && v.dirs.size() > 1; ++k) {
      const double a = v.dirs[k], b = k + 1 < v.dirs.size() ? v.dirs[k + 1] : v.dirs.front() + 2 * M_PI;
      if (k == 0 || b - a > gap) gap = b - a, from = a;
    }
    if (gap <= M_PI + 1e-6) continue;  // not convex: a path never bends around it
    const double span = gap - M_PI;    // from the normal of one wall to the normal of the other
    const int m = static_cast<int>(std::ceil(span / step - 1e-9));
    for (int i = 0; i <= m; ++i) {
      const double a = from + M_PI / 2 + (m > 0 ? span * i / m : 0.0);
      const Vec2 dir{std::cos(a), std::sin(a)};
      Vec2 q = v.p + dir * R_wide;
      if (!point_free(q)) q = v.p + dir * R;
      const bool outside = q.x < lo.x || q.y < lo.y || q.x > hi.x || q.y > hi.y;
      if ((opt_.inside_extent && outside) || !point_free(q)) continue;
      bool dup = false;
      for (std::size_t k = roadmap_.nodes.size(); k < nodes_.size() && !dup; ++k) dup = distance(nodes_[k], q) < 0.02;
      if (!dup) nodes_.push_back(q), outward_.push_back({std::cos(a), std::sin(a)});
    }
  }
}

// A shortest path that bends at corner node i and goes on to p leaves the corner's polygon
// tangentially: the leg does not point away from the corner by more than half a polygon step.
bool Planner::taut(int i, Vec2 p) const {
  const Vec2 u = outward_[static_cast<std::size_t>(i)];
  if (u.x == 0 && u.y == 0) return true;  // a roadmap node
  const Vec2 d = p - nodes_[static_cast<std::size_t>(i)];
  return d.dot(u) <= d.norm() * (taut_sin_ + 1e-3);
}

std::optional<Vec2> Planner::escape(Vec2 p) const {
  if (point_free(p)) return p;
  const double body = opt_.body_radius > 0 ? std::min(opt_.body_radius, radius_) : radius_;
  if (body >= radius_ || !map_.free_line(p, p, body)) return std::nullopt;  // the robot does not fit here
  for (double d = 0.02; d <= opt_.escape_max + 1e-9; d += 0.02) {
    const int k = std::max(8, static_cast<int>(std::ceil(2 * M_PI * d / 0.02)));
    for (int i = 0; i < k; ++i) {
      const double a = 2 * M_PI * i / k;
      const Vec2 q = p + Vec2{d * std::cos(a), d * std::sin(a)};
      if (point_free(q) && map_.free_line(p, q, body)) return q;
    }
  }
  return std::nullopt;
}

GoalNodes Planner::visible_nodes(Vec2 p) const {
  GoalNodes out;
  Vec2 q = p;
  double extra = 0;
  if (opt_.body_radius > 0 && !point_free(p)) {
    const auto e = escape(p);
    if (!e) return out;
    q = *e;
    extra = distance(p, q);
  }
  // With the visibility graph, only corner nodes a taut path can leave towards q (roadmap nodes in
  // free space are never where a shortest path bends).
  const std::size_t first = opt_.visibility_graph && nodes_.size() > roadmap_.nodes.size() ? roadmap_.nodes.size() : 0;
  for (std::size_t i = first; i < nodes_.size(); ++i) {
    const Vec2 n = nodes_[i];
    if (taut(static_cast<int>(i), q) && map_.free_line(q, n, radius_))
      out.push_back({static_cast<int>(i), distance(q, n) + extra, heading_of(n, q)});
  }
  return out;
}

Planner::Search Planner::search_from(Vec2 start) const {
  const std::size_t n = nodes_.size();
  Search s{start, std::vector<double>(n, kInf), std::vector<int>(n, -1), std::vector<double>(n, 0.0),
           std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), std::nullopt};
  if (opt_.body_radius > 0 && !point_free(start)) s.escaped = escape(start);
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
    const Vec2 pu = nodes_[u];
    for (int k = adj_start_[u]; k < adj_start_[u + 1]; ++k) {
      auto [v, w] = adj_[k];
      if (d + w < s.dist[v]) {
        s.dist[v] = d + w;
        s.prev[v] = u;
        s.heading[v] = heading_of(pu, nodes_[v]);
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
  const Vec2 from = s.escaped.value_or(s.start);
  if (check_direct && map_.free_line(from, goal, radius_)) {  // Algorithm 2, step 1
    c.direct = true;
    c.length = distance(s.start, from) + distance(from, goal);
    c.first_heading = c.last_heading = heading_of(from, goal);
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
  const Vec2 from = s.escaped.value_or(s.start);
  if (distance(s.start, goal) < 1e-9 || map_.free_line(from, goal, radius_)) {
    p.points = {s.start, from, goal};
    p.length = distance(s.start, from) + distance(from, goal);
    p.direct = !s.escaped;
  } else {
    double total = 0;
    const int g = best_goal_node(s, goal_nodes, &total);
    if (g < 0) return std::nullopt;
    std::vector<Vec2> rev{goal};
    if (opt_.body_radius > 0 && !point_free(goal))
      if (auto e = escape(goal)) rev.push_back(*e);
    for (int n = g; n >= 0; n = s.prev[n]) rev.push_back(nodes_[n]);
    rev.push_back(from);
    rev.push_back(s.start);
    p.points.assign(rev.rbegin(), rev.rend());
    p.length = total;
  }
  // A goal placed on a node, or a start that needs no escape, appears twice; drop the duplicate.
  p.points.erase(std::unique(p.points.begin(), p.points.end(),
                             [](Vec2 a, Vec2 b) { return distance(a, b) < 1e-9; }),
                 p.points.end());
  if (p.points.size() == 1) p.points.push_back(goal);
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
