#include "actionpool/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace actionpool::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double approach(double v, double target, double max_step) {
  return v + std::clamp(target - v, -max_step, max_step);
}

// Distance along the ray o + t d (|d| = 1) to circle (c, r); infinity if missed.
double ray_circle(Vec2 o, Vec2 d, Vec2 c, double r) {
  const Vec2 m = o - c;
  const double b = m.dot(d), cc = m.norm_sq() - r * r;
  if (cc > 0 && b > 0) return kInf;
  const double disc = b * b - cc;
  if (disc < 0) return kInf;
  const double t = -b - std::sqrt(disc);
  return t < 0 ? 0.0 : t;
}
}  // namespace

PlatformParams PlatformParams::rolloottori() {
  PlatformParams p;  // Table 6.1: differential drive, 0.42 m wide, ~20 kg
  p.kind = PlatformKind::Differential;
  p.radius = 0.23;
  p.max_speed = 0.45;
  p.max_omega = 1.2;
  p.max_accel = 0.8;
  p.max_alpha = 3.0;
  return p;
}

PlatformParams PlatformParams::mary() {
  PlatformParams p;  // Table 6.1: omni-directional (mecanum wheels), ~0.6 m wide, ~150 kg
  p.kind = PlatformKind::Omni;
  p.radius = 0.36;
  p.max_speed = 0.5;
  p.max_lateral = 0.4;
  p.max_omega = 0.9;
  p.max_accel = 0.5;
  p.max_alpha = 1.5;
  p.odo_trans_noise = 0.03;  // mecanum wheels slip more
  p.odo_rot_noise = 0.05;
  return p;
}

double CameraParams::hfov(double zoom) const {
  return 2.0 * std::atan(std::tan(hfov_wide / 2.0) / std::max(1.0, zoom));
}

HumanState human_at(const HumanScript& h, double t) {
  HumanState s;
  s.id = h.id;
  s.name = h.name;
  s.leg_radius = h.leg_radius;
  s.height = h.height;
  s.width = h.width;
  s.picture_seed = h.picture_seed;
  if (h.waypoints.empty() || t < h.start_time) return s;
  const auto& w = h.waypoints;
  const std::size_t n = w.size();
  double heading = n > 1 ? std::atan2(w[1].p.y - w[0].p.y, w[1].p.x - w[0].p.x) : 0.0;
  double tau = t - h.start_time;
  double walked = 0;  // distance walked in the current leg, for the gait
  Vec2 body = w[0].p;
  double speed = 0;
  bool placed = false;
  // Phase 0: standing at waypoint 0 for its pause; then legs i -> i+1 (loop: n -> 0 as well).
  if (tau < w[0].pause) {
    placed = true;
  } else {
    tau -= w[0].pause;
    const std::size_t legs = h.loop ? n : n - 1;
    double cycle = 0;
    for (std::size_t i = 0; i < legs; ++i) {
      const auto& to = w[(i + 1) % n];
      cycle += distance(w[i].p, to.p) / to.speed + to.pause;
    }
    if (h.loop && cycle > 0) tau = std::fmod(tau, cycle);
    for (std::size_t i = 0; i < legs && !placed; ++i) {
      const auto& from = w[i];
      const auto& to = w[(i + 1) % n];
      const double len = distance(from.p, to.p);
      const double walk = len / to.speed;
      if (len > 1e-9) heading = std::atan2(to.p.y - from.p.y, to.p.x - from.p.x);
      if (tau < walk) {
        walked = tau * to.speed;
        body = from.p + (to.p - from.p) * (walked / len);
        speed = to.speed;
        placed = true;
      } else if (tau < walk + to.pause) {
        body = to.p;
        placed = true;
      } else {
        tau -= walk + to.pause;
      }
    }
    if (!placed) {  // past the end of a non-looping script
      if (!h.stay) return s;
      body = w[n - 1].p;
    }
  }
  s.present = true;
  s.body = body;
  s.heading = heading;
  s.speed = speed;
  // Legs side by side across the heading; while walking they swing along it, out of phase.
  const Vec2 fwd{std::cos(heading), std::sin(heading)}, left{-fwd.y, fwd.x};
  const double swing = speed > 0 ? 0.18 * std::sin(2 * M_PI * walked / 1.2) : 0.0;
  s.legs[0] = body + left * (h.leg_spacing / 2) + fwd * swing;
  s.legs[1] = body - left * (h.leg_spacing / 2) - fwd * swing;
  return s;
}

