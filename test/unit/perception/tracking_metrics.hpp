#pragma once
// Test support: scores a human tracker against ground truth frame by frame (CLEAR-MOT style).
// Each frame, truths and confirmed tracks are matched by the Hungarian method within `gate`;
// a truth whose matched track id differs from the id it had before counts an identity switch.
// A false positive is a confirmed track that a detection supports this frame but that is near no
// human; a coasting track (reported as a miss) that drifted away is counted apart as stale.
#include <map>
#include <vector>

#include <Eigen/Core>

#include "actionpool/perception/assignment.hpp"
#include "actionpool/perception/human_tracker.hpp"

namespace synth {

struct TrackingScore {
  int frames = 0;
  int truth_instances = 0;  // sum over frames of the humans in view
  int matched = 0;
  int misses = 0;
  int false_positives = 0;  // confirmed tracks detected this frame, matched to no human
  int stale = 0;            // confirmed tracks coasting (not detected this frame) far from any human
  int id_switches = 0;
  double error_sum = 0;
  double max_error = 0;
  double mean_error() const { return matched ? error_sum / matched : 0; }
  double recall() const { return truth_instances ? static_cast<double>(matched) / truth_instances : 0; }
  double fp_per_frame() const { return frames ? static_cast<double>(false_positives) / frames : 0; }
  double stale_per_frame() const { return frames ? static_cast<double>(stale) / frames : 0; }
};

class TrackingScorer {
 public:
  explicit TrackingScorer(double gate = 0.5) : gate_(gate) {}

  // truths: (truth id, position) of the humans that should be tracked this frame; elsewhere:
  // humans not scored this frame (hidden, out of range) whose tracks are not false positives.
  void frame(const std::vector<std::pair<int, Eigen::Vector2d>>& truths,
             const std::vector<actionpool::perception::HumanTrack>& tracks,
             const std::vector<Eigen::Vector2d>& elsewhere = {}) {
    std::vector<const actionpool::perception::HumanTrack*> conf;
    for (const auto& t : tracks)
      if (t.confirmed) conf.push_back(&t);
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(truths.size()), static_cast<Eigen::Index>(conf.size()));
    for (std::size_t i = 0; i < truths.size(); ++i)
      for (std::size_t j = 0; j < conf.size(); ++j)
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (truths[i].second - conf[j]->filter.position()).norm();
    const auto a = actionpool::perception::solve_assignment(cost, gate_);
    ++s_.frames;
    s_.truth_instances += static_cast<int>(truths.size());
    std::vector<char> used(conf.size(), 0);
    for (std::size_t i = 0; i < truths.size(); ++i) {
      const int j = a[i];
      if (j < 0) {
        ++s_.misses;
        continue;
      }
      used[static_cast<std::size_t>(j)] = 1;
      const double e = cost(static_cast<Eigen::Index>(i), j);
      ++s_.matched;
      s_.error_sum += e;
      s_.max_error = std::max(s_.max_error, e);
      const int id = conf[static_cast<std::size_t>(j)]->id;
      auto it = last_id_.find(truths[i].first);
      if (it != last_id_.end() && it->second != id) ++s_.id_switches;
      last_id_[truths[i].first] = id;
    }
    for (std::size_t j = 0; j < conf.size(); ++j) {
      if (used[j]) continue;
      bool near_human = false;
      for (const auto& p : elsewhere) near_human = near_human || (p - conf[j]->filter.position()).norm() < gate_;
      if (!near_human) ++(conf[j]->updated_now ? s_.false_positives : s_.stale);
    }
  }
  const TrackingScore& score() const { return s_; }

 private:
  double gate_;
  TrackingScore s_;
  std::map<int, int> last_id_;
};

}  // namespace synth
