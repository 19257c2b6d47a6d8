#pragma once
// Step 1 of thesis Algorithm 3: cluster the laser hits. A scan is cut wherever consecutive returns
// jump in range (or a ray has no return); each cluster is kept in world coordinates, computed from
// the scan's robot pose and the scanner's mounting. Plus the circle fit the leg heuristics use.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "actionpool/hal/sensors.hpp"

namespace actionpool::perception {

struct SegmentationParams {
  double jump = 0.10;        // [m] a range step larger than jump + jump_ratio * range cuts
  double jump_ratio = 0.02;  // grows the threshold with range (point spacing grows too)
  int min_points = 1;        // smaller clusters are dropped
};

struct ScanSegment {
  std::vector<Eigen::Vector2d> points;  // world frame, scan order
  int first = 0, last = 0;              // ray indices
  double mean_range = 0;
};

// The scanner's position in the world for this scan (robot pose composed with the mounting).
Eigen::Vector2d sensor_position(const hal::LaserScan& scan);
double sensor_heading(const hal::LaserScan& scan);

std::vector<ScanSegment> segment_scan(const hal::LaserScan& scan, const SegmentationParams& params = {});

struct CircleFit {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;
  double rms = 0;   // RMS geometric residual [m]: the roundness measure
  bool ok = false;  // false for fewer than 3 points or collinear points
};

// Algebraic (Kasa) fit refined by Gauss-Newton on the geometric distance.
CircleFit fit_circle(std::span<const Eigen::Vector2d> points);

}  // namespace actionpool::perception
