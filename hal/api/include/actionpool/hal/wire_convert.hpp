#pragma once
// hal/api types <-> their wire records (proto/wire/hal.hpp, common.hpp), one place for both ends:
// the hal service encodes what its Robot says, a pool decodes it into the same hal types.
#include "actionpool/hal/resource.hpp"
#include "actionpool/hal/sensors.hpp"
#include "actionpool/proto/wire/common.hpp"
#include "actionpool/proto/wire/hal.hpp"

namespace actionpool::hal {

inline Target to_target(const proto::wire::TargetSpec& t) { return Target{t.object, t.location, t.sigma}; }
inline proto::wire::TargetSpec to_wire(const Target& t) { return {t.object_id, t.location, t.sigma}; }

inline ResourceState to_state(const proto::wire::hal::ResourceState& s) { return {s.pose, s.variance, s.stamp}; }
inline proto::wire::hal::ResourceState to_wire(const std::string& resource, const ResourceState& s) {
  return {resource, s.pose, s.variance, s.stamp};
}

inline proto::wire::hal::EstimateInfo to_wire(const Estimate& e) { return {e.time, e.variance, e.reachable}; }
inline Estimate to_estimate(const proto::wire::hal::EstimateInfo& e) { return {e.time, e.variance, e.reachable}; }

inline proto::wire::Pose2D to_wire(const Pose2& p) { return {p.x, p.y, p.theta}; }
inline Pose2 to_pose(const proto::wire::Pose2D& p) { return {p.x, p.y, p.theta}; }

inline proto::wire::hal::PoseEstimate to_wire(const PoseEstimate& p) {
  return {p.stamp, to_wire(p.pose), p.covariance, to_wire(p.velocity)};
}

// The ranges go in the binary frame (float32, little-endian on every platform we build for).
inline proto::wire::hal::LaserScan to_wire(const LaserScan& s) {
  proto::wire::hal::LaserScan w;
  w.stamp = s.stamp;
  w.angle_min = s.angle_min;
  w.angle_increment = s.angle_increment;
  w.range_min = s.range_min;
  w.range_max = s.range_max;
  w.count = s.ranges.size();
  w.sensor_in_robot = to_wire(s.sensor_in_robot);
  w.robot_pose = to_wire(s.robot_pose);
  return w;
}

// The BGR bytes go in the binary frame.
inline proto::wire::hal::ImageInfo to_wire(const Image& i) {
  proto::wire::hal::ImageInfo w;
  w.stamp = i.stamp;
  w.width = i.width;
  w.height = i.height;
  w.pan = i.pan;
  w.tilt = i.tilt;
  w.zoom = i.zoom;
  w.hfov = i.hfov;
  w.camera_height = i.camera_height;
  w.robot_pose = to_wire(i.robot_pose);
  w.ptu_in_robot = to_wire(i.ptu_in_robot);
  return w;
}

}  // namespace actionpool::hal