Simulator::Simulator(World world, SimParams params, hal::EventLoop& loop)
    : world_(std::move(world)), params_(params), loop_(loop), rng_(params.seed) {
  static_segments_ = world_.obstacle_segments();
  map_ = rtl::LineMap(static_segments_, params_.platform.radius + 0.2);
  pose_ = params_.start;
  odom_ = pose_;
  time_ = t0_ = loop_.now();
  last_human_update_ = time_;
  next_scan_ = time_;
  update_humans();
  scan_ = scan_now();
}

Simulator::~Simulator() { stop(); }

void Simulator::start() {
  if (timer_) return;
  t0_ = loop_.now() - static_cast<double>(steps_) * params_.step;
  schedule_next();
}

void Simulator::stop() {
  if (!timer_) return;
  loop_.cancel(timer_);
  timer_ = 0;
}

void Simulator::schedule_next() {
  // Absolute times (t0 + k step) so a scaled RealLoop cannot accumulate drift.
  timer_ = loop_.call_at(t0_ + static_cast<double>(steps_ + 1) * params_.step, [this] {
    timer_ = 0;
    step_once();
    if (!timer_) schedule_next();
  });
}

double Simulator::gauss(double sigma) {
  if (sigma <= 0) return 0.0;
  std::normal_distribution<double> d(0.0, sigma);
  return d(rng_);
}

void Simulator::update_humans() {
  const std::size_t n = world_.humans.size();
  if (human_clock_.size() != n) human_clock_.assign(n, time_);
  const Vec2 robot{pose_.x, pose_.y};
  humans_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& h = world_.humans[i];
    const double dt = std::max(0.0, time_ - last_human_update_);
    HumanState next = human_at(h, human_clock_[i] + dt);
    // A walking human whose next step would bring a leg within 0.15 m of the robot, ahead of them,
    // waits instead (people do not walk into robots).
    bool blocked = false;
    if (next.present && next.speed > 0) {
      const Vec2 fwd{std::cos(next.heading), std::sin(next.heading)};
      const Vec2 to_robot = robot - next.body;
      const double ahead = to_robot.dot(fwd);
      for (const auto& l : next.legs)
        blocked = blocked || (ahead > 0 && distance(l, robot) - h.leg_radius - params_.platform.radius < 0.15);
    }
    if (blocked && humans_[i].present) continue;  // keep the previous state and clock
    human_clock_[i] += dt;
    humans_[i] = next;
  }
  last_human_update_ = time_;
}

double Simulator::clearance_at(Vec2 p) const {
  double best = kInf;
  for (const auto& s : static_segments_) best = std::min(best, rtl::point_segment_distance_sq(p, s.a, s.b));
  best = std::sqrt(best);
  for (const auto& h : humans_) {
    if (!h.present) continue;
    for (const auto& l : h.legs) best = std::min(best, distance(p, l) - h.leg_radius);
  }
  return best - params_.platform.radius;
}

void Simulator::command_velocity(double vx, double vy, double omega) {
  const auto& p = params_.platform;
  cmd_.x = std::clamp(vx, -p.max_speed, p.max_speed);
  cmd_.y = p.kind == PlatformKind::Omni ? std::clamp(vy, -p.max_lateral, p.max_lateral) : 0.0;
  cmd_.theta = std::clamp(omega, -p.max_omega, p.max_omega);
}

