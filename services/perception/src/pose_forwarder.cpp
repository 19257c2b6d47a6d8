#include "actionpool/perception/pose_forwarder.hpp"

#include <cmath>

#include "actionpool/hal/resource.hpp"

namespace actionpool::perception {

PoseForwarder::PoseForwarder(hal::Localization& localization, ObservationSink& sink, double period)
    : PerceptionAgent("pose_forwarder", period), localization_(localization), sink_(sink) {}

proto::Status PoseForwarder::on_start(double) {
  last_stamp_.reset();  // after a pause, the current estimate is news again
  return {};
}

proto::Status PoseForwarder::on_step(double) {
  const hal::PoseEstimate est = localization_.pose();
  if (last_stamp_ && est.stamp == *last_stamp_) return {};  // nothing new
  for (double c : est.covariance)
    if (!std::isfinite(c)) return error("localisation covariance is not finite at t=" + std::to_string(est.stamp));

  ObjectObservation obs;
  obs.object_id = hal::kRobotId;
  obs.cls = "robot";
  obs.source = name();
  obs.stamp = est.stamp;
  obs.x = est.pose.x;
  obs.y = est.pose.y;
  obs.yaw = est.pose.theta;
  // HAL covariance is over (x, y, theta); the observation's over (x, y, z, yaw).
  constexpr int map[3] = {0, 1, 3};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) obs.set_cov(map[i], map[j], est.covariance[static_cast<std::size_t>(i * 3 + j)]);
  obs.vx = est.velocity.x;
  obs.vy = est.velocity.y;
  obs.omega = est.velocity.theta;
  obs.has_velocity = true;
  obs.evidence = Evidence::Detected;
  obs.existence = 1.0;
  obs.filtered = true;

  auto res = sink_.observe(obs);
  if (!res.ok()) return res.error();
  last_stamp_ = est.stamp;
  ++forwarded_;
  return sink_.flush();
}

}  // namespace actionpool::perception
