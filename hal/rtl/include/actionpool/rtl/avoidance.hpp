#pragma once
// Reactive obstacle avoidance, thesis Algorithm 1 (PanicRolloottori, §6.2.4), on an instantaneous
// polar local occupancy map built from the laser scan:
//   near → slow down; close → steer away and slow down; very close → stop and turn until the way
//   ahead is clear, then go ahead a little; very very close → stop, back up a little, turn > 45°.
// Plus the panic "stress level": raised while avoiding, lowered in free space; when it is too
// high one of three reactions runs (go ahead 5 s; turn a lot and go ahead 3 s; wait 10 s), in turn.
// Pure: fed a scan, the path follower's wish and the time; returns the command to send.
//
// Among people (issue 11): with the planner's map (set_map), scan points off the map are people;
// they are tracked from scan to scan with a velocity, and each track's predicted positions over
// the next second count as obstacles with an extra margin (so the zones keep about 0.3 m from
// people and react to where they will be). A person blocking the way head-on is yielded to: step
// aside, wait until the way is clear, then follow again (no oscillating standoff). No command ever
// moves towards space the scanner cannot see: translation outside the scanner's field of view
// (less a guard) is scaled down to zero, so the robot never backs up blind.
#include <array>
#include <string_view>
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/rtl/line_map.hpp"
#include "actionpool/rtl/motion_driver.hpp"

namespace actionpool::rtl {

enum class Zone { Free, Near, Close, VeryClose, VeryVeryClose };
enum class AvoidMode {
  Follow,          // free / near / close: the wish, slowed and steered
  TurnUntilClear,  // very close: v = 0, turn toward the freer side
  GoAheadLittle,   // after TurnUntilClear
  BackUp,          // very very close
  TurnAway,        // after BackUp: turn more than 45°
  PanicGoAhead,    // reaction 1: go ahead for 5 s
  PanicTurn,       // reaction 2: turn a lot ...
  PanicTurnGoAhead,//             ... and go ahead for 3 s
  PanicWait,       // reaction 3: wait for 10 s
  YieldAside,      // a person blocks the way: move aside ...
  YieldWait,       //   ... and wait until they have passed
};
std::string_view to_string(Zone z);
std::string_view to_string(AvoidMode m);

struct AvoidanceParams {
  // Zone limits on the free distance ahead (surface to obstacle along the motion) [m].
  double near = 0.9, close = 0.45, very_close = 0.2, very_very_close = 0.06;
  double corridor_margin = 0.04;   // lateral margin beyond the radius of the swept corridor [m]
  double close_speed = 0.35;       // speed factor in the close zone
  double min_near_speed = 0.5;     // speed factor at the close/near border
  double steer_gain = 1.2;         // [rad/s] at the very-close border
  double turn_speed = 0.6;         // fraction of max_omega when turning in place
  double go_ahead_distance = 0.3;  // after TurnUntilClear [m]
  double backup_distance = 0.12;   // [m]
  double backup_speed = 0.1;       // [m/s]
  double turn_away_angle = 1.05;   // > 45° [rad]
  double stress_rise = 1.0;        // per second while avoiding
  double stress_fall = 0.5;        // per second in free space
  double stress_panic = 12.0;      // reaction threshold
  double panic_go_ahead_time = 5.0, panic_turn_angle = 2.4, panic_turn_go_time = 3.0, panic_wait_time = 10.0;
  double panic_speed = 0.5;        // fraction of max_speed in panic go-aheads
  // People (with a map): points farther than map_tolerance from every mapped line are people.
  double map_tolerance = 0.12;     // [m]
  double people_margin = 0.3;      // extra clearance kept from a person, along the motion [m]
  double predict_time = 1.2;       // predicted positions of a moving person up to this far ahead [s]
  double track_gate = 0.5;         // a cluster within this of a track continues it [m]
  double track_keep = 2.0;         // a track not seen for this long (e.g. behind the robot) is dropped [s]
  double yield_after = 1.5;        // blocked by a person this long → yield [s]
  double yield_distance = 0.75;    // how far to step aside [m]
  double yield_speed = 0.25;       // [m/s]
  double yield_clear_time = 1.0;   // the way must be clear of people this long before going on [s]
  double yield_wait_max = 12.0;    // then go on anyway [s]
  double fov_guard = 0.5236;       // translation only within the scanner's half-FOV less this [rad] (30°)
};

// A person seen by the laser (map frame).
struct PersonTrack {
  double x = 0, y = 0, vx = 0, vy = 0;
  double seen = 0;  // time of the last detection
  int hits = 0;
};

// Polar local occupancy map: nearest obstacle point per 1° sector around the robot centre,
// robot frame. Points behind the scanner's field of view are unknown (= free).
class PolarMap {
 public:
  static constexpr int kSectors = 360;
  void build(const hal::LaserScan& scan);
  // Free distance for the disc of `radius` moving along direction phi (robot frame), to the first
  // obstacle point in the swept corridor of half-width radius + margin; `horizon` if none.
  // Discs count with their radius less disc_less (0: as added; their full radius or more: not at all).
  double free_ahead(double phi, double radius, double margin, double horizon, double disc_less = 0) const;
  // Smallest surface clearance to points within ±half_angle of phi.
  double clearance(double phi, double half_angle, double radius) const;
  // Sum of (capped) ranges on the left (+1) and right (-1) of phi: which side is freer.
  int freer_side(double phi, double cap) const;
  double range(int sector) const { return range_[static_cast<std::size_t>(sector)]; }
  // Extra obstacle discs (people, predicted people), robot frame: counted by free_ahead() only,
  // with their own radius added to the corridor. Cleared by build().
  void add_disc(double x, double y, double radius) { discs_.push_back({x, y, radius}); }
  bool last_was_disc() const { return last_disc_; }  // free_ahead()'s limit came from a disc

