#pragma once
// The base Resource (SPEC §1.1): state = (x, y, θ) from localisation; reserve(target) drives the
// roadmap path (Algorithm 2) through the obstacle avoidance layer (Algorithm 1) until the pose is
// within sigma; estimate = path length / nominal speed + turning time, variance from length and
// turning. estimate_batch() shares one Dijkstra per selection and caches each target's visible
// roadmap nodes, so thousands of estimates cost about a millisecond (SPEC §9).
#include <memory>
#include <mutex>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/resource.hpp"
#include "actionpool/rtl/avoidance.hpp"
#include "actionpool/rtl/motion_driver.hpp"
#include "actionpool/rtl/planner.hpp"

namespace actionpool::rtl {

// The estimate (issue 11): t_r = L / nominal_speed + start_stop_time + the turning on the spot
// (the part of each turn beyond what is turned while moving, / turn_rate) + interior turns × the
// time they cost while moving; v_r = var_per_metre L + (sd_per_metre L)^2 + var_per_rad × turn +
// var_per_person per tracked person near the way. Both then go through a learned per-resource
// correction: an exponentially weighted mean and variance of log(actual / model) over completed
// reservations (EstimateCorrection), so a robot whose nominal figures are off converges.
struct BaseParams {
  double nominal_speed = 0.4;      // for estimates: average speed on a straight leg [m/s]
  double turn_rate = 0.8;          // for estimates: turning on the spot [rad/s]
  double var_per_metre = 0.4;      // estimate variance per metre of path [s^2/m]
  double var_per_rad = 0.3;        // estimate variance per radian of turning [s^2/rad]
  double sd_per_metre = 0.08;      // estimate sd growing with the length [s/m]
  double start_stop_time = 1.0;    // accelerating and stopping [s]
  double turn_while_moving = 0.7;  // of each turn, this much is turned while moving (free) [rad]
  double interior_turn_cost = 0.3; // seconds per radian of interior turns taken while moving
  double var_per_person = 16.0;    // per person tracked within person_near of the way [s^2]
  double person_near = 1.5;        // [m]
  double correction_lambda = 0.15; // weight of a new observation in the learned correction
  double control_period = 0.1;     // [s]
  double replan_period = 1.0;      // check that the next waypoint is still visible [s]
  double default_sigma_xy = 0.15;  // tolerance when the target gives none [m]
  double object_reach = 0.9;       // object targets: stop this close to the object [m]
  double waypoint_tolerance = 0.3; // [m]
  double heading_gain = 1.5;       // [1/s]
  double turn_in_place = 0.7;      // differential: turn on the spot above this bearing [rad]
  double omni_full_bearing = 0.35; // omni: full speed while the waypoint is within this bearing [rad]
  double omni_blind_bearing = 1.2; // omni: no translation beyond this bearing (turn first) [rad]
  double decel = 0.4;              // slow down before the goal [m/s^2]
  double timeout_factor = 4.0, timeout_min = 60.0;  // give up after max(min, factor × estimate)
  AvoidanceParams avoidance;
};

// The learned correction of the base's estimates: EWMA of log(actual / model) over completed
// reservations and its variance. Persist it with the engine's statistics store (SPEC §1.7: per
// resource, beside its reservation times) through estimate_correction() / set_estimate_correction().
struct EstimateCorrection {
  double log_mean = 0;     // estimates are scaled by exp(log_mean)
  double log_var = 0.01;   // prior: 10 % spread of the ratio
  long count = 0;          // observations folded in
};

class BaseResource final : public hal::Resource {
 public:
  BaseResource(hal::EventLoop& loop, MotionDriver& driver, std::shared_ptr<const Planner> planner,
               BaseParams params = {}, const hal::ObjectLocator* locator = nullptr);
  ~BaseResource() override;

  std::string name() const override { return "base"; }
  hal::ResourceState state() const override;
  std::unique_ptr<hal::Reservation> reserve(const hal::Target& target, hal::ReserveDone done) override;
  hal::Estimate estimate(const hal::ResourceState& from, const hal::Target& target) const override;
  void estimate_batch(const hal::ResourceState& from, std::span<const hal::Target* const> targets,
                      std::span<hal::Estimate> out) const override;

  void set_locator(const hal::ObjectLocator* locator) { locator_ = locator; }
  EstimateCorrection estimate_correction() const;
  void set_estimate_correction(const EstimateCorrection& c);
  // Fold one observed reservation (model estimate before correction, actual time) in; reservations
  // this resource completes itself are folded in automatically.
  void observe(double model_time, double actual_time);
  const Planner& planner() const { return *planner_; }
  const BaseParams& params() const { return params_; }

  // What is being driven now (dashboard, tests); empty when idle.
  struct Drive {
    bool active = false, paused = false;
    Path path;
    std::size_t waypoint = 0;
    AvoidMode mode = AvoidMode::Follow;
    Zone zone = Zone::Free;
    double stress = 0;
    int panics = 0;
  };
  Drive drive() const;
  const Avoidance* avoidance() const;  // of the current / last reservation

  struct Run;  // one reservation in progress (private)

 private:
  hal::EventLoop& loop_;
  MotionDriver& driver_;
  std::shared_ptr<const Planner> planner_;
  BaseParams params_;
  const hal::ObjectLocator* locator_;
  std::shared_ptr<Run> run_;

  // Per-target cache of visible roadmap nodes (targets rarely move), keyed by the goal's exact
  // coordinates: a flat open-addressing table, one probe per target in the common case.
  class GoalCache;
  mutable std::mutex cache_mu_;
  mutable std::mutex stats_mu_;  // correction_, people_
  EstimateCorrection correction_;
  std::vector<Vec2> people_;     // where the last drive's avoidance saw people (map frame)
  double people_stamp_ = -1e9;
  std::unique_ptr<GoalCache> goal_cache_;

  // The goal of a target: its location, or an object's position, or (an object inside furniture)
  // its approach pose, facing it (*approach).
  std::optional<Vec2> resolve(const hal::Target& t, double* theta, bool* has_theta, bool* approach) const;
  hal::Estimate to_estimate(const PathCost& c, bool holonomic, double theta0, bool has_theta, double theta) const;
  // The model estimate → corrected; people near the straight way start → goal add variance.
  void correct(hal::Estimate& e, Vec2 start, Vec2 goal, const EstimateCorrection& c, const std::vector<Vec2>& people) const;
  void tick(const std::shared_ptr<Run>& run);
  void finish(const std::shared_ptr<Run>& run, proto::Status status);
  friend class BaseReservation;
};

}  // namespace actionpool::rtl
