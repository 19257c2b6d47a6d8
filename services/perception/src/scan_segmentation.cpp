#include "actionpool/perception/scan_segmentation.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace actionpool::perception {

Eigen::Vector2d sensor_position(const hal::LaserScan& scan) {
  const auto& r = scan.robot_pose;
  const auto& m = scan.sensor_in_robot;
  const double c = std::cos(r.theta), s = std::sin(r.theta);
  return {r.x + c * m.x - s * m.y, r.y + s * m.x + c * m.y};
}

double sensor_heading(const hal::LaserScan& scan) { return scan.robot_pose.theta + scan.sensor_in_robot.theta; }

std::vector<ScanSegment> segment_scan(const hal::LaserScan& scan, const SegmentationParams& params) {
  std::vector<ScanSegment> out;
  const Eigen::Vector2d origin = sensor_position(scan);
  const double heading = sensor_heading(scan);
  ScanSegment cur;
  double prev_range = -1;
  double range_sum = 0;
  auto close = [&] {
    if (static_cast<int>(cur.points.size()) >= std::max(1, params.min_points)) {
      cur.mean_range = range_sum / static_cast<double>(cur.points.size());
      out.push_back(std::move(cur));
    }
    cur = ScanSegment{};
    range_sum = 0;
    prev_range = -1;
  };
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    // Drivers write "no return" as range_max in float: compare with a margin.
    const bool valid = std::isfinite(r) && r >= scan.range_min && r < scan.range_max - 1e-3;
    if (!valid) {  // no return: nothing connects across it
      if (!cur.points.empty()) close();
      continue;
    }
    if (prev_range >= 0 && std::abs(r - prev_range) > params.jump + params.jump_ratio * std::min(r, prev_range))
      close();
    const double a = heading + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    if (cur.points.empty()) cur.first = static_cast<int>(i);
    cur.last = static_cast<int>(i);
    cur.points.emplace_back(origin.x() + r * std::cos(a), origin.y() + r * std::sin(a));
    range_sum += r;
    prev_range = r;
  }
  if (!cur.points.empty()) close();
  return out;
}

CircleFit fit_circle(std::span<const Eigen::Vector2d> pts) {
  CircleFit fit;
  const auto n = static_cast<Eigen::Index>(pts.size());
  if (n < 3) return fit;
  // Kasa: x^2 + y^2 + D x + E y + F = 0, linear least squares on centred coordinates.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(n);
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d q = pts[static_cast<std::size_t>(i)] - mean;
    A(i, 0) = q.x();
    A(i, 1) = q.y();
    A(i, 2) = 1;
    b(i) = -(q.squaredNorm());
  }
  const Eigen::Vector3d sol = A.colPivHouseholderQr().solve(b);
  Eigen::Vector2d c(-sol(0) / 2, -sol(1) / 2);
  double r2 = c.squaredNorm() - sol(2);
  if (!std::isfinite(r2) || r2 <= 0 || !sol.allFinite()) return fit;
  double r = std::sqrt(r2);
  // Gauss-Newton on sum (|p - c| - r)^2: Kasa underestimates r on short, noisy arcs.
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const auto& p : pts) {
      const Eigen::Vector2d d = (p - mean) - c;
      const double dist = d.norm();
      if (dist < 1e-12) continue;
      const Eigen::Vector3d J(-d.x() / dist, -d.y() / dist, -1.0);
      const double res = dist - r;
      JtJ += J * J.transpose();
      Jtr += J * res;
    }
    const Eigen::Vector3d delta = JtJ.ldlt().solve(-Jtr);
    if (!delta.allFinite()) break;
    c += delta.head<2>();
    r += delta(2);
    if (delta.norm() < 1e-9) break;
  }
  if (!(r > 0) || !std::isfinite(r)) return fit;
  double ss = 0;
  for (const auto& p : pts) {
    const double e = ((p - mean) - c).norm() - r;
    ss += e * e;
  }
  fit.centre = c + mean;
  fit.radius = r;
  fit.rms = std::sqrt(ss / static_cast<double>(n));
  fit.ok = true;
  return fit;
}

}  // namespace actionpool::perception
