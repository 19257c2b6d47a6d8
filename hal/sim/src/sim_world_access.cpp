#include "actionpool/sim/sim_world_access.hpp"

#include "actionpool/hal/wall_plane.hpp"

namespace actionpool::sim {

SimWorldAccess::SimWorldAccess(const Simulator& sim) : sim_(sim) {
  const World& w = sim.world();
  for (const auto& s : w.wall_segments) {
    hal::ObjectInfo o;
    o.id = s.id;
    o.name = s.name;
    o.cls = "wall_segment";
    o.existence = 1;
    hal::describe_wall(hal::wall_plane_between(s.a.x, s.a.y, s.b.x, s.b.y, s.bottom, s.top), o);
    objects_[o.id] = o;
  }
  for (const auto& ob : w.objects) {
    hal::ObjectInfo o;
    o.id = ob.id;
    o.name = ob.name;
    o.cls = ob.cls;
    o.shape = ob.shape;
    o.pose.x = ob.x;
    o.pose.y = ob.y;
    o.pose.z = ob.z + ob.height / 2;  // the centre, as the world model stores poses
    o.pose.yaw = ob.yaw;
    o.size = ob.width;
    o.shape_ratio = ob.height / ob.width;
    o.existence = 1;
    objects_[o.id] = o;
  }
  for (const auto& p : w.places) {
    hal::ObjectInfo o;
    o.id = p.id;
    o.name = p.name;
    o.cls = "place";
    o.pose.x = p.x;
    o.pose.y = p.y;
    o.pose.yaw = p.theta;
    o.existence = 1;
    objects_[o.id] = o;
  }
}

std::optional<hal::ObjectInfo> SimWorldAccess::human(hal::Id id) const {
  for (const auto& h : sim_.humans()) {
    if (h.id != id || !h.present) continue;
    hal::ObjectInfo o;
    o.id = h.id;
    o.name = h.name;
    o.cls = "human";
    o.shape = "cylinder";
    o.pose.x = h.body.x;
    o.pose.y = h.body.y;
    o.pose.z = h.height * 0.85;  // the face, where a camera looks
    o.pose.yaw = h.heading;
    o.pose.stamp = sim_.time();
    o.size = h.width;
    o.shape_ratio = h.height / h.width;
    o.existence = 1;
    return o;
  }
  return std::nullopt;
}

hal::ObjectInfo SimWorldAccess::robot() const {
  const auto e = sim_.localization();
  hal::ObjectInfo o;
  o.id = hal::kRobotId;
  o.name = "robot";
  o.cls = "robot";
  o.shape = "cylinder";
  o.pose.x = e.pose.x;
  o.pose.y = e.pose.y;
  o.pose.yaw = e.pose.theta;
  o.pose.var_x = e.covariance[0];
  o.pose.var_y = e.covariance[4];
  o.pose.stamp = e.stamp;
  o.size = 2 * sim_.params().platform.radius;
  o.existence = 1;
  return o;
}

std::optional<hal::ObjectInfo> SimWorldAccess::object(hal::Id id) const {
  if (id == hal::kRobotId) return robot();
  if (auto h = human(id)) return h;
  std::lock_guard lock(mu_);
  auto it = objects_.find(id);
  if (it == objects_.end()) return std::nullopt;
  return it->second;
}

std::vector<hal::ObjectInfo> SimWorldAccess::by_class(std::string_view cls) const {
  std::vector<hal::ObjectInfo> out;
  if (cls == "human") {
    for (const auto& h : sim_.humans())
      if (auto o = human(h.id)) out.push_back(*o);
    return out;
  }
  if (cls == "robot") return {robot()};
  std::lock_guard lock(mu_);
  for (const auto& [id, o] : objects_)
    if (o.cls == cls) out.push_back(o);
  return out;
}

proto::Status SimWorldAccess::store_texture(hal::Id id, const hal::Image& image, bool front) {
  if (!object(id))
    return proto::make_error(proto::ErrorCode::NotFound,
                             "world model: no object " + std::to_string(id) + " to store a texture on", "worldmodel");
  if (image.width <= 0 || image.height <= 0 ||
      image.bgr.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    return proto::make_error(proto::ErrorCode::InvalidArgument,
                             "world model: texture for object " + std::to_string(id) + " is not a " +
                                 std::to_string(image.width) + "x" + std::to_string(image.height) + " BGR image",
                             "worldmodel");
  std::lock_guard lock(mu_);
  textures_[{id, front}] = image;
  return {};
}

void SimWorldAccess::put(const hal::ObjectInfo& info) {
  std::lock_guard lock(mu_);
  objects_[info.id] = info;
}

std::optional<hal::Image> SimWorldAccess::texture(hal::Id id, bool front) const {
  std::lock_guard lock(mu_);
  auto it = textures_.find({id, front});
  if (it == textures_.end()) return std::nullopt;
  return it->second;
}

std::size_t SimWorldAccess::texture_count() const {
  std::lock_guard lock(mu_);
  return textures_.size();
}

}  // namespace actionpool::sim
