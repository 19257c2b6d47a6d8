#pragma once
// Step 4 of thesis Algorithm 3 (Ch. 7.1.2 heuristics): which clusters are human legs seen from
// around knee height — diameter between bounds, a roundish (convex, circle-like) cross-section.
// Pillars are too wide, chair legs too thin, walls too long and flat.
#include <vector>

#include <Eigen/Core>

#include "actionpool/perception/scan_segmentation.hpp"

namespace actionpool::perception {

struct LegHeuristics {
  double min_diameter = 0.07;  // [m] chair legs (3 cm, up to 5.5 cm seen with a ray spacing) are thinner
  double max_diameter = 0.25;
  int min_points = 3;
  double max_rms = 0.02;       // circle-fit residual [m]: roundness
  double min_depth_ratio = 0.1;  // mean arc depth towards the scanner / chord: convex, not flat
};

struct LegCandidate {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // world frame
  double diameter = 0;
  double rms = 0;
  int points = 0;
};

// Why a cluster is not a leg (for tests and tuning); Leg when it is.
enum class LegVerdict { Leg, TooFewPoints, TooThin, TooWide, NotRound, NotConvex };

LegVerdict classify_leg(const ScanSegment& segment, const Eigen::Vector2d& sensor, const LegHeuristics& h,
                        LegCandidate* out = nullptr);
std::vector<LegCandidate> detect_legs(const std::vector<ScanSegment>& segments, const Eigen::Vector2d& sensor,
                                      const LegHeuristics& h = {});

}  // namespace actionpool::perception
