#include "actionpool/perception/leg_detector.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace actionpool::perception {

LegVerdict classify_leg(const ScanSegment& seg, const Eigen::Vector2d& sensor, const LegHeuristics& h,
                        LegCandidate* out) {
  const int n = static_cast<int>(seg.points.size());
  if (n < h.min_points) return LegVerdict::TooFewPoints;
  const Eigen::Vector2d a = seg.points.front(), b = seg.points.back();
  const double chord = (b - a).norm();
  // The visible chord of a cylinder is (almost) its diameter; one ray spacing is added because
  // the true edges lie half a spacing beyond the outermost hits on each side.
  const double spacing = chord / std::max(1, n - 1);
  const double width = chord + spacing;
  if (width < h.min_diameter) return LegVerdict::TooThin;
  if (width > h.max_diameter) return LegVerdict::TooWide;

  // Convexity: the arc bulges towards the scanner by a good part of the chord (a half circle's
  // mean depth is pi/8 of its chord; noise on a flat board averages out).
  const Eigen::Vector2d u = (b - a) / std::max(chord, 1e-9);
  Eigen::Vector2d normal(-u.y(), u.x());
  if (normal.dot(sensor - a) < 0) normal = -normal;  // towards the scanner
  double depth = 0;
  for (const auto& p : seg.points) depth += normal.dot(p - a);
  depth /= n;
  if (depth < h.min_depth_ratio * chord) return LegVerdict::NotConvex;

  const CircleFit fit = fit_circle(seg.points);
  double diameter = width;
  Eigen::Vector2d centre;
  if (fit.ok && fit.rms <= h.max_rms && fit.radius <= h.max_diameter && (fit.centre - sensor).norm() > seg.mean_range) {
    centre = fit.centre;
    diameter = std::max(width, std::min(2 * fit.radius, h.max_diameter));
  } else if (fit.ok && fit.rms > h.max_rms) {
    return LegVerdict::NotRound;
  } else {
    // Too few or too noisy points for a stable fit: the centre lies a radius behind the hits.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : seg.points) mean += p;
    mean /= n;
    centre = mean + (mean - sensor).normalized() * (width / 2);
  }
  if (out) *out = LegCandidate{centre, diameter, fit.ok ? fit.rms : 0.0, n};
  return LegVerdict::Leg;
}

std::vector<LegCandidate> detect_legs(const std::vector<ScanSegment>& segments, const Eigen::Vector2d& sensor,
                                      const LegHeuristics& h) {
  std::vector<LegCandidate> legs;
  for (const auto& s : segments) {
    LegCandidate c;
    if (classify_leg(s, sensor, h, &c) == LegVerdict::Leg) legs.push_back(c);
  }
  return legs;
}

}  // namespace actionpool::perception
