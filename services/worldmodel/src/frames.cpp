#include "actionpool/worldmodel/frames.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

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

namespace {
Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d h;
  h << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return h;
}
Eigen::Matrix3d pinv(const Eigen::Matrix3d& m) { return m.completeOrthogonalDecomposition().pseudoInverse(); }
Pose make_pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& r) {
  Eigen::Vector3d e = euler(r);
  return Pose{p.x(), p.y(), p.z(), e.x(), e.y(), e.z()};
}

// Unknown angles (see kUniformAngleVariance). `axes` are the world axes of the unknown rotations
// of `from`; their part of `cov` is replaced by the uniform-rotation moment of `lever` and the
// angles of `out` they move become unknown.
struct Unknown {
  std::vector<Eigen::Vector3d> axes;
};

Unknown take_unknown(Matrix6d& cov, const Eigen::Matrix3d& rates, int offset) {
  Unknown u;
  for (int k = 0; k < 3; ++k)
    if (cov(offset + k, offset + k) >= kUniformAngleVariance) {
      cov.row(offset + k).setZero();
      cov.col(offset + k).setZero();
      Eigen::Vector3d axis = rates.col(k);
      if (axis.norm() > 1e-12) u.axes.push_back(axis.normalized());
    }
  return u;
}

void sweep(Matrix6d& cov, const Unknown& u, const Eigen::Vector3d& lever) {
  for (const Eigen::Vector3d& axis : u.axes) {
    Eigen::Vector3d q = lever - lever.dot(axis) * axis;  // the arm perpendicular to the axis
    cov.topLeftCorner<3, 3>() += 0.5 * q.squaredNorm() * (Eigen::Matrix3d::Identity() - axis * axis.transpose());
  }
}

void mark_unknown(Matrix6d& cov, const Unknown& u, const Eigen::Matrix3d& out_rates_inv) {
  for (const Eigen::Vector3d& axis : u.axes) {
    Eigen::Vector3d d = out_rates_inv * axis;
    for (int i = 0; i < 3; ++i)
      if (std::abs(d(i)) > 1e-9) {
        cov.row(3 + i).setZero();
        cov.col(3 + i).setZero();
        cov(3 + i, 3 + i) = kUnknownAngleVariance;
      }
  }
}

void cap_angles(Matrix6d& cov) {
  for (int i = 3; i < 6; ++i)
    if (cov(i, i) >= kUniformAngleVariance) {
      cov.row(i).setZero();
      cov.col(i).setZero();
      cov(i, i) = kUnknownAngleVariance;
    }
}
}  // namespace

Matrix6d local_cov(const PoseVariance& v) {
  Matrix6d c = Matrix6d::Zero();
  c.topLeftCorner<3, 3>() = position_cov(v);
  c(3, 3) = v.a;
  c(4, 4) = v.b;
  c(5, 5) = v.g;
  return c;
}

