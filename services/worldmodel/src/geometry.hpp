#pragma once
// Eigen helpers shared by the library's .cpp files (Eigen stays out of the public headers).
#include <Eigen/Dense>
#include <array>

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

}  // namespace actionpool::worldmodel::detail
