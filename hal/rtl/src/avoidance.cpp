#include "actionpool/rtl/avoidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "actionpool/rtl/vec2.hpp"

namespace actionpool::rtl {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;
}  // namespace

std::string_view to_string(Zone z) {
  switch (z) {
    case Zone::Free: return "free";
    case Zone::Near: return "near";
    case Zone::Close: return "close";
    case Zone::VeryClose: return "very_close";
    case Zone::VeryVeryClose: return "very_very_close";
  }
  return "?";
}

std::string_view to_string(AvoidMode m) {
  switch (m) {
    case AvoidMode::Follow: return "follow";
    case AvoidMode::TurnUntilClear: return "turn_until_clear";
    case AvoidMode::GoAheadLittle: return "go_ahead_little";
    case AvoidMode::BackUp: return "back_up";
    case AvoidMode::TurnAway: return "turn_away";
    case AvoidMode::PanicGoAhead: return "panic_go_ahead";
    case AvoidMode::PanicTurn: return "panic_turn";
    case AvoidMode::PanicTurnGoAhead: return "panic_turn_go_ahead";
    case AvoidMode::PanicWait: return "panic_wait";
  }
  return "?";
}

void PolarMap::build(const hal::LaserScan& scan) {
  range_.fill(kInf);
  const double c = std::cos(scan.sensor_in_robot.theta), s = std::sin(scan.sensor_in_robot.theta);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!(r >= scan.range_min) || r >= scan.range_max) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double sx = r * std::cos(a), sy = r * std::sin(a);
    const double x = scan.sensor_in_robot.x + c * sx - s * sy;
    const double y = scan.sensor_in_robot.y + s * sx + c * sy;
    const double d = std::hypot(x, y), b = std::atan2(y, x);
    int k = static_cast<int>(std::floor((b + M_PI) / (2 * M_PI) * kSectors));
    k = std::clamp(k, 0, kSectors - 1);
    if (d < range_[k]) {
      range_[k] = d;
      bearing_[k] = b;
    }
  }
}

double PolarMap::free_ahead(double phi, double radius, double margin, double horizon) const {
  const double w = radius + margin;
  double best = horizon;
  for (int k = 0; k < kSectors; ++k) {
    const double r = range_[k];
    if (r == kInf) continue;
    const double rel = bearing_[k] - phi;
    const double fwd = r * std::cos(rel), lat = r * std::sin(rel);
    if (fwd <= 0 || std::abs(lat) >= w) continue;
    best = std::min(best, std::max(0.0, fwd - std::sqrt(w * w - lat * lat)));
  }
  return best;
}

double PolarMap::clearance(double phi, double half_angle, double radius) const {
  double best = kInf;
  for (int k = 0; k < kSectors; ++k) {
    if (range_[k] == kInf) continue;
    if (std::abs(wrap_angle(bearing_[k] - phi)) > half_angle) continue;
    best = std::min(best, range_[k] - radius);
  }
  return best;
}

int PolarMap::freer_side(double phi, double cap) const {
  double left = 0, right = 0;
  for (int k = 0; k < kSectors; ++k) {
    const double b = -M_PI + (k + 0.5) * (2 * M_PI / kSectors);
    const double rel = wrap_angle(b - phi);
    if (std::abs(rel) > M_PI / 2) continue;
    const double r = std::min(range_[k], cap);
    (rel > 0 ? left : right) += r;
  }
  return left >= right ? 1 : -1;
}

Avoidance::Avoidance(AvoidanceParams params, DriveLimits limits) : p_(params), lim_(limits) {}

void Avoidance::reset() {
  zone_ = Zone::Free;
  mode_ = AvoidMode::Follow;
  stress_ = 0;
  last_ = -1;
  progress_ = 0;
  last_cmd_ = {};
}

void Avoidance::enter(AvoidMode m, double now) {
  mode_ = m;
  mode_start_ = now;
  progress_ = 0;
}