void Simulator::command_ptu(double pan, double tilt, double zoom) {
  const auto& p = params_.ptu;
  ptu_target_ = {std::clamp(pan, p.pan_min, p.pan_max), std::clamp(tilt, p.tilt_min, p.tilt_max),
                 std::clamp(zoom, p.zoom_min, p.zoom_max)};
}

void Simulator::set_pose(hal::Pose2 pose) {
  pose_ = odom_ = pose;
  vel_ = cmd_ = {};
  loc_err_ = {};
  scan_ = scan_now();
}

void Simulator::move_robot(double dt) {
  const auto& p = params_.platform;
  vel_.x = approach(vel_.x, cmd_.x, p.max_accel * dt);
  vel_.y = p.kind == PlatformKind::Omni ? approach(vel_.y, cmd_.y, p.max_accel * dt) : 0.0;
  vel_.theta = approach(vel_.theta, cmd_.theta, p.max_alpha * dt);
  // Integrate at the mid-step heading.
  const double th = pose_.theta + 0.5 * vel_.theta * dt;
  const double c = std::cos(th), s = std::sin(th);
  const double dx = (c * vel_.x - s * vel_.y) * dt, dy = (s * vel_.x + c * vel_.y) * dt;
  const Vec2 here{pose_.x, pose_.y}, there{pose_.x + dx, pose_.y + dy};
  const double clear_here = clearance_at(here);
  const double clear_there = clearance_at(there);
  bool blocked = false;
  if (clear_there < 0 && clear_there < clear_here) {  // the bumper stops motion into an obstacle
    blocked = true;
    vel_.x = vel_.y = 0;
  } else {
    pose_.x = there.x;
    pose_.y = there.y;
  }
  pose_.theta = rtl::wrap_angle(pose_.theta + vel_.theta * dt);
  const double clear_now = blocked ? clear_here : clear_there;
  const bool contact = blocked || clear_now < 0.002;
  if (contact && !contact_) ++collisions_;
  contact_ = contact;
  min_clearance_ = std::min(min_clearance_, clear_now);
  {
    double st = 1e18;
    for (const auto& sg : static_segments_) st = std::min(st, rtl::point_segment_distance_sq({pose_.x, pose_.y}, sg.a, sg.b));
    min_static_clearance_ = std::min(min_static_clearance_, std::sqrt(st) - p.radius);
  }
  for (const auto& h : humans_) {
    if (!h.present) continue;
    for (const auto& l : h.legs)
      min_human_clearance_ = std::min(min_human_clearance_, distance({pose_.x, pose_.y}, l) - h.leg_radius - p.radius);
  }
  // Odometry: the true displacement with multiplicative slip noise, integrated in its own frame.
  if (!blocked) {
    const double ds = std::hypot(dx, dy), dth = vel_.theta * dt;
    const double ds_n = ds * (1 + gauss(p.odo_trans_noise)), dth_n = dth * (1 + gauss(p.odo_rot_noise));
    const double dir = std::atan2(dy, dx) - pose_.theta + odom_.theta;  // direction relative to odom heading
    if (ds > 0) {
      odom_.x += ds_n * std::cos(dir);
      odom_.y += ds_n * std::sin(dir);
    }
    odom_.theta = rtl::wrap_angle(odom_.theta + dth_n);
  } else {
    odom_.theta = rtl::wrap_angle(odom_.theta + vel_.theta * dt * (1 + gauss(p.odo_rot_noise)));
  }
  // Localisation error: an Ornstein-Uhlenbeck process with the configured stationary spread.
  const double a = dt / p.loc_tau, k = std::sqrt(2 * a);
  loc_err_.x += -a * loc_err_.x + p.loc_sigma_xy * k * gauss(1.0);
  loc_err_.y += -a * loc_err_.y + p.loc_sigma_xy * k * gauss(1.0);
  loc_err_.theta += -a * loc_err_.theta + p.loc_sigma_theta * k * gauss(1.0);
}

