#pragma once
// The base Resource (SPEC §1.1): state = (x, y, θ) from localisation; reserve(target) drives the
// roadmap path (Algorithm 2) through the obstacle avoidance layer (Algorithm 1) until the pose is
// within sigma; estimate = path length / nominal speed + turning time, variance from length and
// turning. estimate_batch() shares one Dijkstra per selection and caches each target's visible
// roadmap nodes, so thousands of estimates cost about a millisecond (SPEC §9).
#include <memory>
#include <mutex>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/resource.hpp"
#include "actionpool/rtl/avoidance.hpp"
#include "actionpool/rtl/motion_driver.hpp"
#include "actionpool/rtl/planner.hpp"

namespace actionpool::rtl {

struct BaseParams {
  double nominal_speed = 0.4;      // for estimates: average speed including accelerations [m/s]
  double turn_rate = 0.8;          // for estimates [rad/s]
  double var_per_metre = 0.4;      // estimate variance per metre of path [s^2/m]
  double var_per_rad = 0.3;        // estimate variance per radian of turning [s^2/rad]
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
  std::unique_ptr<GoalCache> goal_cache_;

  std::optional<Vec2> resolve(const hal::Target& t, double* theta, bool* has_theta) const;
  hal::Estimate to_estimate(const PathCost& c, bool holonomic, double theta0, bool has_theta, double theta) const;
  void tick(const std::shared_ptr<Run>& run);
  void finish(const std::shared_ptr<Run>& run, proto::Status status);
  friend class BaseReservation;
};

}  // namespace actionpool::rtl
