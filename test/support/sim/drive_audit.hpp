#pragma once
// The driving audit of issue 11, shared by the seeded test (test/unit/sim/test_drive_audit.cpp) and
// the benchmark (test/bench/hal/bench_hal_drive.cpp): a simulated robot drives N random
// start/target pairs in a shipped world, with or without its scripted humans, and we record per
// drive the base's estimate (t_r, v_r) made just before, the simulated time, whether the robot
// touched a person, whether the reservation failed (and why), and the planned path's length
// against a near-optimal reference: a visibility graph over the inflated wall map, built here
// independently of the planner (finer corner polygons, its own Dijkstra).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/sim/sim_robot.hpp"

namespace drive_audit {

using namespace actionpool;
using rtl::Vec2;

// Near-optimal reference: nodes on a 16-gon around every convex vertex of the obstacle lines, at
// the planner's radius; every pair of mutually visible nodes is an edge. Start and goal connect to
// the nodes they see for the robot's own (smaller) radius, so the reference is never pessimistic.
class Reference {
 public:
  Reference(const std::vector<rtl::Segment>& segs, double plan_radius, double body_radius)
      : map_(segs, plan_radius + 0.1), r_(plan_radius), body_(body_radius) {
    std::vector<Vec2> verts;
    for (const auto& s : segs)
      for (Vec2 p : {s.a, s.b}) {
        bool dup = false;
        for (Vec2 q : verts) dup = dup || rtl::distance(p, q) < 1e-6;
        if (!dup) verts.push_back(p);
      }
    Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};  // nodes within the map's extent only (not around the outside)
    for (Vec2 v : verts) lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)}, hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    const int k = 16;
    const double R = (r_ + 0.003) / std::cos(M_PI / k);
    for (Vec2 v : verts)
      for (int i = 0; i < k; ++i) {
        const double a = 2 * M_PI * i / k;
        const Vec2 p = v + Vec2{R * std::cos(a), R * std::sin(a)};
        if (p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y && map_.free_line(p, p, r_)) nodes_.push_back(p);
      }
    const std::size_t n = nodes_.size();
    adj_.assign(n, {});
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (map_.free_line(nodes_[i], nodes_[j], r_)) {
          const double d = rtl::distance(nodes_[i], nodes_[j]);
          adj_[i].push_back({static_cast<int>(j), d});
          adj_[j].push_back({static_cast<int>(i), d});
        }
  }

  std::size_t nodes() const { return nodes_.size(); }

  // Shortest length from a to b; nullopt if none.
  std::optional<double> length(Vec2 a, Vec2 b) const {
    if (map_.free_line(a, b, body_)) return rtl::distance(a, b);
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> dist(nodes_.size(), inf);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (map_.free_line(a, nodes_[i], body_)) {
        dist[i] = rtl::distance(a, nodes_[i]);
        open.push({dist[i], static_cast<int>(i)});
      }
    std::vector<double> to_goal(nodes_.size(), inf);
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (map_.free_line(nodes_[i], b, body_)) to_goal[i] = rtl::distance(nodes_[i], b);
    double best = inf;
    while (!open.empty()) {
      auto [d, u] = open.top();
      open.pop();
      if (d > dist[static_cast<std::size_t>(u)] || d >= best) continue;
      best = std::min(best, d + to_goal[static_cast<std::size_t>(u)]);
      for (auto [v, w] : adj_[static_cast<std::size_t>(u)])
        if (d + w < dist[static_cast<std::size_t>(v)]) {
          dist[static_cast<std::size_t>(v)] = d + w;
          open.push({d + w, v});
        }
    }
    if (best == inf) return std::nullopt;
    return best;
  }

 private:
  rtl::LineMap map_;
  double r_, body_;
  std::vector<Vec2> nodes_;
  std::vector<std::vector<std::pair<int, double>>> adj_;
};

struct Config {
  std::string world = "office.xml";
  sim::PlatformKind kind = sim::PlatformKind::Differential;
  int drives = 50;
  std::uint64_t seed = 1;
  bool people = true;
  double limit = 900;  // [s] of simulated time per drive before the audit gives up on it
  int trace = -1;      // print the state of this drive (index) every 0.5 s to stderr
};

