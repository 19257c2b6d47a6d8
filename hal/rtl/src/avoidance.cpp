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
    case AvoidMode::YieldAside: return "yield_aside";
    case AvoidMode::YieldWait: return "yield_wait";
  }
  return "?";
}

void PolarMap::build(const hal::LaserScan& scan) {
  range_.fill(kInf);
  discs_.clear();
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

double PolarMap::free_ahead(double phi, double radius, double margin, double horizon, double disc_less) const {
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
  last_disc_ = false;
  const double c = std::cos(phi), s = std::sin(phi);
  for (const Disc& d : discs_) {
    if (d.r <= disc_less) continue;
    const double fwd = c * d.x + s * d.y, lat = -s * d.x + c * d.y, wd = w + d.r - disc_less;
    if (fwd <= 0 || std::abs(lat) >= wd) continue;
    const double f = std::max(0.0, fwd - std::sqrt(wd * wd - lat * lat));
    if (f < best) best = f, last_disc_ = true;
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
  blocked_since_ = clear_since_ = -1;
  person_blocks_ = false;
}

namespace {
constexpr double kPersonRadius = 0.2;  // legs and body round a track's centre [m]
}  // namespace

// Scan points farther than map_tolerance from every mapped line, clustered along the scan, are
// people; each cluster continues the nearest track (velocity by exponential smoothing) or starts one.
void Avoidance::track_people(const hal::LaserScan& scan, double now) {
  if (!map_lines_ || scan.stamp == last_scan_stamp_) return;
  const double dt_scan = last_scan_stamp_ < 0 ? 0.0 : scan.stamp - last_scan_stamp_;
  last_scan_stamp_ = scan.stamp;
  const auto& rp = scan.robot_pose;
  const double c = std::cos(rp.theta), s = std::sin(rp.theta);
  const double cs = std::cos(scan.sensor_in_robot.theta), ss = std::sin(scan.sensor_in_robot.theta);
  struct Cluster {
    Vec2 sum{0, 0};
    int n = 0;
    Vec2 first, last;
  };
  std::vector<Cluster> clusters;
  bool open = false;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!(r >= scan.range_min) || r >= scan.range_max || r > 4.0) {
      open = false;
      continue;
    }
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double sx = r * std::cos(a), sy = r * std::sin(a);
    const double x = scan.sensor_in_robot.x + cs * sx - ss * sy, y = scan.sensor_in_robot.y + ss * sx + cs * sy;
    const Vec2 w{rp.x + c * x - s * y, rp.y + s * x + c * y};
    // On the map (a wall or furniture), allowing for the localisation's heading error at range.
    if (r > 3.5 || !map_lines_->free_line(w, w, p_.map_tolerance + 0.03 * r)) {
      open = false;
      continue;
    }
    if (open && distance(clusters.back().last, w) < 0.2) {
      auto& cl = clusters.back();
      cl.sum = cl.sum + w;
      ++cl.n;
      cl.last = w;
    } else {
      clusters.push_back({w, 1, w, w});
      open = true;
    }
  }
  std::vector<char> used(tracks_.size(), 0);
  for (const auto& cl : clusters) {
    if (cl.n < 2 || distance(cl.first, cl.last) > 0.7) continue;  // noise, or a long unmapped thing
    const Vec2 m = cl.sum * (1.0 / cl.n);
    int best = -1;
    double bd = p_.track_gate;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      const auto& t = tracks_[k];
      const double age = now - t.seen;
      const double d = distance(m, {t.x + t.vx * age, t.y + t.vy * age});
      if (!used[k] && d < bd) bd = d, best = static_cast<int>(k);
    }
    if (best < 0) {
      tracks_.push_back({m.x, m.y, 0, 0, now, 1});
      used.push_back(1);
      continue;
    }
    auto& t = tracks_[static_cast<std::size_t>(best)];
    used[static_cast<std::size_t>(best)] = 1;
    const double dt = std::max(dt_scan, now - t.seen);
    if (dt > 1e-6) {
      const double a = t.hits >= 2 ? 0.35 : 1.0;
      double vx = (m.x - t.x) / dt, vy = (m.y - t.y) / dt;
      const double sp = std::hypot(vx, vy);
      if (sp > 2.0) vx *= 2.0 / sp, vy *= 2.0 / sp;
      t.vx += a * (vx - t.vx);
      t.vy += a * (vy - t.vy);
    }
    t.x = m.x;
    t.y = m.y;
    t.seen = now;
    ++t.hits;
  }
  std::erase_if(tracks_, [&](const PersonTrack& t) { return now - t.seen > p_.track_keep; });
}

