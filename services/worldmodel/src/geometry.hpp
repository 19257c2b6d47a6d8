#pragma once
// Eigen helpers shared by the library's .cpp files (Eigen stays out of the public headers).
#include <Eigen/Dense>
#include <array>
#include <numbers>

#include "actionpool/worldmodel/object.hpp"

namespace actionpool::worldmodel::detail {

// thesis Table A.2: Euler angles in (X, Y, Z) order; R = Rz(g) Ry(b) Rx(a).
Eigen::Matrix3d rotation(double a, double b, double g);
// The angles of a rotation matrix in the same convention (b in [-π/2, π/2]).
Eigen::Vector3d euler(const Eigen::Matrix3d& r);

inline Eigen::Matrix3d to_matrix(const std::array<double, 9>& m) {
  Eigen::Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}
inline std::array<double, 9> to_array(const Eigen::Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}
inline Eigen::Matrix3d position_cov(const PoseVariance& v) {
  Eigen::Matrix3d c;
  c << v.x, v.xy, v.xz, v.xy, v.y, v.yz, v.xz, v.yz, v.z;
  return c;
}
// Symmetric with no eigenvalue below -1e-9 of the largest (rounding tolerated).
bool is_covariance(const Eigen::Matrix3d& c);
double wrap_angle(double a);  // to (-π, π]

// ---- full pose covariance (issue 14, point 3) -------------------------------------------------
// A pose with the first-order covariance of (x, y, z, a, b, g), cross terms included. Poses are
// composed with the Jacobian of the whole chain: each level's Jacobian with respect to its parent's
// pose and to its own local pose, so the correlations between position and angles survive.
using Matrix6d = Eigen::Matrix<double, 6, 6>;
struct PoseCov {
  Pose pose;
  Matrix6d cov = Matrix6d::Zero();
};

// Angles. A variance at or above the variance of an angle uniform on the circle (π²/3) says
// nothing more than "unknown" (Table A.2's default 99.9 is far above it); linearising through such
// an angle is meaningless (a lever arm r would get r² · 99.9). An unknown angle is therefore
// treated explicitly: the rotation about that axis is taken as uniform, which puts the child
// anywhere on the circle its lever arm sweeps (position covariance r⊥²/2 in the rotation plane,
// the exact moment of a uniform angle; never more than the lever arm allows), and the angles it
// affects are themselves unknown, stored as kUnknownAngleVariance with no cross terms.
inline constexpr double kUniformAngleVariance = std::numbers::pi * std::numbers::pi / 3;
inline constexpr double kUnknownAngleVariance = 99.9;  // Table A.2: "not known"

// The local pose's covariance (Table A.2 has no position-angle cross terms).
Matrix6d local_cov(const PoseVariance& v);
// E(θ): Euler-angle rates to angular velocity in the frame the pose is given in, for
// R = Rz(g) Ry(b) Rx(a): ω = Rz Ry e_x ȧ + Rz e_y ḃ + e_z ġ.
Eigen::Matrix3d euler_rates(const Pose& p);
// parent ∘ local, local independent of parent.
PoseCov compose(const PoseCov& parent, const Pose& local, const Matrix6d& local_cov);
// T⁻¹ with its covariance.
PoseCov inverse(const PoseCov& t);
WorldPose to_world_pose(const PoseCov& p);
PoseCov from_world_pose(const WorldPose& w);  // the stored marginals, no cross terms

}  // namespace actionpool::worldmodel::detail