 private:
  struct Disc {
    double x, y, r;
  };
  std::array<double, kSectors> range_{};
  std::array<double, kSectors> bearing_{};
  std::vector<Disc> discs_;
  mutable bool last_disc_ = false;
};

class Avoidance {
 public:
  Avoidance(AvoidanceParams params, DriveLimits limits);
  // One control period: the path follower's wish → the command to send. Obstacles farther along
  // the motion than goal_distance (beyond the goal) do not count.
  Twist update(const hal::LaserScan& scan, const Twist& wish, double now, double goal_distance = 1e9);
  void reset();  // new reservation: state and stress back to the initial values
  // The static map (walls, furniture): scan points off it are people. Not owned; may be null.
  void set_map(const LineMap* map) { map_lines_ = map; }
  const std::vector<PersonTrack>& people() const { return tracks_; }
  bool blocked_by_person() const { return person_blocks_; }  // the way ahead is limited by a person
  int yields() const { return yields_; }                     // yield manoeuvres started so far

  Zone zone() const { return zone_; }
  AvoidMode mode() const { return mode_; }
  double stress() const { return stress_; }
  int panics() const { return panics_; }            // reactions started so far
  double free_ahead() const { return free_ahead_; }  // last computed
  const PolarMap& map() const { return map_; }
  const AvoidanceParams& params() const { return p_; }

 private:
  AvoidanceParams p_;
  DriveLimits lim_;
  PolarMap map_;
  Zone zone_ = Zone::Free;
  AvoidMode mode_ = AvoidMode::Follow;
  double stress_ = 0;
  int panics_ = 0;
  double last_ = -1;            // time of the previous update
  double mode_start_ = 0;       // when the current mode began
  double progress_ = 0;         // distance / angle done in the current mode
  int side_ = 1;                // turning direction of the current manoeuvre
  double free_ahead_ = 0;
  Twist last_cmd_;
  const LineMap* map_lines_ = nullptr;
  std::vector<PersonTrack> tracks_;
  double last_scan_stamp_ = -1;
  bool person_blocks_ = false;
  double blocked_since_ = -1;
  double clear_since_ = -1;
  double yield_heading_ = 0;  // map frame direction to step aside to
  double yield_resume_ = 0;   // map frame direction of the way to keep clear
  double yield_travel_ = 0;
  double yield_len_ = 0;      // how far to step aside this time
  int yields_ = 0;
  double fov_half_ = M_PI;    // of the last scan

  void enter(AvoidMode m, double now);
  Twist panic_step(double now, double dt);
  void track_people(const hal::LaserScan& scan, double now);
  void add_people(const hal::LaserScan& scan, double now);
  Twist yield_step(const hal::LaserScan& scan, double now, double dt);
  Twist guard_fov(Twist cmd) const;
};

}  // namespace actionpool::rtl
