#pragma once
// Constant-velocity Kalman filter on planar position and velocity, state (x, y, vx, vy), driven by
// white acceleration noise (the discrete Wiener-process model, Bar-Shalom et al. §6.3.2).
#include <Eigen/Core>

namespace actionpool::perception {

class ConstantVelocityKalman {
 public:
  using Vec4 = Eigen::Vector4d;
  using Mat4 = Eigen::Matrix4d;

  ConstantVelocityKalman() = default;
  ConstantVelocityKalman(const Eigen::Vector2d& position, double position_var, double velocity_var);

  void predict(double dt, double accel_sigma);
  // Squared Mahalanobis distance of a position measurement with covariance R (the gate).
  double mahalanobis2(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) const;
  void update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R);
  // Caps the speed (the "humans have a maximum velocity" heuristic); true if it had to.
  bool limit_speed(double max_speed);

  const Vec4& state() const { return x_; }
  const Mat4& covariance() const { return P_; }
  Eigen::Vector2d position() const { return x_.head<2>(); }
  Eigen::Vector2d velocity() const { return x_.tail<2>(); }

 private:
  Vec4 x_ = Vec4::Zero();
  Mat4 P_ = Mat4::Identity();
};

}  // namespace actionpool::perception