struct Drive {
  Vec2 start, goal;
  double start_theta = 0;
  double estimate = 0, variance = 0;
  bool reachable = true;
  double actual = 0;
  bool ok = false, reported = false;
  std::string error;
  bool contact = false;           // touched a person's leg
  double min_human = 1e9;         // closest approach to a leg surface [m]
  double path_length = 0, ref_length = 0;
  int panics = 0;
};

struct Summary {
  int n = 0, contacts = 0, timeouts = 0, unreachable = 0;
  double err_p50 = 0, within_2sd = 0, path_ratio_p50 = 0, path_ratio_p90 = 0, path_ratio_max = 0;
  double min_human = 1e9, bias_p50 = 0;
};

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

inline Summary summarise(const std::vector<Drive>& drives) {
  Summary s;
  std::vector<double> err, bias, ratio;
  int within = 0, timed = 0;
  for (const auto& d : drives) {
    ++s.n;
    s.contacts += d.contact;
    s.min_human = std::min(s.min_human, d.min_human);
    if (!d.reachable) ++s.unreachable;
    if (!d.ok) {
      ++s.timeouts;
      continue;
    }
    if (d.ref_length > 0) ratio.push_back(d.path_length / d.ref_length);
    if (d.actual <= 0) continue;
    ++timed;
    err.push_back(std::abs(d.estimate - d.actual) / d.actual);
    bias.push_back((d.estimate - d.actual) / d.actual);
    within += std::abs(d.estimate - d.actual) <= 2 * std::sqrt(d.variance);
  }
  s.err_p50 = quantile(err, 0.5);
  s.bias_p50 = quantile(bias, 0.5);
  s.within_2sd = timed ? static_cast<double>(within) / timed : 0;
  s.path_ratio_p50 = quantile(ratio, 0.5);
  s.path_ratio_p90 = quantile(ratio, 0.9);
  s.path_ratio_max = ratio.empty() ? 0 : *std::max_element(ratio.begin(), ratio.end());
  return s;
}

inline bool inside_furniture(const sim::World& w, Vec2 p) {
  for (const auto& o : w.objects) {
    if (!o.obstacle) continue;
    const auto f = sim::footprint(o);
    bool in = true;
    for (std::size_t k = 0; k < f.size(); ++k) in = in && (f[(k + 1) % f.size()] - f[k]).cross(p - f[k]) >= 0;
    if (in) return true;
  }
  return false;
}

inline sim::SimRobotParams robot_params(sim::PlatformKind kind, std::uint64_t seed) {
  sim::SimRobotParams p;
  p.sim.platform = kind == sim::PlatformKind::Omni ? sim::PlatformParams::mary() : sim::PlatformParams::rolloottori();
  p.sim.seed = seed;
  p.sim.laser.mount = {kind == sim::PlatformKind::Omni ? 0.3 : 0.15, 0, 0};
  p.speech_to_stderr = false;
  if (kind == sim::PlatformKind::Omni) {  // tasks/robots/mary.xml
    p.base.nominal_speed = 0.4;
    p.base.turn_rate = 0.7;
  }
  return p;
}

