#include "actionpool/worldmodel/frames.hpp"

#include <cmath>
#include <numbers>

#include "geometry.hpp"

namespace actionpool::worldmodel {
namespace detail {

Eigen::Matrix3d rotation(double a, double b, double g) {
  return (Eigen::AngleAxisd(g, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d euler(const Eigen::Matrix3d& r) {
  double b = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double a = std::atan2(r(2, 1), r(2, 2));
  double g = std::atan2(r(1, 0), r(0, 0));
  if (std::abs(r(2, 0)) > 1 - 1e-12) {  // gimbal lock: put the whole rotation about z into g
    a = 0;
    g = std::atan2(-r(0, 1), r(1, 1));
  }
  return {a, b, g};
}

bool is_covariance(const Eigen::Matrix3d& c) {
  if (!c.allFinite() || !c.isApprox(c.transpose(), 1e-12)) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c, Eigen::EigenvaluesOnly);
  double scale = std::max(1.0, es.eigenvalues().cwiseAbs().maxCoeff());
  return es.eigenvalues().minCoeff() >= -1e-9 * scale;
}

double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);  // [-π, π]
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

}  // namespace detail

using namespace detail;

WorldPose world_origin() { return WorldPose{}; }

WorldPose compose(const WorldPose& parent, const Pose& local, const PoseVariance& local_var) {
  const Pose& pp = parent.pose;
  Eigen::Matrix3d rp = rotation(pp.a, pp.b, pp.g);
  Eigen::Vector3d pl(local.x, local.y, local.z);
  Eigen::Vector3d pw = Eigen::Vector3d(pp.x, pp.y, pp.z) + rp * pl;
  Eigen::Matrix3d rw = rp * rotation(local.a, local.b, local.g);

  // Jacobian of R_P p_l with respect to the parent's angles (a, b, g).
  Eigen::Matrix3d rx = Eigen::AngleAxisd(pp.a, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Matrix3d ry = Eigen::AngleAxisd(pp.b, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d rz = Eigen::AngleAxisd(pp.g, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto hat = [](const Eigen::Vector3d& w) {
    Eigen::Matrix3d h;
    h << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    return h;
  };
  Eigen::Matrix3d j;
  j.col(0) = rz * ry * rx * hat(Eigen::Vector3d::UnitX()) * pl;  // dRx/da = Rx [x]
  j.col(1) = rz * ry * hat(Eigen::Vector3d::UnitY()) * rx * pl;
  j.col(2) = rz * hat(Eigen::Vector3d::UnitZ()) * ry * rx * pl;
  Eigen::Matrix3d sigma_angles = Eigen::Vector3d(parent.var_a, parent.var_b, parent.var_g).asDiagonal();

  Eigen::Matrix3d cov = to_matrix(parent.position_cov) + rp * position_cov(local_var) * rp.transpose() +
                        j * sigma_angles * j.transpose();
  cov = 0.5 * (cov + cov.transpose());

  WorldPose out;
  Eigen::Vector3d e = euler(rw);
  out.pose = Pose{pw.x(), pw.y(), pw.z(), e.x(), e.y(), e.z()};
  out.position_cov = to_array(cov);
  out.var_a = parent.var_a + local_var.a;
  out.var_b = parent.var_b + local_var.b;
  out.var_g = parent.var_g + local_var.g;
  return out;
}

Pose relative_to(const WorldPose& parent, const Pose& world) {
  const Pose& pp = parent.pose;
  Eigen::Matrix3d rp = rotation(pp.a, pp.b, pp.g);
  Eigen::Vector3d pl = rp.transpose() * (Eigen::Vector3d(world.x, world.y, world.z) - Eigen::Vector3d(pp.x, pp.y, pp.z));
  Eigen::Vector3d e = euler(rp.transpose() * rotation(world.a, world.b, world.g));
  return Pose{pl.x(), pl.y(), pl.z(), e.x(), e.y(), e.z()};
}

Pose extrapolate(const Object& o, double now) {
  double dt = now - o.time;
  Pose p = o.place;
  p.x += o.speed.x * dt;
  p.y += o.speed.y * dt;
  p.z += o.speed.z * dt;
  p.g = wrap_angle(p.g + o.speed.g * dt);
  return p;
}

WorldPose extrapolate_world(const Object& o, double now, double process_noise) {
  double dt = now - o.time;
  WorldPose w = o.world;
  // Speeds are in the parent's frame: R_P = R_w R_lᵀ.
  Eigen::Matrix3d rw = rotation(w.pose.a, w.pose.b, w.pose.g);
  Eigen::Matrix3d rp = rw * rotation(o.place.a, o.place.b, o.place.g).transpose();
  Eigen::Vector3d v = rp * Eigen::Vector3d(o.speed.x, o.speed.y, o.speed.z);
  w.pose.x += v.x() * dt;
  w.pose.y += v.y() * dt;
  w.pose.z += v.z() * dt;
  if (o.speed.g != 0) {
    Eigen::Vector3d e = euler(Eigen::AngleAxisd(o.speed.g * dt, rp.col(2)).toRotationMatrix() * rw);
    w.pose.a = e.x();
    w.pose.b = e.y();
    w.pose.g = e.z();
  }
  if (process_noise > 0 && dt > 0)
    for (int i : {0, 4, 8}) w.position_cov[static_cast<std::size_t>(i)] += process_noise * dt;
  return w;
}

double distance(const Point3& p, const Pose& q) {
  double dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace actionpool::worldmodel
