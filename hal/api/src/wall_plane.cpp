#include "actionpool/hal/wall_plane.hpp"

#include <cmath>

namespace actionpool::hal {

Vec3 WallPlane::normal() const { return {std::cos(yaw), std::sin(yaw), 0.0}; }

Vec3 WallPlane::right() const { return {-std::sin(yaw), std::cos(yaw), 0.0}; }

Vec3 WallPlane::point(double s, double t) const {
  const Vec3 r = right();
  const double along = s - width / 2, up = height / 2 - t;
  return {centre[0] + along * r[0], centre[1] + along * r[1], centre[2] + up};
}

std::array<Vec3, 4> WallPlane::corners() const {
  return {point(0, 0), point(width, 0), point(width, height), point(0, height)};
}

std::optional<WallPlane> wall_plane(const ObjectInfo& object) {
  if (object.shape != "plane" || !(object.size > 0) || !(object.shape_ratio > 0)) return std::nullopt;
  WallPlane w;
  w.centre = {object.pose.x, object.pose.y, object.pose.z};
  w.yaw = object.pose.yaw;
  w.width = object.size;
  w.height = object.size * object.shape_ratio;  // thesis Table A.1: plane extent along Y
  return w;
}

WallPlane wall_plane_between(double left_x, double left_y, double right_x, double right_y, double bottom,
                             double top) {
  WallPlane w;
  const double dx = right_x - left_x, dy = right_y - left_y;
  w.width = std::hypot(dx, dy);
  w.height = top - bottom;
  w.centre = {(left_x + right_x) / 2, (left_y + right_y) / 2, (bottom + top) / 2};
  w.yaw = std::atan2(dy, dx) - M_PI / 2;  // right() = yaw + pi/2 points from the left to the right end
  return w;
}

void describe_wall(const WallPlane& wall, ObjectInfo& object) {
  object.pose.x = wall.centre[0];
  object.pose.y = wall.centre[1];
  object.pose.z = wall.centre[2];
  object.pose.yaw = wall.yaw;
  object.shape = "plane";
  object.size = wall.width;
  object.shape_ratio = wall.width > 0 ? wall.height / wall.width : 0;
}

}  // namespace actionpool::hal
