#include "actionpool/perception/kalman_filter.hpp"

#include <Eigen/Dense>

namespace actionpool::perception {

ConstantVelocityKalman::ConstantVelocityKalman(const Eigen::Vector2d& position, double position_var,
                                               double velocity_var) {
  x_ << position, 0, 0;
  P_ = Mat4::Zero();
  P_.diagonal() << position_var, position_var, velocity_var, velocity_var;
}

void ConstantVelocityKalman::predict(double dt, double accel_sigma) {
  if (dt <= 0) return;
  Mat4 F = Mat4::Identity();
  F(0, 2) = F(1, 3) = dt;
  // Discrete white-noise acceleration: Q = G G^T q with G = [dt^2/2, dt]^T per axis.
  const double q = accel_sigma * accel_sigma;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
  Mat4 Q = Mat4::Zero();
  for (int i = 0; i < 2; ++i) {
    Q(i, i) = dt4 / 4 * q;
    Q(i, i + 2) = Q(i + 2, i) = dt3 / 2 * q;
    Q(i + 2, i + 2) = dt2 * q;
  }
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
}

double ConstantVelocityKalman::mahalanobis2(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) const {
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
  const Eigen::Vector2d nu = z - x_.head<2>();
  return nu.dot(S.ldlt().solve(nu));
}

void ConstantVelocityKalman::update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) {
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + R;
  const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S.inverse();
  x_ += K * (z - x_.head<2>());
  // Joseph form keeps P symmetric positive definite.
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1;
  const Mat4 IKH = Mat4::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
}

bool ConstantVelocityKalman::limit_speed(double max_speed) {
  const double v = x_.tail<2>().norm();
  if (v <= max_speed) return false;
  x_.tail<2>() *= max_speed / v;
  return true;
}

}  // namespace actionpool::perception
