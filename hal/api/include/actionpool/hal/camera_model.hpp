#pragma once
// The pinhole model of the PTU camera, defined once for the renderer (hal/sim) and for every user
// of Images (stitching, perception), so that pixels and world points agree exactly.
// Conventions: the camera looks along yaw (about world z, 0 = +x) and pitch (up positive); image x
// to the right, y down. Pixel coordinates are OpenCV's: the centre of pixel (0,0) is (0,0), so the
// principal point is ((width-1)/2, (height-1)/2) and the image spans [-0.5, width-0.5].
#include <array>
#include <optional>

#include "actionpool/hal/sensors.hpp"

namespace actionpool::hal {

using Vec3 = std::array<double, 3>;

struct CameraModel {
  Vec3 position{};          // optical centre, world frame [m]
  double yaw = 0, pitch = 0;
  int width = 640, height = 480;
  double hfov = 0.87;       // horizontal field of view [rad]

  double fx() const;        // focal length in pixels: (width/2) / tan(hfov/2); square pixels
  double cx() const { return (width - 1) / 2.0; }
  double cy() const { return (height - 1) / 2.0; }
  // World -> camera rotation, row-major; rows are the camera's right, down and forward axes.
  std::array<double, 9> rotation() const;
  // Camera coordinates (x right, y down, z forward = depth) of a world point.
  Vec3 to_camera(const Vec3& world) const;
  // 3x4 projection K [R | t], row-major.
  std::array<double, 12> projection() const;
  // Pixel of a world point; nullopt if it is not in front of the camera (depth <= min_depth).
  std::optional<std::array<double, 2>> project(const Vec3& world, double min_depth = 1e-6) const;
  // Unit direction (world frame) of the ray through pixel (u, v).
  Vec3 ray(double u, double v) const;
};

// The camera an Image was taken with: robot pose, PTU mounting, pan/tilt and hfov. The optical
// centre is taken to sit on the pan and tilt axes at `camera_height` (no lever arm).
CameraModel camera_model(const Image& image);

}  // namespace actionpool::hal