// Run the audit: `cfg.drives` drives with an estimate each. `on_drive` (optional) sees each record.
template <class OnDrive>
std::vector<Drive> run(sim::World world, const Config& cfg, OnDrive&& on_drive) {
  if (!cfg.people) world.humans.clear();
  const auto segs = world.obstacle_segments();
  auto params = robot_params(cfg.kind, cfg.seed);
  const double body = params.sim.platform.radius;
  const double plan_r = body + params.planning_margin;
  const Reference ref(segs, plan_r, body);
  const rtl::LineMap fit(segs, body + 0.1);
  Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
  for (const auto& s : segs)
    for (Vec2 p : {s.a, s.b}) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  std::mt19937_64 rng(cfg.seed * 7919 + 17);
  std::uniform_real_distribution<double> ux(lo.x, hi.x), uy(lo.y, hi.y), ut(-M_PI, M_PI);
  hal::VirtualLoop loop;
  params.sim.start = {0, 0, 0};
  sim::SimRobot robot(world, params, loop);
  auto& simu = robot.simulator();
  auto near_human = [&](Vec2 p, double d) {
    for (const auto& h : simu.humans())
      if (h.present && (rtl::distance(p, h.legs[0]) < d || rtl::distance(p, h.legs[1]) < d)) return true;
    return false;
  };
  auto sample = [&](Vec2* out) {
    for (int k = 0; k < 100000; ++k) {
      const Vec2 p{ux(rng), uy(rng)};
      // The robot fits (its own radius plus 2 cm), inside the building, not in furniture.
      if (!fit.free_line(p, p, body + 0.02) || inside_furniture(world, p)) continue;
      if (!world.places.empty() && !ref.length(p, Vec2{world.places[0].x, world.places[0].y}).has_value())
        continue;  // outside the building (not connected to it)
      *out = p;
      return true;
    }
    return false;
  };
  Drive* current = nullptr;
  double next_trace = 0;
  std::size_t out_count = 0;
  simu.on_step([&] {
    if (!current) return;
    const auto tp = simu.true_pose();
    if (cfg.trace == static_cast<int>(out_count) && simu.time() >= next_trace) {
      next_trace = simu.time() + 0.5;
      const auto dr = robot.base().drive();
      std::fprintf(stderr, "t=%.1f pose=(%.2f,%.2f,%.2f) v=(%.2f,%.2f,%.2f) mode=%s zone=%s stress=%.1f wp=%zu/%zu",
                   simu.time(), tp.x, tp.y, tp.theta, simu.true_velocity().x, simu.true_velocity().y,
                   simu.true_velocity().theta, std::string(rtl::to_string(dr.mode)).c_str(),
                   std::string(rtl::to_string(dr.zone)).c_str(), dr.stress, dr.waypoint, dr.path.points.size());
      for (const auto& h : simu.humans())
        if (h.present) std::fprintf(stderr, " H(%.2f,%.2f v%.1f)", h.body.x, h.body.y, h.speed);
      if (const auto* av = robot.base().avoidance())
        for (const auto& t : av->people()) std::fprintf(stderr, " T(%.2f,%.2f %.2f,%.2f)", t.x, t.y, t.vx, t.vy);
      std::fprintf(stderr, "\n");
    }
    for (const auto& h : simu.humans()) {
      if (!h.present) continue;
      for (const auto& l : h.legs) {
        const double c = rtl::distance({tp.x, tp.y}, l) - h.leg_radius - body;
        current->min_human = std::min(current->min_human, c);
        if (c < 0.002) current->contact = true;
      }
    }
  });
  std::vector<Drive> out;
  while (static_cast<int>(out.size()) < cfg.drives) {
    Drive d;
    if (!sample(&d.start) || !sample(&d.goal)) break;
    if (rtl::distance(d.start, d.goal) < 0.5) continue;
    auto rl = ref.length(d.start, d.goal);
    if (!rl) continue;
    // Not onto a person: a start or target within a body and 0.9 m of someone standing or walking
    // there now is not a reachable target while they are there.
    if (near_human(d.start, body + 0.6) || near_human(d.goal, body + 0.9)) continue;
    d.ref_length = *rl;
    d.start_theta = ut(rng);
    simu.set_pose({d.start.x, d.start.y, d.start_theta});
    loop.run_for(0.3);  // a fresh scan and localisation at the new pose
    hal::Target t;
    t.location = {d.goal.x, d.goal.y};
    t.sigma = {0.15, 0.15};
    const auto e = robot.base().estimate(robot.base().state(), t);
    d.estimate = e.time;
    d.variance = e.variance;
    d.reachable = e.reachable;
    const auto s = robot.base().state();
    if (auto p = robot.base().planner().plan({s.pose[0], s.pose[1]}, d.goal)) d.path_length = p->length;
    current = &d;
    const double t0 = loop.now();
    auto res = robot.base().reserve(t, [&](proto::Status st) {
      d.reported = true;
      d.ok = st.ok();
      if (!st.ok()) d.error = st.error().message;
      d.actual = loop.now() - t0;
    });
    loop.run_until_true([&] { return d.reported; }, t0 + cfg.limit);
    if (!d.reported) {
      res->cancel();
      d.error = "audit: no report within the limit";
      d.actual = loop.now() - t0;
    }
    if (const auto* av = robot.base().avoidance()) d.panics = av->panics();
    current = nullptr;
    res.reset();
    on_drive(d);
    out.push_back(d);
    out_count = out.size();
  }
  return out;
}

inline std::vector<Drive> run(sim::World world, const Config& cfg) {
  return run(std::move(world), cfg, [](const Drive&) {});
}

}  // namespace drive_audit