void Simulator::step_once() {
  const double dt = params_.step;
  ++steps_;
  time_ = t0_ + static_cast<double>(steps_) * dt;
  update_humans();
  move_robot(dt);
  const auto& q = params_.ptu;
  ptu_.pan = approach(ptu_.pan, ptu_target_.pan, q.pan_rate * dt);
  ptu_.tilt = approach(ptu_.tilt, ptu_target_.tilt, q.tilt_rate * dt);
  ptu_.zoom = approach(ptu_.zoom, ptu_target_.zoom, q.zoom_rate * dt);
  if (time_ + 1e-9 >= next_scan_) {
    scan_ = scan_now();
    next_scan_ += 1.0 / params_.laser.rate_hz;
    if (next_scan_ < time_) next_scan_ = time_ + 1.0 / params_.laser.rate_hz;
  }
  for (auto& f : step_hooks_) f();
}

hal::PoseEstimate Simulator::localization() const {
  hal::PoseEstimate e;
  e.stamp = time_;
  e.pose = {pose_.x + loc_err_.x, pose_.y + loc_err_.y, rtl::wrap_angle(pose_.theta + loc_err_.theta)};
  const auto& p = params_.platform;
  e.covariance = {p.loc_sigma_xy * p.loc_sigma_xy, 0, 0, 0, p.loc_sigma_xy * p.loc_sigma_xy, 0, 0, 0,
                  p.loc_sigma_theta * p.loc_sigma_theta};
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  e.velocity = {c * vel_.x - s * vel_.y, s * vel_.x + c * vel_.y, vel_.theta};
  return e;
}

hal::LaserScan Simulator::scan_now() {
  const auto& L = params_.laser;
  hal::LaserScan sc;
  sc.stamp = time_;
  sc.range_min = L.range_min;
  sc.range_max = L.range_max;
  const int n = static_cast<int>(std::floor(L.fov / L.resolution + 1e-9)) + 1;
  sc.angle_min = -L.resolution * (n - 1) / 2.0;
  sc.angle_increment = L.resolution;
  sc.sensor_in_robot = L.mount;
  sc.robot_pose = localization().pose;
  sc.ranges.resize(static_cast<std::size_t>(n));
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  const Vec2 o{pose_.x + c * L.mount.x - s * L.mount.y, pose_.y + s * L.mount.x + c * L.mount.y};
  const double base = pose_.theta + L.mount.theta;
  // Legs that can be hit at all (within range): a short list per scan.
  std::vector<std::pair<Vec2, double>> legs;
  for (const auto& h : humans_) {
    if (!h.present) continue;
    for (const auto& l : h.legs)
      if (distance(o, l) < L.range_max + h.leg_radius) legs.push_back({l, h.leg_radius});
  }
  for (int i = 0; i < n; ++i) {
    const double a = base + sc.angle_min + i * L.resolution;
    const Vec2 d{std::cos(a), std::sin(a)};
    double r = map_.ray_cast(o, d, L.range_max);
    for (const auto& [lc, lr] : legs) r = std::min(r, ray_circle(o, d, lc, lr));
    if (r < L.range_max) {
      r = std::max(L.range_min, r + gauss(L.noise));
      if (r >= L.range_max) r = L.range_max;
    }
    sc.ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  return sc;
}

Simulator::CameraPoseTruth Simulator::camera_truth() const {
  const auto& q = params_.ptu;
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  CameraPoseTruth t;
  t.x = pose_.x + c * q.mount_x - s * q.mount_y;
  t.y = pose_.y + s * q.mount_x + c * q.mount_y;
  t.z = params_.camera.height_above_floor;
  t.yaw = rtl::wrap_angle(pose_.theta + ptu_.pan);
  t.pitch = ptu_.tilt;
  t.hfov = params_.camera.hfov(ptu_.zoom);
  return t;
}

}  // namespace actionpool::sim
