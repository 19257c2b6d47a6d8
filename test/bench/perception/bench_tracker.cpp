// The laser human tracker while the robot drives through a furnished room (issue 14, points 8-10):
// tables on 7 cm legs, chairs on 4 cm legs, a lamp with two feet, pillars; the furniture is on the
// robot's map (known_static). The robot drives a loop at about 0.5 m/s. Scenarios: nobody there (empty),
// one walker, one human standing, two people walking side by side 0.5 m apart. 3 seeds x 300 s.
// Prints per scenario
//   tracker scenario=<s> recall=<r> precision=<p> phantoms_per_min=<f>
// recall: truth instances (human in view within range) matched by a confirmed track; precision:
// matched / (matched + confirmed detected tracks near no human); phantoms: distinct confirmed
// tracks that were ever near no human, per minute. side_by_side adds two_tracks=<share of scans
// with both people in view that have two confirmed tracks>; standing adds confirm_s=<mean time
// from first in view to confirmed>.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "actionpool/perception/human_detector.hpp"
#include "synthetic_world.hpp"
#include "tracking_metrics.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {

synth::Scene furnished_room() {
  synth::Scene s;
  s.walls = synth::room(10, 8);
  auto table = [&](Eigen::Vector2d c, double w, double d) {
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0}) s.circles.push_back({c + Eigen::Vector2d(sx * w / 2, sy * d / 2), 0.035});
  };
  table({3.0, 2.0}, 1.2, 0.7);
  table({7.0, 6.0}, 1.2, 0.7);
  table({7.5, 2.0}, 0.6, 0.6);
  for (Eigen::Vector2d c : {Eigen::Vector2d(3.0, 1.3), Eigen::Vector2d(2.2, 2.0), Eigen::Vector2d(6.0, 6.0),
                            Eigen::Vector2d(8.0, 6.8), Eigen::Vector2d(7.5, 1.2)})
    for (const auto& leg : synth::chair(c, 0.4, 0.02)) s.circles.push_back(leg);
  s.circles.push_back({{1.0, 7.0}, 0.05});  // a lamp with two feet 0.3 m apart
  s.circles.push_back({{1.3, 7.0}, 0.05});
  s.circles.push_back({{8.8, 4.0}, 0.15});  // pillar
  return s;
}

hal::Pose2 robot_at(double t) {  // a loop through the room at about 0.5 m/s
  const double w = 0.5 / 2.35;   // an ellipse with semi-axes 3.0 and 1.6 m
  const double a = w * t;
  const double vx = -3.0 * std::sin(a), vy = 1.6 * std::cos(a);
  return {5.0 + 3.0 * std::cos(a), 4.0 + 1.6 * std::sin(a), std::atan2(vy, vx)};
}

bool in_view(const synth::Scene& scene, const hal::Pose2& robot, const Eigen::Vector2d& p, double range) {
  const Eigen::Vector2d o(robot.x, robot.y);
  const Eigen::Vector2d d = (p - o).normalized();
  const double r = (p - o).norm();
  if (r > range) return false;
  const double bearing = std::remainder(std::atan2(d.y(), d.x()) - robot.theta, 2 * std::numbers::pi);
  if (std::abs(bearing) > 2.0) return false;
  for (const auto& c : scene.circles)
    if (synth::ray_circle(o, d, c) < r - 0.3) return false;
  return true;
}

struct Result {
  synth::TrackingScore score;
  std::set<int> phantom_ids;
  double minutes = 0;
  int both_in_view = 0, two_tracks = 0;
  std::vector<double> confirm_s;
};

HumanDetectorParams g_params;

