#pragma once
// Sensor and actuator interfaces of the HAL (SPEC §6). Data types are plain structs so no
// third-party type crosses a public header; drivers (simulator or hardware) implement them.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace actionpool::hal {

struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

// Localisation estimate of the robot in the map, with 3x3 covariance of (x, y, theta), row-major.
struct PoseEstimate {
  double stamp = 0;
  Pose2 pose;
  std::array<double, 9> covariance{};
  Pose2 velocity;  // vx, vy in the map frame, omega
};

// One planar scan: ranges[i] at angle_min + i * angle_increment in the sensor frame.
// A range >= range_max means no return.
struct LaserScan {
  double stamp = 0;
  double angle_min = 0;
  double angle_increment = 0;
  double range_min = 0.02;
  double range_max = 5.6;
  std::vector<float> ranges;
  Pose2 sensor_in_robot;  // mounting of the scanner on the base
  Pose2 robot_pose;       // the localisation estimate at the time of the scan
};

// A camera frame: 8-bit BGR, row-major, with the PTU state and robot pose it was taken from.
struct Image {
  double stamp = 0;
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgr;  // width * height * 3
  double pan = 0, tilt = 0, zoom = 1;
  double hfov = 0;                // horizontal field of view at this zoom [rad]
  double camera_height = 0;       // optical centre above the floor [m]
  Pose2 robot_pose;
  Pose2 ptu_in_robot;             // mounting of the PTU's pan axis on the base (see camera_model.hpp)
};

class Localization {
 public:
  virtual ~Localization() = default;
  virtual PoseEstimate pose() const = 0;
};

class Laser {
 public:
  virtual ~Laser() = default;
  virtual LaserScan scan() const = 0;  // the latest scan
};

// Where the camera sits and what it sees, for uTasks that plan views (look-at, wall shots).
struct CameraGeometry {
  int width = 640, height = 480;
  double hfov_wide = 0.785;           // horizontal field of view at zoom 1 [rad]
  double height_above_floor = 1.0;    // optical centre [m]
  Pose2 ptu_in_robot;                 // pan axis on the base
  double hfov(double zoom) const {    // 2 atan(tan(hfov_wide / 2) / zoom)
    return 2 * std::atan(std::tan(hfov_wide / 2) / (zoom > 0 ? zoom : 1));
  }
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual Image capture() = 0;  // render / grab a frame from the current PTU state
  virtual CameraGeometry geometry() const { return {}; }
};

class Bumper {
 public:
  virtual ~Bumper() = default;
  virtual bool pressed() const = 0;
};

class Speaker {
 public:
  virtual ~Speaker() = default;
  virtual void say(const std::string& text) = 0;  // always logged; audible where the driver can
};

}  // namespace actionpool::hal
