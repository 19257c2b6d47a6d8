// Thesis Algorithm 3 end to end on synthetic scans: walking humans are tracked with a bounded
// position error and few identity switches; pillars, chairs and static table legs are not humans.
#include <doctest/doctest.h>

#include <cstdio>
#include <random>

#include "actionpool/perception/human_detector.hpp"
#include "actionpool/perception/recording_sink.hpp"
#include "synthetic_world.hpp"
#include "tracking_metrics.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {

// Truths are scored only once the human is plainly in view: within range, not hidden behind
// another walker (checked by ray casting the leg centre), and after a 2 s warm-up for the
// confirmation to build up.
bool in_view(const synth::Scene& scene, const hal::Pose2& robot, const Eigen::Vector2d& p, double range_max) {
  const Eigen::Vector2d o(robot.x, robot.y);
  const Eigen::Vector2d d = (p - o).normalized();
  const double r = (p - o).norm();
  if (r > range_max - 0.5) return false;
  double bearing = std::remainder(std::atan2(d.y(), d.x()) - robot.theta, 2 * std::numbers::pi);
  if (std::abs(bearing) > 2.0) return false;
  for (const auto& c : scene.circles) {
    const double t = synth::ray_circle(o, d, c);
    if (t < r - 0.3) return false;
  }
  return true;
}

struct Run {
  synth::TrackingScore score;
  std::size_t observations = 0;
};

Run run_scenario(const std::vector<synth::Walker>& walkers, const synth::Scene& clutter, double duration,
                 const std::function<hal::Pose2(double)>& robot_at, unsigned seed) {
  std::mt19937 rng(seed);
  HumanDetectorCore det;
  // The furniture is on the robot's map (issue 14, point 8): a leg candidate on it is not a leg.
  det.set_known_static([&clutter](const Eigen::Vector2d& p) {
    for (const auto& c : clutter.circles)
      if ((p - c.c).norm() <= c.r + 0.08) return true;
    return false;
  });
  synth::TrackingScorer scorer;
  Run run;
  for (int k = 0; k * 0.1 <= duration; ++k) {
    const double t = k * 0.1;
    synth::Scene scene = clutter;
    for (const auto& w : walkers)
      for (const auto& leg : w.legs(t)) scene.circles.push_back(leg);
    const hal::Pose2 robot = robot_at(t);
    det.process(synth::cast(scene, robot, t, rng));
    std::vector<std::pair<int, Eigen::Vector2d>> truths;
    std::vector<Eigen::Vector2d> all;
    for (const auto& w : walkers) all.push_back(w.centre(t));
    if (t >= 2.0)
      for (std::size_t i = 0; i < walkers.size(); ++i) {
        synth::Scene others = clutter;
        for (std::size_t j = 0; j < walkers.size(); ++j)
          if (j != i)
            for (const auto& leg : walkers[j].legs(t)) others.circles.push_back(leg);
        if (in_view(others, robot, walkers[i].centre(t), 5.6)) truths.emplace_back(static_cast<int>(i), walkers[i].centre(t));
      }
    scorer.frame(truths, det.tracker().tracks(), all);
  }
  run.score = scorer.score();
  return run;
}

}  // namespace

TEST_CASE("two walking humans crossing among furniture are tracked") {
  synth::Scene clutter;
  clutter.walls = synth::room(8, 6);
  clutter.circles = {{{4.0, 0.9}, 0.15}};                                      // pillar
  for (const auto& c : synth::chair({3.0, 5.0})) clutter.circles.push_back(c);  // chair
  std::vector<synth::Walker> walkers{{{2.5, 1.5}, {6.0, 4.5}, 1.0, 0.0}, {{6.0, 1.2}, {2.2, 4.3}, 0.8, 0.0}};
  const auto run = run_scenario(walkers, clutter, 40.0, [](double) { return hal::Pose2{0.8, 3.0, 0.0}; }, 1);
  const auto& s = run.score;
  MESSAGE("synthetic crossing: mean_error_m=" << s.mean_error() << " max_error_m=" << s.max_error
                                             << " recall=" << s.recall() << " id_switches=" << s.id_switches
                                             << " false_positives_per_frame=" << s.fp_per_frame() << " stale_per_frame=" << s.stale_per_frame()
                                             << " frames=" << s.frames);
  CHECK(s.mean_error() < 0.12);
  CHECK(s.recall() > 0.9);
  CHECK(s.id_switches <= 2);
  CHECK(s.fp_per_frame() < 0.02);
}

