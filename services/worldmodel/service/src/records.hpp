#pragma once
// worldmodel::Object <-> wire::wm::ObjectRecord, and a wire observation -> the perception sink's
// ObjectObservation (the same fields, named for the wire).
#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"
#include "actionpool/worldmodel/object.hpp"

namespace actionpool::worldmodel::service {

namespace wire = proto::wire;

inline wire::wm::ObjectRecord to_record(const Object& o) {
  wire::wm::ObjectRecord r;
  r.id = o.id;
  r.name = o.name;
  r.cls = o.cls;
  r.node = o.node;
  r.place = {o.place.x, o.place.y, o.place.z, o.place.a, o.place.b, o.place.g};
  const auto& v = o.place_var;
  r.place_var = {v.x, v.y, v.z, v.a, v.b, v.g, v.xy, v.xz, v.yz};
  r.shape = o.shape;
  r.size = o.size;
  r.size_var = o.size_var;
  r.shape_ratio = o.shape_ratio;
  r.shape_ratio_var = o.shape_ratio_var;
  r.weight = o.weight;
  r.weight_var = o.weight_var;
  r.colour = o.colour;
  r.colour_var = o.colour_var;
  r.speed = {o.speed.x, o.speed.y, o.speed.z, o.speed.g};
  r.time = o.time;
  r.associations = o.associations;
  r.existence = o.existence;
  r.version = o.version;
  const auto& w = o.world;
  r.world = wire::wm::WorldPlace{{w.pose.x, w.pose.y, w.pose.z, w.pose.a, w.pose.b, w.pose.g}, w.position_cov,
                                 w.var_a, w.var_b, w.var_g};
  r.pic_front = o.has_pic_front;
  r.pic_back = o.has_pic_back;
  return r;
}

// The writable fields (version, world and the picture flags are the model's).
inline void assign(Object& o, const wire::wm::ObjectRecord& r) {
  o.name = r.name;
  o.cls = r.cls;
  o.node = r.node;
  o.place = {r.place.x, r.place.y, r.place.z, r.place.a, r.place.b, r.place.g};
  const auto& v = r.place_var;
  o.place_var = {v.x, v.y, v.z, v.a, v.b, v.g, v.xy, v.xz, v.yz};
  o.shape = r.shape;
  o.size = r.size;
  o.size_var = r.size_var;
  o.shape_ratio = r.shape_ratio;
  o.shape_ratio_var = r.shape_ratio_var;
  o.weight = r.weight;
  o.weight_var = r.weight_var;
  o.colour = r.colour;
  o.colour_var = r.colour_var;
  o.speed = {r.speed.x, r.speed.y, r.speed.z, r.speed.g};
  o.time = r.time;
  o.associations = r.associations;
  o.existence = r.existence;
}

inline Object from_record(const wire::wm::ObjectRecord& r) {
  Object o;
  o.id = r.id;
  assign(o, r);
  return o;
}

inline perception::ObjectObservation to_observation(const wire::wm::Observation& w) {
  perception::ObjectObservation o;
  o.object_id = w.object;
  o.track_key = w.track;
  o.cls = w.cls;
  o.name = w.name;
  o.source = w.source;
  o.stamp = w.stamp;
  o.x = w.x;
  o.y = w.y;
  o.z = w.z;
  o.yaw = w.yaw;
  o.covariance = w.covariance;
  if (w.velocity) {
    o.has_velocity = true;
    o.vx = (*w.velocity)[0];
    o.vy = (*w.velocity)[1];
    o.omega = (*w.velocity)[2];
  }
  o.evidence = w.detected ? perception::Evidence::Detected : perception::Evidence::Missed;
  o.existence = w.existence;
  o.p_detect = w.p_detect;
  o.p_false_alarm = w.p_false_alarm;
  o.track_ended = w.track_ended;
  o.filtered = w.filtered;
  return o;
}

}  // namespace actionpool::worldmodel::service
