#include "actionpool/perception/human_detector.hpp"

#include <cmath>
#include <numbers>

namespace actionpool::perception {

HumanDetectorCore::HumanDetectorCore(HumanDetectorParams params) : p_(params), tracker_(params.tracker) {}

void HumanDetectorCore::process(const hal::LaserScan& scan) {
  const Eigen::Vector2d sensor = sensor_position(scan);
  const double heading = sensor_heading(scan);
  legs_ = detect_legs(segment_scan(scan, p_.segmentation), sensor, p_.legs);
  // A human at p could have been seen if p is in range and in the field of view and the ray
  // towards p did not stop well before it, nor at it.
  auto visible = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - sensor;
    const double range = d.norm();
    if (range >= scan.range_max - p_.occlusion_margin || scan.angle_increment == 0) return false;
    double a = std::atan2(d.y(), d.x()) - heading - scan.angle_min;
    a = std::remainder(a, 2 * std::numbers::pi);
    if (a < 0 && scan.angle_increment > 0) a += 2 * std::numbers::pi;
    const auto i = static_cast<long>(std::lround(a / scan.angle_increment));
    if (i < 0 || i >= static_cast<long>(scan.ranges.size())) return false;
    const double r = scan.ranges[static_cast<std::size_t>(i)];
    if (!std::isfinite(r) || r >= scan.range_max) return true;
    // Something is where the human is, not seen as legs (two legs in one line of sight merge
    // into one wide cluster): no evidence that the human left.
    if (std::abs(r - range) < p_.occlusion_margin) return false;
    return r >= range - p_.occlusion_margin;
  };
  tracker_.update(scan.stamp, legs_, visible, known_static_);
}

LaserHumanDetector::LaserHumanDetector(hal::Laser& laser, ObservationSink& sink, HumanDetectorParams params,
                                       double period)
    : PerceptionAgent("laser_human_detector", period), laser_(laser), sink_(sink), core_(params) {}

proto::Status LaserHumanDetector::on_start(double) {
  // Tracks from before a pause are stale; track ids keep counting so keys never repeat.
  core_.reset();
  last_stamp_.reset();
  return {};
}

ObjectObservation LaserHumanDetector::observation(const HumanTrack& tr, double stamp, bool ended) const {
  ObjectObservation o;
  o.track_key = track_key(tr.id);
  o.cls = "human";
  o.source = name();
  o.stamp = stamp;
  o.x = tr.filter.position().x();
  o.y = tr.filter.position().y();
  o.z = core_.params().human_height / 2;
  const auto& P = tr.filter.covariance();
  o.set_cov(0, 0, P(0, 0));
  o.set_cov(1, 1, P(1, 1));
  o.set_cov(0, 1, P(0, 1));
  o.set_cov(2, 2, 0.1 * 0.1);  // the centre's height is assumed (human_height / 2), not measured
  o.vx = tr.filter.velocity().x();
  o.vy = tr.filter.velocity().y();
  o.has_velocity = true;
  if (o.vx != 0 || o.vy != 0) o.yaw = std::atan2(o.vy, o.vx);  // facing where it walks
  o.evidence = (tr.updated_now && !ended) ? Evidence::Detected
               : (!tr.in_view && !ended) ? Evidence::OutOfView
                                         : Evidence::Missed;
  o.existence = tr.existence;
  o.track_ended = ended;
  o.filtered = true;
  // Confirmed tracks have moved: a detection is as likely from clutter as a moving pair is.
  o.p_detect = core_.params().tracker.p_detect;
  o.p_false_alarm = core_.params().tracker.p_clutter_moving;
  return o;
}

proto::Status LaserHumanDetector::on_step(double) {
  const hal::LaserScan scan = laser_.scan();
  if (last_stamp_ && scan.stamp == *last_stamp_) return {};
  if (scan.ranges.empty()) return {};  // the driver has not scanned yet
  if (!(scan.angle_increment != 0) || !std::isfinite(scan.angle_increment))
    return error("laser scan at t=" + std::to_string(scan.stamp) + " has angle_increment " +
                 std::to_string(scan.angle_increment));
  last_stamp_ = scan.stamp;
  ++scans_;
  core_.process(scan);
  std::optional<proto::Error> first_error;
  auto write = [&](const ObjectObservation& o) {
    auto r = sink_.observe(o);
    if (!r.ok() && !first_error) first_error = r.error();
  };
  for (const auto& tr : core_.tracker().tracks())
    if (tr.confirmed) write(observation(tr, scan.stamp, false));
  for (const auto& tr : core_.tracker().ended())
    if (tr.confirmed) write(observation(tr, scan.stamp, true));
  if (auto e = sink_.flush(); !e.ok() && !first_error) first_error = e.error();
  if (first_error) return *first_error;
  return {};
}

}  // namespace actionpool::perception
