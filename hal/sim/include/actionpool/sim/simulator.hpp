#pragma once
// The simulated robot and its world, stepped at a fixed step in robot time on a hal::EventLoop
// (VirtualLoop: as fast as possible and deterministic; RealLoop: wall clock × time_scale).
// Ground truth (true pose, PTU state, humans) is readable for the camera renderer, the map
// renderer and tests; the robot's own view goes through the hal sensor interfaces (SimRobot).
// The same world, parameters and seed give a bitwise identical run.
#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/sensors.hpp"
#include "actionpool/sim/world.hpp"

namespace actionpool::sim {

enum class PlatformKind { Omni, Differential };

// Thesis Table 6.1: MARY (omni-directional, ~0.6 m wide) and Rolloottori (differential, 0.42 m).
struct PlatformParams {
  PlatformKind kind = PlatformKind::Differential;
  double radius = 0.23;          // footprint disc [m] (collision, planning)
  double max_speed = 0.5;        // forward [m/s]
  double max_lateral = 0.0;      // sideways, omni only [m/s]
  double max_omega = 1.2;        // [rad/s]
  double max_accel = 0.8;        // [m/s^2]
  double max_alpha = 2.5;        // [rad/s^2]
  // Odometry noise: std-dev per metre driven and per radian turned (multiplicative slip).
  double odo_trans_noise = 0.02;
  double odo_rot_noise = 0.03;
  // Localisation (map matching) error: stationary std-devs and correlation time of the error.
  double loc_sigma_xy = 0.03;    // [m]
  double loc_sigma_theta = 0.02; // [rad]
  double loc_tau = 2.0;          // [s]

  static PlatformParams rolloottori();
  static PlatformParams mary();
};

// Hokuyo URG-04LX: 240°, 0.36° resolution, 5.6 m.
struct LaserParams {
  double fov = 240.0 * M_PI / 180.0;
  double resolution = 0.36 * M_PI / 180.0;
  double range_max = 5.6;
  double range_min = 0.02;
  double noise = 0.01;           // std-dev [m]
  double rate_hz = 10;
  double height = 0.3;           // scan plane above floor: sees legs, not table tops
  hal::Pose2 mount;              // on the base
};

// Pan-tilt-zoom unit (Sony SNC-RZ30-like).
struct PtuParams {
  double pan_min = -170 * M_PI / 180, pan_max = 170 * M_PI / 180;
  double tilt_min = -90 * M_PI / 180, tilt_max = 25 * M_PI / 180;
  double zoom_min = 1, zoom_max = 25;
  double pan_rate = 1.7, tilt_rate = 1.2;  // [rad/s]
  double zoom_rate = 8;                    // [zoom factor / s]
  double mount_x = 0.0, mount_y = 0.0;     // pan axis on the base, robot frame [m]
};

struct CameraParams {
  int width = 640, height = 480;
  double hfov_wide = 45 * M_PI / 180;      // at zoom 1
  double height_above_floor = 1.0;         // optical centre [m]
  double hfov(double zoom) const;          // 2 atan(tan(hfov_wide/2) / zoom)
};

struct SimParams {
  PlatformParams platform;
  LaserParams laser;
  PtuParams ptu;
  CameraParams camera;
  double step = 0.02;            // fixed simulation step [s]
  std::uint64_t seed = 1;
  hal::Pose2 start;              // initial true pose
};

struct PtuState {
  double pan = 0, tilt = 0, zoom = 1;
};

// A human as it is at the current time.
struct HumanState {
  long id = 0;
  std::string name;
  bool present = false;          // started and not vanished
  Vec2 body;                     // centre between the legs
  double heading = 0;            // walking direction
  double speed = 0;              // current speed [m/s]
  std::array<Vec2, 2> legs;      // leg centres
  double leg_radius = 0.06;
  double height = 1.75, width = 0.5;
  unsigned picture_seed = 1;
};

// Ground-truth pose of a scripted human at script time t (pure; used by the simulator and tests).
// In the simulator a human's script time stands still while the robot blocks the way ahead
// (people do not walk through robots), so it equals robot time only until the first encounter.
HumanState human_at(const HumanScript& script, double t);

class Simulator {
 public:
  Simulator(World world, SimParams params, hal::EventLoop& loop);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Start / stop stepping on the loop (every `step` seconds of robot time).
  void start();
  void stop();
  bool running() const { return timer_ != 0; }
  // Advance one fixed step now (what the timer calls).
  void step_once();

  // --- ground truth ---
  const World& world() const { return world_; }
  const SimParams& params() const { return params_; }
  const rtl::LineMap& map() const { return map_; }
  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  hal::Pose2 true_pose() const { return pose_; }
  hal::Pose2 true_velocity() const { return vel_; }  // robot frame: vx, vy, omega
  PtuState ptu() const { return ptu_; }
  const std::vector<HumanState>& humans() const { return humans_; }
  // Camera centre and orientation from the true robot pose and PTU state.
  struct CameraPoseTruth {
    double x = 0, y = 0, z = 0, yaw = 0, pitch = 0, hfov = 0;
  };
  CameraPoseTruth camera_truth() const;

  // --- commands (robot frame); clamped to the platform's limits ---
  void command_velocity(double vx, double vy, double omega);
  void command_ptu(double pan, double tilt, double zoom);
  PtuState ptu_target() const { return ptu_target_; }
  // Teleport (tests, scenario setup); resets odometry and localisation error.
  void set_pose(hal::Pose2 pose);

  // --- the robot's view ---
  hal::PoseEstimate localization() const;
  hal::Pose2 odometry() const { return odom_; }
  const hal::LaserScan& last_scan() const { return scan_; }
  hal::LaserScan scan_now();               // a fresh scan from the current state (noise drawn)
  bool bumper() const { return contact_; }

  // --- statistics for tests and benchmarks ---
  double min_clearance() const { return min_clearance_; }   // robot disc to nearest obstacle surface
  double min_human_clearance() const { return min_human_clearance_; }
  double min_static_clearance() const { return min_static_clearance_; }  // to walls and furniture
  int collisions() const { return collisions_; }            // steps that began a contact
  // Called after every step (trajectory recording, controllers that want the sim rate).
  void on_step(std::function<void()> fn) { step_hooks_.push_back(std::move(fn)); }

 private:
  World world_;
  SimParams params_;
  hal::EventLoop& loop_;
  rtl::LineMap map_;                 // every static obstacle: walls, segments, object footprints
  std::vector<rtl::Segment> static_segments_;
  std::mt19937_64 rng_;
  hal::EventLoop::TimerId timer_ = 0;
  double t0_ = 0, time_ = 0, last_human_update_ = 0;
  std::uint64_t steps_ = 0;
  double next_scan_ = 0;

  hal::Pose2 pose_, vel_, cmd_, odom_, odom_vel_;
  hal::Pose2 loc_err_;               // localisation error (OU process)
  PtuState ptu_, ptu_target_;
  std::vector<HumanState> humans_;
  hal::LaserScan scan_;
  bool contact_ = false;
  double min_clearance_ = 1e9, min_human_clearance_ = 1e9, min_static_clearance_ = 1e9;
  std::vector<double> human_clock_;  // per human: script time (stands still while blocked)
  int collisions_ = 0;
  std::vector<std::function<void()>> step_hooks_;

  void schedule_next();
  void update_humans();
  void move_robot(double dt);
  double clearance_at(Vec2 p) const;  // distance from p to the nearest obstacle surface
  double gauss(double sigma);
};

}  // namespace actionpool::sim
