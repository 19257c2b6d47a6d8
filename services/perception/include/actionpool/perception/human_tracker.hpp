#pragma once
// Steps 2-3 and 5-7 of thesis Algorithm 3: track leg candidates from scan to scan, pair them into
// humans, and keep one track per human with a constant-velocity Kalman filter on position and
// velocity and a Bayesian existence probability (is this track really a human?).
//   Heuristics (thesis Ch. 7.1.2): a human has two legs; legs can not be too far from each other;
//   the centre is between the legs; legs *can* move; a minimum distance between two humans; a
//   maximum velocity. Motion is tested in the world frame (the scan's pose is the localised one),
//   so a driving robot does not make furniture move. A human who stands still is confirmed by
//   shape and persistence: two legs of like width at a standing spacing, seen scan after scan,
//   where the map and the world model know no static obstacle (issue 14, points 8 and 9). What
//   the robot knows to be static (known_static) is never a leg.
// Track management: birth from an unexplained leg pair, confirmation when existence >= p_confirm,
// deletion when existence < p_delete or nothing was seen for max_coast seconds.
#include <array>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "actionpool/perception/kalman_filter.hpp"
#include "actionpool/perception/leg_detector.hpp"

namespace actionpool::perception {

struct HumanTrackerParams {
  // Geometry heuristics.
  double max_leg_spacing = 0.6;     // [m] centre to centre
  double min_human_distance = 0.45; // [m] two tracks closer than this are one human (shoulder to
                                    // shoulder two people are 0.45-0.5 m apart: keep below that)
  double max_speed = 2.0;           // [m/s] a human's top walking speed
  double max_leg_speed = 4.5;       // [m/s] a swinging leg moves faster than the body
  double leg_gate = 0.15;           // [m] leg association radius on top of max_leg_speed * dt
  double leg_coast = 0.5;           // [s] a leg track unseen this long is dropped
  double motion_threshold = 0.3;    // [m] displacement of the centre from its birth place ...
  double leg_motion_threshold = 0.5; // [m] ... and of one of its legs from where that leg was first
                                     // seen: a track hopping between static table legs moves its
                                     // centre, never a leg
  // Kalman filter.
  double accel_sigma = 2.0;         // [m/s^2] white acceleration noise
  double pair_sigma = 0.08;         // [m] centre between two legs (gait sway included)
  double single_sigma = 0.25;       // [m] one leg seen: the centre is within half a stride
  double birth_velocity_sigma = 1.0;
  double gate_chi2 = 13.8;          // 99.9% for 2 dof: Mahalanobis gate
  double single_penalty = 4.0;      // prefer a two-leg measurement over a single leg
  // Bayesian existence (probabilities of a detection/miss given human vs clutter).
  double p_birth = 0.3;
  double p_confirm = 0.8;
  double p_delete = 0.1;
  double p_detect = 0.9;            // P(detected | human in view)
  double p_clutter_static = 0.9;    // P(detected | clutter), not moving: no evidence either way
  // Standing humans: a still pair that looks like two legs (spacing and widths below) is evidence
  // of a human where no known static obstacle is; clutter looks like that less often.
  bool confirm_standing = true;
  double stand_min_spacing = 0.12;  // [m] centre to centre: two legs side by side ...
  double stand_max_spacing = 0.5;   // ... up to a wide stance
  double stand_max_width_ratio = 1.6;  // wider leg / thinner leg
  double p_clutter_standing = 0.4;  // P(a still, leg-shaped pair | clutter off the map)
  double p_clutter_moving = 0.2;    // P(detected and moving | clutter): spurious motion
  double p_clutter_miss = 0.3;      // P(missed | clutter track)
  double p_overspeed_human = 0.05;  // P(a human moves faster than max_speed)
  double max_coast = 1.5;           // [s] unseen while the scanner could have seen it
  // [s] unseen because the scanner could not see it (behind the robot, occluded): the track is
  // kept, out of view, its uncertainty growing with the prediction, so an Event Listener still
  // knows someone is there and how well (issue 14, point 11).
  double max_coast_unseen = 8.0;
  double max_single_leg_var = 0.15;  // [m²] trace of the position covariance beyond which one leg
                                     // alone does not update a track
};

struct LegTrack {
  int id = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double last_seen = 0;
  bool seen_now = false;
  double diameter = 0;
  Eigen::Vector2d birth_position = Eigen::Vector2d::Zero();
  double moved = 0;  // max displacement from birth_position so far
};

struct HumanTrack {
  int id = 0;
  ConstantVelocityKalman filter;
  double existence = 0;
  bool confirmed = false;
  double born = 0, last_seen = 0;
  Eigen::Vector2d birth_position = Eigen::Vector2d::Zero();
  double moved = 0;      // max displacement from the birth position so far
  double legs_moved = 0; // max displacement of any leg it was associated with
  int hits = 0, misses = 0;
  bool updated_now = false;
  bool in_view = true;  // false: the scanner could not see it this scan (its estimate coasts)
  std::array<int, 2> legs{-1, -1};  // leg-track ids last associated (-1: none)
};

// Whether the scanner could have seen a human at a world position this scan (in range, in the
// field of view, not occluded). A track that could not be seen is not penalised for a miss.
using VisibilityFn = std::function<bool(const Eigen::Vector2d&)>;
// Whether a known static obstacle (the map's occupied cells, the world model's furniture) is at a
// world position: a leg candidate there is furniture, not a human.
using StaticFn = std::function<bool(const Eigen::Vector2d&)>;

class HumanTracker {
 public:
  explicit HumanTracker(HumanTrackerParams params = {});

  void update(double t, const std::vector<LegCandidate>& legs, const VisibilityFn& visible,
              const StaticFn& known_static = {});
  void reset();

  const std::vector<HumanTrack>& tracks() const { return tracks_; }
  const std::vector<LegTrack>& legs() const { return legs_; }
  // Tracks removed by the last update() (confirmed or not).
  const std::vector<HumanTrack>& ended() const { return ended_; }
  const HumanTrackerParams& params() const { return p_; }

 private:
  void track_legs(double dt, const std::vector<LegCandidate>& legs);
  void update_existence(HumanTrack& track, double likelihood_human, double likelihood_clutter);

  HumanTrackerParams p_;
  std::vector<LegTrack> legs_;
  std::vector<HumanTrack> tracks_;
  std::vector<HumanTrack> ended_;
  double last_t_ = 0;
  bool have_t_ = false;
  int next_leg_id_ = 1;
  int next_track_id_ = 1;
};

}  // namespace actionpool::perception