void run(const std::vector<synth::Walker>& walkers, unsigned seed, double duration, Result& out) {
  const synth::Scene room = furnished_room();
  std::mt19937 rng(seed);
  HumanDetectorCore det(g_params);
  det.set_known_static([&room](const Eigen::Vector2d& p) {
    for (const auto& c : room.circles)
      if ((p - c.c).norm() <= c.r + 0.08) return true;
    return false;
  });
  synth::TrackingScorer scorer;
  std::map<std::size_t, double> first_seen;
  std::set<std::size_t> confirmed_once;
  for (int k = 0; k * 0.1 <= duration; ++k) {
    const double t = k * 0.1;
    synth::Scene scene = room;
    for (const auto& w : walkers)
      for (const auto& leg : w.legs(t)) scene.circles.push_back(leg);
    const hal::Pose2 robot = robot_at(t);
    det.process(synth::cast(scene, robot, t, rng));
    std::vector<std::pair<int, Eigen::Vector2d>> truths;
    std::vector<Eigen::Vector2d> all;
    for (const auto& w : walkers) all.push_back(w.centre(t));
    for (std::size_t i = 0; i < walkers.size(); ++i) {
      synth::Scene others = room;
      for (std::size_t j = 0; j < walkers.size(); ++j)
        if (j != i)
          for (const auto& leg : walkers[j].legs(t)) others.circles.push_back(leg);
      if (in_view(others, robot, walkers[i].centre(t), 3.0)) {
        truths.emplace_back(static_cast<int>(i), walkers[i].centre(t));
        first_seen.try_emplace(i, t);
      }
    }
    // Distinct phantoms: confirmed, detected this scan, and near no human.
    for (const auto& tr : det.tracker().tracks()) {
      if (!tr.confirmed || !tr.updated_now) continue;
      bool near_human = false;
      for (const auto& p : all) near_human = near_human || (p - tr.filter.position()).norm() < 0.5;
      if (!near_human) out.phantom_ids.insert(static_cast<int>(seed) * 100000 + tr.id);
    }
    int conf_near = 0;
    for (const auto& tr : det.tracker().tracks())
      if (tr.confirmed)
        for (std::size_t i = 0; i < walkers.size(); ++i)
          if ((all[i] - tr.filter.position()).norm() < 0.5) {
            ++conf_near;
            if (first_seen.count(i) && confirmed_once.insert(i).second) out.confirm_s.push_back(t - first_seen[i]);
            break;
          }
    if (walkers.size() == 2 && truths.size() == 2) {
      ++out.both_in_view;
      out.two_tracks += conf_near >= 2 ? 1 : 0;
    }
    if (std::getenv("BENCH_TRACKER_DEBUG"))  // one line per missed truth, on stderr
      for (const auto& [i, p] : truths) {
        bool conf = false, tent = false;
        for (const auto& tr : det.tracker().tracks())
          if ((p - tr.filter.position()).norm() < 0.5) (tr.confirmed ? conf : tent) = true;
        int legs_near = 0;
        for (const auto& l : det.last_legs()) legs_near += (l.centre - p).norm() < 0.4 ? 1 : 0;
        if (!conf)
          std::fprintf(stderr, "miss t=%.1f who=%d dist=%.2f tentative=%d legs=%d\n", t, i,
                       (p - Eigen::Vector2d(robot.x, robot.y)).norm(), tent ? 1 : 0, legs_near);
      }
    scorer.frame(truths, det.tracker().tracks(), all);
  }
  const auto& s = scorer.score();
  out.score.frames += s.frames;
  out.score.truth_instances += s.truth_instances;
  out.score.matched += s.matched;
  out.score.false_positives += s.false_positives;
  out.minutes += duration / 60;
}

}  // namespace

// Optional arguments (for tuning): min_human_distance max_coast.
int main(int argc, char** argv) {
  if (argc > 1) g_params.tracker.min_human_distance = std::atof(argv[1]);
  if (argc > 2) g_params.tracker.max_coast = std::atof(argv[2]);
  const double duration = 300;
  const std::vector<unsigned> seeds{1, 2, 3};
  struct Scenario {
    std::string name;
    std::vector<synth::Walker> walkers;
  };
  const std::vector<Scenario> scenarios{
      {"empty", {}},
      {"one-walker", {{{2.5, 4.6}, {7.5, 4.9}, 1.0, 0.0}}},
      {"standing", {{{5.0, 3.0}, {5.0001, 3.0}, 0.0, 0.0}}},
      {"side-by-side", {{{3.0, 3.6}, {7.0, 3.6}, 1.0, 0.0}, {{3.0, 4.1}, {7.0, 4.1}, 1.0, 0.0}}}};
  for (const auto& sc : scenarios) {
    Result r;
    for (unsigned seed : seeds) run(sc.walkers, seed, duration, r);
    const auto& s = r.score;
    const double precision = s.matched + s.false_positives ? static_cast<double>(s.matched) / (s.matched + s.false_positives) : 1.0;
    const double recall = s.truth_instances ? s.recall() : 1.0;
    std::printf("tracker scenario=%s recall=%.3f precision=%.3f phantoms_per_min=%.2f", sc.name.c_str(), recall, precision,
                static_cast<double>(r.phantom_ids.size()) / r.minutes);
    if (sc.name == "side-by-side")
      std::printf(" two_tracks=%.3f", r.both_in_view ? static_cast<double>(r.two_tracks) / r.both_in_view : 0.0);
    if (sc.name == "standing" && !r.confirm_s.empty()) {
      double sum = 0;
      for (double c : r.confirm_s) sum += c;
      std::printf(" confirm_s=%.2f", sum / static_cast<double>(r.confirm_s.size()));
    }
    std::printf("\n");
  }
  return 0;
}