// Each person as a disc (body + people_margin) where they are now and where they will be over the
// next predict_time seconds, in the robot frame of the newest pose.
void Avoidance::add_people(const hal::LaserScan& scan, double now) {
  const auto& rp = scan.robot_pose;
  const double c = std::cos(rp.theta), s = std::sin(rp.theta);
  const double r = kPersonRadius + p_.people_margin;
  for (const auto& t : tracks_) {
    const double age = std::min(now - t.seen, 1.0);
    const double speed = std::hypot(t.vx, t.vy);
    const bool moving = t.hits >= 3 && speed > 0.15;
    const double horizon = moving ? p_.predict_time : 0.0;
    for (double tau = 0; tau <= horizon + 1e-9; tau += 0.3) {
      const double dx = t.x + (moving ? t.vx * (age + tau) : 0.0) - rp.x;
      const double dy = t.y + (moving ? t.vy * (age + tau) : 0.0) - rp.y;
      map_.add_disc(c * dx + s * dy, -s * dx + c * dy, r);
    }
  }
}

// Translation only where the scanner sees: full speed within (half FOV - 2 guard) of straight
// ahead, none beyond (half FOV - guard). Turning on the spot is always allowed (a disc).
Twist Avoidance::guard_fov(Twist cmd) const {
  const double limit = fov_half_ - p_.fov_guard;
  if (limit >= M_PI - 1e-9) return cmd;
  const double sp = std::hypot(cmd.vx, cmd.vy);
  if (sp < 1e-9) return cmd;
  const double dir = std::abs(std::atan2(cmd.vy, cmd.vx));
  const double k = std::clamp((limit - dir) / std::max(1e-6, p_.fov_guard), 0.0, 1.0);
  cmd.vx *= k;
  cmd.vy *= k;
  return cmd;
}

