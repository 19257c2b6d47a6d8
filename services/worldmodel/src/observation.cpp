#include "actionpool/worldmodel/observation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry.hpp"

namespace actionpool::worldmodel {

using namespace detail;

namespace {
Error invalid(std::string message) { return make_error(ErrorCode::InvalidArgument, "observation: " + std::move(message)); }

Status check_gaussian(const char* what, const Gaussian1& g) {
  if (!std::isfinite(g.mean)) return invalid(std::string(what) + " mean is not a finite number");
  if (!std::isfinite(g.var) || g.var < 0 || g.var > kMaxMagnitude)
    return invalid(std::string(what) + " variance must be a number from 0 to 1e12");
  if (std::fabs(g.mean) > kMaxMagnitude) return invalid(std::string(what) + " mean is outside +-1e12");
  return {};
}
}  // namespace

Status validate(const Observation& o) {
  if (o.object < 0) return invalid("object id " + std::to_string(o.object) + " is negative");
  if (o.object == kWorldId) return invalid("the world (id 0) is the frame itself and cannot be observed");
  if (!std::isfinite(o.time)) return invalid("time is not a finite number");
  if (std::fabs(o.time) > kMaxTime) return invalid("time is outside +-1e11 s (an object's time must stay usable)");
  const auto& s = o.sensor;
  if (!(s.p_detect > 0 && s.p_detect < 1)) return invalid("p_detect must be in (0, 1)");
  if (!(s.p_false_alarm > 0 && s.p_false_alarm < 1)) return invalid("p_false_alarm must be in (0, 1)");
  if (!(s.p_detect > s.p_false_alarm)) return invalid("p_detect must exceed p_false_alarm, else a detection is no evidence");
  if (o.position) {
    const auto& p = o.position->position;
    for (double m : p.mean)
      if (!std::isfinite(m)) return invalid("position is not a finite number");
      else if (std::fabs(m) > kMaxCoordinate) return invalid("position is outside +-1e9 m");
    if (!is_covariance(to_matrix(p.cov))) return invalid("position covariance is not symmetric positive semi-definite");
    if (o.position->frame < 0) return invalid("position frame is not an object id");
  }
  if (o.heading)
    if (auto e = check_gaussian("heading", *o.heading); !e.ok()) return e;
  if (o.size) {
    if (auto e = check_gaussian("size", *o.size); !e.ok()) return e;
    if (o.size->mean < 0) return invalid("size is negative");
  }
  if (o.colour) {
    if (auto e = check_gaussian("colour", *o.colour); !e.ok()) return e;
    if (o.colour->mean < 0 || o.colour->mean > 1) return invalid("colour (hue) must be in [0, 1]");
  }
  if (o.velocity) {
    const auto& v = *o.velocity;
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !std::isfinite(v.g))
      return invalid("velocity is not a finite number");
    if (std::fabs(v.x) > kMaxSpeed || std::fabs(v.y) > kMaxSpeed || std::fabs(v.z) > kMaxSpeed || std::fabs(v.g) > kMaxSpeed)
      return invalid("velocity is outside +-1e4 m/s (rad/s)");
  }
  if (!o.detected && (o.position || o.heading || o.size || o.colour || o.velocity))
    return invalid("a miss (detected = false) carries no measurement");
  return {};
}

Gaussian3 fuse(const Gaussian3& prior, const Gaussian3& measurement) {
  Eigen::Vector3d m1(prior.mean[0], prior.mean[1], prior.mean[2]);
  Eigen::Vector3d m2(measurement.mean[0], measurement.mean[1], measurement.mean[2]);
  Eigen::Matrix3d s1 = to_matrix(prior.cov), s2 = to_matrix(measurement.cov);
  // K = Σ1 (Σ1 + Σ2)⁻¹; the pseudo-inverse keeps a certain prior certain (both variances 0).
  Eigen::Matrix3d k = s1 * (s1 + s2).completeOrthogonalDecomposition().pseudoInverse();
  Gaussian3 out;
  Eigen::Vector3d m = m1 + k * (m2 - m1);
  Eigen::Matrix3d s = (Eigen::Matrix3d::Identity() - k) * s1;
  s = 0.5 * (s + s.transpose());
  out.mean = {m.x(), m.y(), m.z()};
  out.cov = to_array(s);
  return out;
}

Gaussian1 fuse(const Gaussian1& prior, const Gaussian1& measurement) {
  double sum = prior.var + measurement.var;
  if (sum <= 0) return prior;
  // σ² = σ1² σ2² / (σ1² + σ2²),  μ = (μ1 σ2² + μ2 σ1²) / (σ1² + σ2²)
  return Gaussian1{(prior.mean * measurement.var + measurement.mean * prior.var) / sum,
                   prior.var * measurement.var / sum};
}

Gaussian1 fuse_angle(const Gaussian1& prior, const Gaussian1& measurement) {
  Gaussian1 m{prior.mean + wrap_angle(measurement.mean - prior.mean), measurement.var};
  Gaussian1 out = fuse(prior, m);
  out.mean = wrap_angle(out.mean);
  return out;
}

Gaussian1 fuse_hue(const Gaussian1& prior, const Gaussian1& measurement) {
  auto wrap = [](double h) { return h - std::round(h); };  // to [-0.5, 0.5]
  Gaussian1 m{prior.mean + wrap(measurement.mean - prior.mean), measurement.var};
  Gaussian1 out = fuse(prior, m);
  out.mean -= std::floor(out.mean);
  if (out.mean >= 1) out.mean = 0;  // -tiny - floor(-tiny) rounds to 1
  return out;
}

double update_existence(double prior, bool detected, const ExistenceModel& s, double floor) {
  double pd = detected ? s.p_detect : 1 - s.p_detect;
  double pf = detected ? s.p_false_alarm : 1 - s.p_false_alarm;
  double num = pd * prior;
  double den = num + pf * (1 - prior);
  double p = den > 0 ? num / den : prior;
  return std::clamp(p, floor, 1 - floor);
}

}  // namespace actionpool::worldmodel