TEST_CASE("pillars, chairs and static leg-sized table legs give no human") {
  synth::Scene clutter;
  clutter.walls = synth::room(8, 6);
  for (double x : {2.5, 4.5, 6.5}) clutter.circles.push_back({{x, 1.2}, 0.15});
  for (const auto& c : synth::chair({3.0, 4.5})) clutter.circles.push_back(c);
  for (const auto& c : synth::chair({5.0, 4.5})) clutter.circles.push_back(c);
  // A table whose legs are as thick as human legs: only the lack of motion gives it away.
  for (const auto& c : synth::chair({4.5, 3.0}, 0.4, 0.04)) clutter.circles.push_back(c);
  // The robot drives to and fro so the clutter is seen from changing places.
  auto robot_at = [](double t) { return hal::Pose2{1.0 + 0.8 * (1 - std::cos(0.2 * t)), 3.0, 0.1 * std::sin(0.3 * t)}; };
  const auto run = run_scenario({}, clutter, 60.0, robot_at, 2);
  MESSAGE("synthetic clutter: false_positives_per_frame=" << run.score.fp_per_frame() << " frames=" << run.score.frames);
  CHECK(run.score.fp_per_frame() <= 0.01);
}

TEST_CASE("the detector agent writes confirmed humans with covariance, velocity and existence") {
  struct ScriptedLaser final : hal::Laser {
    hal::LaserScan next;
    hal::LaserScan scan() const override { return next; }
  } laser;
  RecordingSink sink;
  LaserHumanDetector agent(laser, sink);
  REQUIRE(agent.start(0).ok());
  std::mt19937 rng(4);
  synth::Scene room;
  room.walls = synth::room(8, 6);
  synth::Walker w{{2.0, 0.5}, {2.0, 5.5}, 1.0, 0.0};
  for (int k = 0; k < 50; ++k) {
    const double t = k * 0.1;
    synth::Scene scene = room;
    for (const auto& leg : w.legs(t)) scene.circles.push_back(leg);
    laser.next = synth::cast(scene, {0.5, 3.0, 0.0}, t, rng);
    CHECK(agent.step(t).ok());
    CHECK(agent.step(t).ok());  // same scan again: nothing new is written
  }
  CHECK(agent.scans() == 50);
  REQUIRE_FALSE(sink.observations().empty());
  const auto& last = sink.observations().back();
  CHECK(last.cls == "human");
  CHECK(last.track_key.rfind("laser_humans/", 0) == 0);
  CHECK(last.evidence == Evidence::Detected);
  CHECK(last.existence >= 0.8);
  CHECK(last.var(0) > 0);
  CHECK(last.var(1) > 0);
  CHECK(last.has_velocity);
  CHECK(Eigen::Vector2d(last.x, last.y).isApprox(w.centre(4.9), 0.1));
  CHECK(last.vy > 0.5);  // walking towards +y at 1 m/s
  // Every scan with a confirmed human was flushed once.
  CHECK(sink.flushes() == 50);

  SUBCASE("a bad scan is an error, not a crash") {
    laser.next.stamp = 99;
    laser.next.angle_increment = 0;
    const auto e = agent.step(99);
    REQUIRE(!e.ok());
    CHECK(e.error().message.find("angle_increment") != std::string::npos);
  }
}