Twist Avoidance::update(const hal::LaserScan& scan, const Twist& wish, double now, double goal_distance) {
  const double dt = last_ < 0 ? 0.0 : std::max(0.0, now - last_);
  last_ = now;
  // What the previous command did during dt: distance or angle made in the current manoeuvre.
  progress_ += dt * (std::abs(last_cmd_.omega) > 0 && std::abs(last_cmd_.vx) < 1e-9 ? std::abs(last_cmd_.omega)
                                                                                      : std::hypot(last_cmd_.vx, last_cmd_.vy));
  map_.build(scan);
  const double R = lim_.radius;
  const double speed = std::hypot(wish.vx, wish.vy);
  const bool moving = speed > 1e-3;
  const double phi = moving ? std::atan2(wish.vy, wish.vx) : 0.0;
  // An obstacle beyond the goal is no reason to slow down: the robot stops before it.
  const double seen = map_.free_ahead(phi, R, p_.corridor_margin, 5.0);
  const double ahead = seen > goal_distance ? 5.0 : seen;
  const double front = map_.clearance(phi, 90 * kDeg, R);
  free_ahead_ = ahead;

  if (front < p_.very_very_close) zone_ = Zone::VeryVeryClose;
  else if (ahead < p_.very_close) zone_ = Zone::VeryClose;
  else if (ahead < p_.close) zone_ = Zone::Close;
  else if (ahead < p_.near) zone_ = Zone::Near;
  else zone_ = Zone::Free;

  const bool panicking = mode_ == AvoidMode::PanicGoAhead || mode_ == AvoidMode::PanicTurn ||
                         mode_ == AvoidMode::PanicTurnGoAhead || mode_ == AvoidMode::PanicWait;
  Twist out;
  if (panicking) {
    out = panic_step(now, dt);
    last_cmd_ = out;
    return out;
  }
  // Stress: raised while avoiding, lowered when there is free space around the robot.
  const bool avoiding = mode_ != AvoidMode::Follow || (moving && zone_ >= Zone::Close);
  if (avoiding) stress_ += p_.stress_rise * dt;
  else if (zone_ == Zone::Free) stress_ = std::max(0.0, stress_ - p_.stress_fall * dt);
  if (stress_ >= p_.stress_panic) {
    static constexpr AvoidMode kReactions[3] = {AvoidMode::PanicGoAhead, AvoidMode::PanicTurn, AvoidMode::PanicWait};
    enter(kReactions[panics_ % 3], now);
    ++panics_;
    stress_ = 0;
    side_ = map_.freer_side(0.0, p_.near + R);
    out = panic_step(now, 0.0);
    last_cmd_ = out;
    return out;
  }

  const double turn = side_ * p_.turn_speed * lim_.max_omega;
  switch (mode_) {
    case AvoidMode::Follow:
      if (zone_ == Zone::VeryVeryClose) {
        enter(AvoidMode::BackUp, now);
        out = {-p_.backup_speed, 0, 0};
      } else if (moving && zone_ == Zone::VeryClose) {
        enter(AvoidMode::TurnUntilClear, now);
        side_ = map_.freer_side(phi, p_.near + R);
        out = {0, 0, side_ * p_.turn_speed * lim_.max_omega};
      } else if (moving && zone_ == Zone::Close) {
        const double severity = std::clamp((p_.close - ahead) / (p_.close - p_.very_close), 0.0, 1.0);
        const int side = map_.freer_side(phi, p_.near + R);
        out = {wish.vx * p_.close_speed, wish.vy * p_.close_speed, wish.omega};
        if (lim_.holonomic) {  // steer the motion vector away
          const double d = side * severity * 0.8, c = std::cos(d), s = std::sin(d);
          out = {c * out.vx - s * out.vy, s * out.vx + c * out.vy, wish.omega};
        } else {
          out.omega = std::clamp(wish.omega + side * p_.steer_gain * (0.3 + 0.7 * severity), -lim_.max_omega, lim_.max_omega);
        }
      } else if (moving && zone_ == Zone::Near) {
        const double f = p_.min_near_speed + (1 - p_.min_near_speed) * (ahead - p_.close) / (p_.near - p_.close);
        out = {wish.vx * f, wish.vy * f, wish.omega};
      } else {
        out = wish;
      }
      break;
    case AvoidMode::TurnUntilClear:
      if (zone_ == Zone::VeryVeryClose) {
        enter(AvoidMode::BackUp, now);
        out = {-p_.backup_speed, 0, 0};
      } else if (map_.free_ahead(0.0, R, p_.corridor_margin, 5.0) > p_.close) {
        enter(AvoidMode::GoAheadLittle, now);
        out = {p_.close_speed * lim_.max_speed, 0, 0};
      } else {
        out = {0, 0, turn};
      }
      break;
    case AvoidMode::GoAheadLittle:
      if (map_.free_ahead(0.0, R, p_.corridor_margin, 5.0) < p_.very_close) {
        enter(AvoidMode::TurnUntilClear, now);
        out = {0, 0, turn};
      } else if (progress_ >= p_.go_ahead_distance) {
        enter(AvoidMode::Follow, now);
        out = wish;
      } else {
        out = {p_.close_speed * lim_.max_speed, 0, 0};
      }
      break;
    case AvoidMode::BackUp:
      if (progress_ >= p_.backup_distance) {
        side_ = map_.freer_side(0.0, p_.near + R);
        enter(AvoidMode::TurnAway, now);
        out = {0, 0, side_ * p_.turn_speed * lim_.max_omega};
      } else {
        out = {-p_.backup_speed, 0, 0};
      }
      break;
    case AvoidMode::TurnAway:
      if (progress_ >= p_.turn_away_angle) {
        enter(AvoidMode::Follow, now);
        out = {0, 0, 0};
      } else {
        out = {0, 0, turn};
      }
      break;
    default:
      break;
  }
  last_cmd_ = out;
  return out;
}

Twist Avoidance::panic_step(double now, double /*dt*/) {
  const double R = lim_.radius;
  // Even in panic the robot does not drive into what is right in front of it (a human's legs).
  const bool blocked = map_.free_ahead(0.0, R, 0.0, 5.0) < p_.very_very_close;
  const double go = blocked ? 0.0 : p_.panic_speed * lim_.max_speed;
  const double elapsed = now - mode_start_;
  switch (mode_) {
    case AvoidMode::PanicGoAhead:
      if (elapsed >= p_.panic_go_ahead_time) break;
      return {go, 0, 0};
    case AvoidMode::PanicTurn:
      if (progress_ >= p_.panic_turn_angle) {
        enter(AvoidMode::PanicTurnGoAhead, now);
        return {go, 0, 0};
      }
      return {0, 0, side_ * lim_.max_omega};
    case AvoidMode::PanicTurnGoAhead:
      if (elapsed >= p_.panic_turn_go_time) break;
      return {go, 0, 0};
    case AvoidMode::PanicWait:
      if (elapsed >= p_.panic_wait_time) break;
      return {0, 0, 0};
    default:
      break;
  }
  enter(AvoidMode::Follow, now);
  return {0, 0, 0};
}

}  // namespace actionpool::rtl
