// The laser human detector driven by the simulator's sensors (hal/sim: SimRobot, Hokuyo-like
// ray casting, scripted humans with two swinging legs), switched on by attention control and
// scored against the simulator's ground truth.
#include <doctest/doctest.h>

#include <algorithm>

#include <cmath>
#include <numbers>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/perception/attention_controller.hpp"
#include "actionpool/perception/human_detector.hpp"
#include "actionpool/perception/recording_sink.hpp"
#include "actionpool/sim/sim_robot.hpp"
#include "tracking_metrics.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {

sim::World room_world(bool with_humans) {
  sim::World w;
  w.name = "perception test room";
  const double W = 8, H = 6;
  w.walls = {{{0, 0}, {W, 0}}, {{W, 0}, {W, H}}, {{W, H}, {0, H}}, {{0, H}, {0, 0}}};
  long id = 10;
  auto add_box = [&](std::string name, double x, double y, double side) {
    sim::WorldObject o;
    o.id = id++;
    o.name = std::move(name);
    o.cls = "furniture";
    o.x = x;
    o.y = y;
    o.width = o.depth = side;
    o.height = 0.8;
    o.obstacle = true;
    w.objects.push_back(o);
  };
  add_box("pillar_a", 3.5, 0.9, 0.3);
  add_box("pillar_b", 5.5, 5.0, 0.3);
  // A chair: four 3 cm legs in a 40 cm square; a table with 6 cm legs (leg-sized, static).
  for (double dx : {-0.2, 0.2})
    for (double dy : {-0.2, 0.2}) add_box("chair_leg", 2.5 + dx, 4.8 + dy, 0.03);
  for (double dx : {-0.35, 0.35})
    for (double dy : {-0.25, 0.25}) add_box("table_leg", 6.3 + dx, 1.2 + dy, 0.06);
  if (with_humans) {
    sim::HumanScript a;
    a.id = 100;
    a.name = "walker_loop";
    a.loop = true;
    a.waypoints = {{{2.0, 1.8}, 1.0, 0}, {{5.5, 1.8}, 1.0, 0}, {{5.5, 4.2}, 1.0, 0}, {{2.0, 4.2}, 1.0, 0}};
    sim::HumanScript b;
    b.id = 101;
    b.name = "walker_pausing";
    b.loop = true;
    b.start_time = 3.0;
    b.waypoints = {{{4.5, 5.2}, 0.8, 2.0}, {{3.0, 0.8}, 0.8, 2.0}};
    sim::HumanScript c;
    c.id = 102;
    c.name = "walker_passing";
    c.start_time = 12.0;
    c.stay = false;
    c.waypoints = {{{6.8, 5.5}, 1.3, 0}, {{1.5, 2.8}, 1.3, 0}};
    w.humans = {a, b, c};
  }
  return w;
}

bool segment_hits_box(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const sim::WorldObject& o) {
  const auto fp = sim::footprint(o);
  for (std::size_t i = 0; i < fp.size(); ++i) {
    const Eigen::Vector2d a(fp[i].x, fp[i].y), b(fp[(i + 1) % fp.size()].x, fp[(i + 1) % fp.size()].y);
    const Eigen::Vector2d r = q - p, s = b - a;
    const double den = r.x() * s.y() - r.y() * s.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d ap = a - p;
    const double t = (ap.x() * s.y() - ap.y() * s.x()) / den, u = (ap.x() * r.y() - ap.y() * r.x()) / den;
    if (t > 0 && t < 1 && u >= 0 && u <= 1) return true;
  }
  return false;
}

// The robot's map of static obstacles (issue 14, point 8): inside a furniture footprint or within
// `margin` of its outline.
bool on_furniture(const sim::World& w, const Eigen::Vector2d& p, double margin) {
  for (const auto& obj : w.objects) {
    if (!obj.obstacle) continue;
    const auto fp = sim::footprint(obj);
    bool inside = false;
    double nearest = 1e9;
    for (std::size_t i = 0, j = fp.size() - 1; i < fp.size(); j = i++) {
      const Eigen::Vector2d a(fp[i].x, fp[i].y), b(fp[j].x, fp[j].y);
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        inside = !inside;
      const Eigen::Vector2d ab = b - a;
      const double u = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
      nearest = std::min(nearest, (a + u * ab - p).norm());
    }
    if (inside || nearest <= margin) return true;
  }
  return false;
}

