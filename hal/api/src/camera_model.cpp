#include "actionpool/hal/camera_model.hpp"

#include <cmath>

namespace actionpool::hal {

double CameraModel::fx() const { return (width / 2.0) / std::tan(hfov / 2.0); }

std::array<double, 9> CameraModel::rotation() const {
  const double cyw = std::cos(yaw), syw = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  // right = (sin yaw, -cos yaw, 0); forward = (cp cos yaw, cp sin yaw, sp); down = forward x right.
  return {syw, -cyw, 0.0,            //
          sp * cyw, sp * syw, -cp,   //
          cp * cyw, cp * syw, sp};
}

Vec3 CameraModel::to_camera(const Vec3& world) const {
  const auto r = rotation();
  const Vec3 d{world[0] - position[0], world[1] - position[1], world[2] - position[2]};
  return {r[0] * d[0] + r[1] * d[1] + r[2] * d[2],  //
          r[3] * d[0] + r[4] * d[1] + r[5] * d[2],  //
          r[6] * d[0] + r[7] * d[1] + r[8] * d[2]};
}

std::array<double, 12> CameraModel::projection() const {
  const auto r = rotation();
  const double f = fx(), u0 = cx(), v0 = cy();
  std::array<double, 12> p{};
  for (int row = 0; row < 3; ++row) {
    const double t = -(r[3 * row] * position[0] + r[3 * row + 1] * position[1] + r[3 * row + 2] * position[2]);
    for (int col = 0; col < 3; ++col) p[4 * row + col] = r[3 * row + col];
    p[4 * row + 3] = t;
  }
  // K = [f 0 u0; 0 f v0; 0 0 1] applied to [R | t].
  for (int col = 0; col < 4; ++col) {
    const double x = p[col], y = p[4 + col], z = p[8 + col];
    p[col] = f * x + u0 * z;
    p[4 + col] = f * y + v0 * z;
  }
  return p;
}

std::optional<std::array<double, 2>> CameraModel::project(const Vec3& world, double min_depth) const {
  const Vec3 c = to_camera(world);
  if (c[2] <= min_depth) return std::nullopt;
  const double f = fx();
  return std::array<double, 2>{cx() + f * c[0] / c[2], cy() + f * c[1] / c[2]};
}

Vec3 CameraModel::ray(double u, double v) const {
  const auto r = rotation();
  const double f = fx();
  const Vec3 c{(u - cx()) / f, (v - cy()) / f, 1.0};
  // Camera -> world is R^T.
  Vec3 w{r[0] * c[0] + r[3] * c[1] + r[6] * c[2],  //
         r[1] * c[0] + r[4] * c[1] + r[7] * c[2],  //
         r[2] * c[0] + r[5] * c[1] + r[8] * c[2]};
  const double n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  for (double& x : w) x /= n;
  return w;
}

CameraModel camera_model(const Image& image) {
  CameraModel m;
  const Pose2& rp = image.robot_pose;
  const Pose2& mount = image.ptu_in_robot;
  const double c = std::cos(rp.theta), s = std::sin(rp.theta);
  m.position = {rp.x + c * mount.x - s * mount.y, rp.y + s * mount.x + c * mount.y, image.camera_height};
  m.yaw = rp.theta + mount.theta + image.pan;
  m.pitch = image.tilt;
  m.width = image.width;
  m.height = image.height;
  m.hfov = image.hfov;
  return m;
}

}  // namespace actionpool::hal
