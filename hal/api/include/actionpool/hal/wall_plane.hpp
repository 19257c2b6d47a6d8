#pragma once
// A wall segment as the world model stores it and uTasks read it (thesis Table A.1, shape "plane"):
// size = width w along the wall, shape_ratio = h / w (the extent across is shape_ratio * size),
// pose (x, y, z) = centre of the rectangle, yaw = direction of its front normal (the side the
// texture faces, from which the robot photographs it). Seen from the front, texture x runs from
// the left end to the right end (direction yaw + pi/2) and texture y downwards.
#include <array>
#include <optional>

#include "actionpool/hal/camera_model.hpp"
#include "actionpool/hal/robot.hpp"

namespace actionpool::hal {

struct WallPlane {
  Vec3 centre{};
  double yaw = 0;            // front normal
  double width = 0, height = 0;

  Vec3 normal() const;       // unit front normal
  Vec3 right() const;        // unit vector along the wall, left end -> right end seen from the front
  // World point at wall coordinates (s, t): s metres from the left edge, t metres down from the top.
  Vec3 point(double s, double t) const;
  // Corners in texture order: top-left, top-right, bottom-right, bottom-left (seen from the front).
  std::array<Vec3, 4> corners() const;
};

// nullopt unless the object is a plane with positive size and shape_ratio.
std::optional<WallPlane> wall_plane(const ObjectInfo& object);
// The wall between its two ends as seen from the front (left end first), from bottom to top.
WallPlane wall_plane_between(double left_x, double left_y, double right_x, double right_y, double bottom, double top);
// Fill an ObjectInfo's pose, shape, size and shape_ratio from a wall plane (drivers, tests).
void describe_wall(const WallPlane& wall, ObjectInfo& object);

}  // namespace actionpool::hal