// A human is scored when the scanner plainly sees both legs: within range, in the field of view,
// the line of sight to each leg free of furniture and of the other humans' legs.
bool plainly_visible(const sim::Simulator& s, const sim::HumanState& h) {
  const auto scan = s.last_scan();
  const auto pose = scan.robot_pose;
  const Eigen::Vector2d o(pose.x, pose.y);
  for (const auto& leg : h.legs) {
    const Eigen::Vector2d p(leg.x, leg.y);
    if ((p - o).norm() > s.params().laser.range_max - 0.6) return false;
    const double bearing = std::remainder(std::atan2(p.y() - o.y(), p.x() - o.x()) - pose.theta, 2 * std::numbers::pi);
    if (std::abs(bearing) > s.params().laser.fov / 2 - 0.05) return false;
    for (const auto& obj : s.world().objects)
      if (obj.obstacle && segment_hits_box(o, p, obj)) return false;
    for (const auto& other : s.humans()) {
      if (other.id == h.id || !other.present) continue;
      for (const auto& ol : other.legs) {
        const Eigen::Vector2d c(ol.x, ol.y);
        const Eigen::Vector2d d = (p - o).normalized();
        const double along = (c - o).dot(d);
        if (along > 0 && along < (p - o).norm() && ((c - o) - along * d).norm() < other.leg_radius + 0.02) return false;
      }
    }
  }
  return true;
}

struct SimRun {
  synth::TrackingScore score;
  std::size_t observations = 0;
  double scans = 0;
};

SimRun run(bool humans, double duration, double omega, std::uint64_t seed) {
  hal::VirtualLoop loop;
  sim::SimRobotParams params;
  params.speech_to_stderr = false;
  params.sim.seed = seed;
  params.sim.start = {0.7, 3.0, 0.0};
  sim::SimRobot robot(room_world(humans), params, loop);
  RecordingSink sink;
  LaserHumanDetector detector(*robot.laser(), sink);
  detector.set_known_static([world = room_world(humans)](const Eigen::Vector2d& p) { return on_furniture(world, p, 0.08); });
  AttentionController attention(loop);
  REQUIRE(attention.add(detector).ok());
  REQUIRE(attention.demand("laser_human_detector", "EL human_entered").ok());
  auto& sim = robot.simulator();
  sim.command_velocity(0, 0, omega);  // a slowly turning robot sees the room from all sides
  synth::TrackingScorer scorer;
  double last_scan = -1;
  SimRun r;
  while (loop.now() < duration) {
    loop.run_for(0.1);
    if (omega != 0) sim.command_velocity(0, 0, omega * (std::fmod(loop.now(), 40) < 20 ? 1 : -1));
    if (sim.last_scan().stamp == last_scan) continue;
    last_scan = sim.last_scan().stamp;
    std::vector<std::pair<int, Eigen::Vector2d>> truths;
    std::vector<Eigen::Vector2d> all;
    for (const auto& h : sim.humans()) {
      if (!h.present) continue;
      all.emplace_back(h.body.x, h.body.y);
      if (loop.now() > 2.0 && plainly_visible(sim, h)) truths.emplace_back(static_cast<int>(h.id), all.back());
    }
    scorer.frame(truths, detector.core().tracker().tracks(), all);
  }
  r.score = scorer.score();
  r.observations = sink.observations().size();
  r.scans = static_cast<double>(detector.scans());
  return r;
}

}  // namespace

TEST_CASE("simulated humans are tracked with a bounded error and few identity switches") {
  const auto r = run(true, 60.0, 0.0, 1);
  const auto& s = r.score;
  MESSAGE("sim humans (3 scripted, 60 s, robot still): mean_error_m=" << s.mean_error() << " max_error_m=" << s.max_error
                                                                      << " recall=" << s.recall() << " id_switches="
                                                                      << s.id_switches << " false_positives_per_scan="
                                                                      << s.fp_per_frame() << " scored=" << s.truth_instances
                                                                      << " scans=" << r.scans);
  CHECK(r.scans > 550);
  CHECK(s.truth_instances > 500);
  CHECK(s.mean_error() < 0.15);
  CHECK(s.recall() > 0.85);
  CHECK(s.id_switches <= 4);
  CHECK(s.fp_per_frame() < 0.02);
  CHECK(r.observations > 0);
}

// Turning, the scanner's 240 degrees sweep past the walkers: a human out of view for longer than
// max_coast comes back as a new track, which the score counts as an identity switch.
TEST_CASE("the same from a turning robot (humans leave and re-enter the field of view)") {
  const auto r = run(true, 60.0, 0.25, 2);
  const auto& s = r.score;
  MESSAGE("sim humans (turning robot): mean_error_m=" << s.mean_error() << " recall=" << s.recall() << " id_switches="
                                                      << s.id_switches << " false_positives_per_scan=" << s.fp_per_frame() << " stale_tracks_per_scan=" << s.stale_per_frame());
  CHECK(s.mean_error() < 0.2);
  CHECK(s.recall() > 0.75);
  CHECK(s.id_switches <= 10);
  CHECK(s.fp_per_frame() < 0.02);
}

TEST_CASE("pillars, chair legs and a table with leg-sized legs give no human in the simulator") {
  const auto r = run(false, 120.0, 0.25, 3);
  MESSAGE("sim clutter only (120 s, turning robot): false_positives_per_scan=" << r.score.fp_per_frame()
                                                                               << " scans=" << r.scans
                                                                               << " human_observations=" << r.observations);
  CHECK(r.scans > 1100);
  CHECK(r.score.fp_per_frame() <= 0.01);
}
