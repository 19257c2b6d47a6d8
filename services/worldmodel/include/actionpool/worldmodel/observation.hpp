#pragma once
// An observation of one object by a perception agent (thesis §5.5), and how it is fused with
// what the world model holds: the Gaussian product (Kalman update) for pose, size and colour, and
// a binary Bayes filter for existence.
#include <array>
#include <optional>

#include "actionpool/worldmodel/object.hpp"

namespace actionpool::worldmodel {

struct Gaussian1 {
  double mean = 0, var = 0;
};

struct Gaussian3 {
  std::array<double, 3> mean{};
  std::array<double, 9> cov{};  // row-major
};

// A position measured in `frame` (an object id: world, robot, or any other node).
struct PositionMeasurement {
  Gaussian3 position;
  Id frame = kWorldId;
};

// The sensor's detection model: P(detect | exists) and P(detect | does not exist).
struct ExistenceModel {
  double p_detect = 0.9;
  double p_false_alarm = 0.1;
};

struct Observation {
  Id object = 0;
  double time = 0;        // when the evidence was taken [s since 1970]
  bool detected = true;   // false: the object was in view and was not seen (a miss)
  std::optional<PositionMeasurement> position;
  // g, in the position's frame (or the parent's without one): the object is taken as upright in
  // that frame, turned by g about its z axis; in a rolled or pitched frame the heading in the
  // parent's frame is the yaw of that full rotation.
  std::optional<Gaussian1> heading;
  std::optional<Velocity> velocity;  // replaces the stored one; in the same frame as heading
  std::optional<Gaussian1> size;
  std::optional<Gaussian1> colour;
  ExistenceModel sensor;
};

Status validate(const Observation& observation);

// Gaussian product N(μ1, Σ1) · N(μ2, Σ2): K = Σ1 (Σ1 + Σ2)⁻¹, μ = μ1 + K (μ2 − μ1),
// Σ = (I − K) Σ1 (the Kalman update with H = I).
Gaussian3 fuse(const Gaussian3& prior, const Gaussian3& measurement);
Gaussian1 fuse(const Gaussian1& prior, const Gaussian1& measurement);
// The same for an angle: the innovation is wrapped to (−π, π], the result too.
Gaussian1 fuse_angle(const Gaussian1& prior, const Gaussian1& measurement);
// The same for a hue (Table A.2 colour, a circle of period 1: 0 and 1 are both red): the
// innovation is wrapped to (−0.5, 0.5], the result to [0, 1).
Gaussian1 fuse_hue(const Gaussian1& prior, const Gaussian1& measurement);

// Bayes' rule on existence: detected  P' = Pd P / (Pd P + Pfa (1 − P)),
//                          missed    P' = (1 − Pd) P / ((1 − Pd) P + (1 − Pfa)(1 − P)),
// clamped to [floor, 1 − floor] so one more observation can always change the belief.
double update_existence(double prior, bool detected, const ExistenceModel& sensor, double floor = 1e-3);

}  // namespace actionpool::worldmodel