Twist Avoidance::yield_step(const hal::LaserScan& scan, double now, double dt) {
  const double th = scan.robot_pose.theta, R = lim_.radius;
  const double elapsed = now - mode_start_;
  auto back_to_follow = [&] {
    enter(AvoidMode::Follow, now);
    stress_ = 0;
    blocked_since_ = -1;
    return Twist{};
  };
  if (mode_ == AvoidMode::YieldAside) {
    yield_travel_ += std::abs(last_cmd_.vx) * dt;
    const double e = wrap_angle(yield_heading_ - th);
    const bool done = yield_travel_ >= yield_len_ || elapsed > 10.0;
    if (!done && std::abs(e) > 0.3) return {0, 0, std::copysign(p_.turn_speed * lim_.max_omega, e)};
    if (!done && map_.free_ahead(0.0, R, 0.02, 5.0, p_.people_margin - 0.05) > 0.08)
      return {p_.yield_speed, 0, std::clamp(1.5 * e, -lim_.max_omega, lim_.max_omega)};
    enter(AvoidMode::YieldWait, now);
    clear_since_ = -1;
    return {};
  }
  // YieldWait: until the way on is clear of people for a while (or long enough).
  const double fa = map_.free_ahead(wrap_angle(yield_resume_ - th), R, 0.02, 3.0);
  const bool person = map_.last_was_disc() && fa < 2.5;
  if (person) clear_since_ = -1;
  else if (clear_since_ < 0) clear_since_ = now;
  if ((clear_since_ >= 0 && now - clear_since_ >= p_.yield_clear_time) || elapsed > p_.yield_wait_max) return back_to_follow();
  return {};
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
  // Half the field of view (a scan that covers the full turn less a few beams sees all round).
  fov_half_ = scan.ranges.size() > 1 ? 0.5 * static_cast<double>(scan.ranges.size() - 1) * scan.angle_increment : M_PI;
  if (fov_half_ >= M_PI - 2 * scan.angle_increment) fov_half_ = M_PI + p_.fov_guard;
  track_people(scan, now);
  add_people(scan, now);
  const double R = lim_.radius;
  const double speed = std::hypot(wish.vx, wish.vy);
  const bool moving = speed > 1e-3;
  const double phi = moving ? std::atan2(wish.vy, wish.vx) : 0.0;
  // An obstacle beyond the goal is no reason to slow down: the robot stops before it.
  const double seen = map_.free_ahead(phi, R, p_.corridor_margin, 5.0);
  person_blocks_ = moving && map_.last_was_disc() && seen < p_.close && seen <= goal_distance + kPersonRadius + p_.people_margin;
  const double ahead = seen > goal_distance ? 5.0 : seen;
  // Very very close: something right in front of the motion (not a door jamb beside the robot).
  const double front = map_.clearance(phi, 60 * kDeg, R);
  free_ahead_ = ahead;

  if (front < p_.very_very_close) zone_ = Zone::VeryVeryClose;
  else if (ahead < p_.very_close) zone_ = Zone::VeryClose;
  else if (ahead < p_.close) zone_ = Zone::Close;
  else if (ahead < p_.near) zone_ = Zone::Near;
  else zone_ = Zone::Free;

  const bool panicking = mode_ == AvoidMode::PanicGoAhead || mode_ == AvoidMode::PanicTurn ||
                         mode_ == AvoidMode::PanicTurnGoAhead || mode_ == AvoidMode::PanicWait;
  Twist out;
  if (mode_ == AvoidMode::YieldAside || mode_ == AvoidMode::YieldWait) {
    out = guard_fov(yield_step(scan, now, dt));
    last_cmd_ = out;
    return out;
  }
  // A person in the way: after yield_after seconds (at once if they come towards the robot), step
  // aside to the freer side and let them pass.
  if (person_blocks_ && !panicking) {
    if (blocked_since_ < 0) blocked_since_ = now;
    bool towards = false;
    const auto& rp = scan.robot_pose;
    for (const auto& t : tracks_) {
      const Vec2 to_robot{rp.x - t.x, rp.y - t.y};
      const double d = to_robot.norm();
      if (d < 3.0 && d > 1e-6 && t.hits >= 3 && (t.vx * to_robot.x + t.vy * to_robot.y) / d > 0.3) towards = true;
    }
    if (towards || now - blocked_since_ >= p_.yield_after) {
      // Step aside: of eight directions (turning first is always possible), the free one whose
      // end point is farthest from the people near by (from a walking person's way ahead).
      const Vec2 here{rp.x, rp.y};
      double best = -1, best_dir = 0, best_len = 0;
      // Moving away from someone is allowed inside the margin kept from them: only a small disc
      // round each person (yield_disc_less) blocks a direction.
      const double less = p_.people_margin - 0.05;
      for (int k = 0; k < 8; ++k) {
        const double dir = k * M_PI / 4;
        const double len = std::min(p_.yield_distance, map_.free_ahead(dir, R, 0.02, 2.0, less) - 0.05);
        if (len < 0.25) continue;
        const Vec2 q = here + Vec2{len * std::cos(rp.theta + dir), len * std::sin(rp.theta + dir)};
        double score = len;
        for (const auto& t : tracks_) {
          const Vec2 a{t.x, t.y};
          if (distance(a, here) > 3.0) continue;
          if (distance(a, q) < distance(a, here) - 0.05 && distance(a, here) < R + kPersonRadius + p_.people_margin + 0.3) {
            score = -1;  // towards someone close by
            break;
          }
          const Vec2 b = a + Vec2{t.vx, t.vy} * 3.0;
          score = std::min(score, std::sqrt(point_segment_distance_sq(q, a, b)));
        }
        if (score >= 0 && score > best + 1e-6) best = score, best_dir = dir, best_len = len;
      }
      ++yields_;
      yield_resume_ = wrap_angle(rp.theta + phi);
      yield_travel_ = 0;
      yield_len_ = best_len;
      if (best < 0) {
        enter(AvoidMode::YieldWait, now);
        clear_since_ = -1;
      } else {
        yield_heading_ = wrap_angle(rp.theta + best_dir);
        enter(AvoidMode::YieldAside, now);
      }
      out = guard_fov(yield_step(scan, now, 0.0));
      last_cmd_ = out;
      return out;
    }
  } else {
    blocked_since_ = -1;
  }
  if (panicking) {
    out = guard_fov(panic_step(now, dt));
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
    out = guard_fov(panic_step(now, 0.0));
    last_cmd_ = out;
    return out;
  }
  // Backing up is only for a scanner that sees behind the robot; else turn away on the spot.
  const bool can_back = fov_half_ - p_.fov_guard >= M_PI - 1e-9;
  auto very_very_close = [&]() -> Twist {
    if (can_back) {
      enter(AvoidMode::BackUp, now);
      return {-p_.backup_speed, 0, 0};
    }
    side_ = map_.freer_side(0.0, p_.near + R);
    enter(AvoidMode::TurnAway, now);
    return {0, 0, side_ * p_.turn_speed * lim_.max_omega};
  };

  const double turn = side_ * p_.turn_speed * lim_.max_omega;
  switch (mode_) {
    case AvoidMode::Follow:
      if (zone_ == Zone::VeryVeryClose) {
        out = very_very_close();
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
      if (zone_ == Zone::VeryVeryClose && can_back) {
        out = very_very_close();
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
  out = guard_fov(out);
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