Eigen::Matrix3d euler_rates(const Pose& p) {
  Eigen::Matrix3d rz = Eigen::AngleAxisd(p.g, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix3d ry = Eigen::AngleAxisd(p.b, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d e;
  e.col(0) = rz * ry * Eigen::Vector3d::UnitX();
  e.col(1) = rz * Eigen::Vector3d::UnitY();
  e.col(2) = Eigen::Vector3d::UnitZ();
  return e;
}

// p_w = p_P + R_P p_l, R_w = R_P R_l. With ω the angular perturbation in the parent's parent
// frame, δp_w = δp_P − [R_P p_l]× E_P δθ_P + R_P δp_l and δθ_w = E_w⁻¹ (E_P δθ_P + R_P E_l δθ_l);
// Σ_w = J_P Σ_P J_Pᵀ + J_l Σ_l J_lᵀ.
PoseCov compose(const PoseCov& parent, const Pose& local, const Matrix6d& lc_in) {
  const Pose& pp = parent.pose;
  Eigen::Matrix3d rp = rotation(pp.a, pp.b, pp.g);
  Eigen::Vector3d lever = rp * Eigen::Vector3d(local.x, local.y, local.z);
  PoseCov out;
  out.pose = make_pose(Eigen::Vector3d(pp.x, pp.y, pp.z) + lever, rp * rotation(local.a, local.b, local.g));
  Eigen::Matrix3d ep = euler_rates(pp), el_w = rp * euler_rates(local), ew_inv = pinv(euler_rates(out.pose));

  Matrix6d pc = parent.cov, lc = lc_in;
  Unknown up = take_unknown(pc, ep, 3), ul = take_unknown(lc, el_w, 3);
  Matrix6d jp = Matrix6d::Zero(), jl = Matrix6d::Zero();
  jp.topLeftCorner<3, 3>().setIdentity();
  jp.topRightCorner<3, 3>() = -hat(lever) * ep;
  jp.bottomRightCorner<3, 3>() = ew_inv * ep;
  jl.topLeftCorner<3, 3>() = rp;
  jl.bottomRightCorner<3, 3>() = ew_inv * el_w;
  out.cov = jp * pc * jp.transpose() + jl * lc * jl.transpose();
  sweep(out.cov, up, lever);
  mark_unknown(out.cov, up, ew_inv);
  mark_unknown(out.cov, ul, ew_inv);
  out.cov = 0.5 * (out.cov + out.cov.transpose());
  cap_angles(out.cov);
  return out;
}

// T⁻¹ = (−Rᵀ p, Rᵀ): δq = −Rᵀ δp − Rᵀ [p]× E δθ, δφ = −E_φ⁻¹ Rᵀ E δθ.
PoseCov inverse(const PoseCov& t) {
  const Pose& tp = t.pose;
  Eigen::Matrix3d r = rotation(tp.a, tp.b, tp.g);
  Eigen::Vector3d p(tp.x, tp.y, tp.z);
  PoseCov out;
  out.pose = make_pose(-r.transpose() * p, r.transpose());
  Eigen::Matrix3d e = euler_rates(tp), ei_inv = pinv(euler_rates(out.pose));
  Matrix6d c = t.cov;
  Unknown u = take_unknown(c, e, 3);
  Matrix6d j = Matrix6d::Zero();
  j.topLeftCorner<3, 3>() = -r.transpose();
  j.topRightCorner<3, 3>() = -r.transpose() * hat(p) * e;
  j.bottomRightCorner<3, 3>() = -ei_inv * r.transpose() * e;
  out.cov = j * c * j.transpose();
  Unknown in_out;  // the same rotations, seen in the inverse's frame
  for (const Eigen::Vector3d& axis : u.axes) in_out.axes.push_back(r.transpose() * axis);
  sweep(out.cov, in_out, -r.transpose() * p);
  mark_unknown(out.cov, in_out, ei_inv);
  out.cov = 0.5 * (out.cov + out.cov.transpose());
  cap_angles(out.cov);
  return out;
}

WorldPose to_world_pose(const PoseCov& p) {
  WorldPose w;
  w.pose = p.pose;
  w.position_cov = to_array(p.cov.topLeftCorner<3, 3>());
  w.var_a = p.cov(3, 3);
  w.var_b = p.cov(4, 4);
  w.var_g = p.cov(5, 5);
  return w;
}

PoseCov from_world_pose(const WorldPose& w) {
  PoseCov p;
  p.pose = w.pose;
  p.cov.topLeftCorner<3, 3>() = to_matrix(w.position_cov);
  p.cov(3, 3) = w.var_a;
  p.cov(4, 4) = w.var_b;
  p.cov(5, 5) = w.var_g;
  return p;
}

}  // namespace detail

using namespace detail;

WorldPose world_origin() { return WorldPose{}; }

WorldPose compose(const WorldPose& parent, const Pose& local, const PoseVariance& local_var) {
  return to_world_pose(compose(from_world_pose(parent), local, local_cov(local_var)));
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

WorldPose extrapolate_world(const Object& o, double now, double process_noise, double heading_noise) {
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
  if (heading_noise > 0 && dt > 0) w.var_g = std::min(w.var_g + heading_noise * dt, detail::kUnknownAngleVariance);
  return w;
}

double distance(const Point3& p, const Pose& q) {
  double dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace actionpool::worldmodel
