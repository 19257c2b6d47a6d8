#pragma once
// What the real-time layer drives: a velocity-controlled mobile base with a localisation estimate
// and a laser scanner. The simulator implements it (SimRobot); a hardware driver implements the
// same three calls over its motor controller, localiser and scanner (hal/README.md).
#include "actionpool/hal/sensors.hpp"

namespace actionpool::rtl {

// Velocity in the robot frame: vx forward, vy to the left (holonomic bases only), omega CCW.
struct Twist {
  double vx = 0, vy = 0, omega = 0;
};

struct DriveLimits {
  bool holonomic = false;     // omni-directional (MARY) vs differential (Rolloottori)
  double radius = 0.23;       // footprint disc [m]
  double max_speed = 0.5;     // [m/s]
  double max_lateral = 0.0;   // [m/s], holonomic only
  double max_omega = 1.2;     // [rad/s]
};

class MotionDriver {
 public:
  virtual ~MotionDriver() = default;
  virtual void set_velocity(const Twist& cmd) = 0;   // held until the next command
  virtual hal::PoseEstimate pose() const = 0;        // localisation estimate
  virtual hal::LaserScan scan() const = 0;           // latest scan
  virtual DriveLimits limits() const = 0;
};

// What the PTU Resource drives: position-controlled pan, tilt and zoom with rate limits.
struct PtuPose {
  double pan = 0, tilt = 0, zoom = 1;
};

struct PtuLimits {
  double pan_min = -2.97, pan_max = 2.97, tilt_min = -1.57, tilt_max = 0.44;
  double zoom_min = 1, zoom_max = 25;
  double pan_rate = 1.7, tilt_rate = 1.2, zoom_rate = 8;  // [rad/s], [rad/s], [zoom factor/s]
  double camera_height = 1.0;     // optical centre above the floor [m]
  double mount_x = 0, mount_y = 0; // PTU on the base, robot frame [m]
};

class PtuDriver {
 public:
  virtual ~PtuDriver() = default;
  virtual void set_target(const PtuPose& target) = 0;  // moves at the unit's rates
  virtual PtuPose current() const = 0;
  virtual PtuLimits limits() const = 0;
};

}  // namespace actionpool::rtl
