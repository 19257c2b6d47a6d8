#include "actionpool/sim/sim_camera.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>

#include "actionpool/hal/wall_plane.hpp"

namespace actionpool::sim {

namespace {
Eigen::Vector3d v3(const hal::Vec3& v) { return {v[0], v[1], v[2]}; }
int px(double metres, double per_m, int lo, int hi) {
  return std::clamp(static_cast<int>(std::lround(metres * per_m)), lo, hi);
}
}  // namespace

SimCamera::SimCamera(const Simulator& sim, double texture_px_per_m) : sim_(sim), px_per_m_(texture_px_per_m) {
  grey_ = cv::Mat(4, 4, CV_8UC3, cv::Scalar(175, 180, 182));
  const World& w = sim.world();
  for (const auto& s : w.wall_segments) {
    cv::Mat tex;
    if (!s.texture_file.empty()) {
      const auto path = w.folder / s.texture_file;
      tex = cv::imread(path.string(), cv::IMREAD_COLOR);
      if (tex.empty()) warnings_.push_back("wall segment " + std::to_string(s.id) + ": cannot read texture " + path.string());
    }
    if (tex.empty())
      tex = generate_wall_texture(s.texture_seed, px(s.width(), px_per_m_, 32, 2048), px(s.height(), px_per_m_, 32, 1024));
    wall_textures_[s.id] = tex;
  }
  for (const auto& o : w.objects) {
    cv::Mat tex;
    if (!o.picture_file.empty()) {
      const auto path = w.folder / o.picture_file;
      tex = cv::imread(path.string(), cv::IMREAD_COLOR);
      if (tex.empty()) warnings_.push_back("object " + std::to_string(o.id) + ": cannot read picture " + path.string());
    }
    if (tex.empty())
      tex = generate_object_picture(o.picture_seed, px(o.width, 2 * px_per_m_, 32, 512), px(o.height, 2 * px_per_m_, 32, 512));
    object_pictures_[o.id] = tex;
  }
  for (const auto& h : w.humans)
    silhouettes_[h.id] = generate_silhouette(h.picture_seed, px(h.width, px_per_m_, 32, 256), px(h.height, px_per_m_, 64, 512));
}

const cv::Mat& SimCamera::wall_texture(long id) const {
  static const cv::Mat empty;
  auto it = wall_textures_.find(id);
  return it == wall_textures_.end() ? empty : it->second;
}

CameraPose SimCamera::pose() const {
  const auto t = sim_.camera_truth();
  CameraPose p;
  p.position = {t.x, t.y, t.z};
  p.yaw = t.yaw;
  p.pitch = t.pitch;
  return p;
}

CameraIntrinsics SimCamera::intrinsics() const {
  const auto& c = sim_.params().camera;
  CameraIntrinsics k;
  k.width = c.width;
  k.height = c.height;
  k.hfov = c.hfov(sim_.ptu().zoom);
  return k;
}

std::vector<TexturedQuad> SimCamera::scene() const {
  const World& w = sim_.world();
  std::vector<TexturedQuad> quads;
  quads.reserve(w.walls.size() + w.wall_segments.size() + w.objects.size() + w.humans.size());
  for (const auto& wall : w.walls) {
    TexturedQuad q;
    q.corners = {Eigen::Vector3d(wall.a.x, wall.a.y, wall.height), Eigen::Vector3d(wall.b.x, wall.b.y, wall.height),
                 Eigen::Vector3d(wall.b.x, wall.b.y, 0), Eigen::Vector3d(wall.a.x, wall.a.y, 0)};
    q.texture = grey_;
    quads.push_back(q);
  }
  for (const auto& s : w.wall_segments) {
    const auto c = hal::wall_plane_between(s.a.x, s.a.y, s.b.x, s.b.y, s.bottom, s.top).corners();
    quads.push_back({{v3(c[0]), v3(c[1]), v3(c[2]), v3(c[3])}, wall_textures_.at(s.id), static_cast<int>(s.id)});
  }
  for (const auto& o : w.objects) {
    // The front face: normal along yaw, at depth/2 from the centre.
    const Vec2 n{std::cos(o.yaw), std::sin(o.yaw)}, right{-n.y, n.x};
    const Vec2 c = Vec2{o.x, o.y} + n * (o.depth / 2);
    const Vec2 l = c - right * (o.width / 2), r = c + right * (o.width / 2);
    const auto pl = hal::wall_plane_between(l.x, l.y, r.x, r.y, o.z, o.z + o.height).corners();
    quads.push_back({{v3(pl[0]), v3(pl[1]), v3(pl[2]), v3(pl[3])}, object_pictures_.at(o.id), static_cast<int>(o.id)});
  }
  const auto cam = sim_.camera_truth();
  const Vec2 cam_right{std::sin(cam.yaw), -std::cos(cam.yaw)};
  for (const auto& h : sim_.humans()) {
    if (!h.present) continue;
    // A billboard that faces the camera: the silhouette is what a camera sees of a person.
    const Vec2 l = h.body - cam_right * (h.width / 2), r = h.body + cam_right * (h.width / 2);
    auto it = silhouettes_.find(h.id);
    if (it == silhouettes_.end()) continue;
    quads.push_back({{Eigen::Vector3d(l.x, l.y, h.height), Eigen::Vector3d(r.x, r.y, h.height), Eigen::Vector3d(r.x, r.y, 0),
                      Eigen::Vector3d(l.x, l.y, 0)},
                     it->second,
                     static_cast<int>(h.id)});
  }
  return quads;
}

hal::Image SimCamera::capture() {
  const CameraPose p = pose();
  const CameraIntrinsics k = intrinsics();
  // Leave out what cannot be seen (behind the camera, or wholly left / right / above / below the
  // view), so the renderer only warps what is in the picture.
  const hal::CameraModel cam = camera_model(p, k);
  const double tx = std::tan(k.hfov / 2) * 1.05, ty = tx * k.height / k.width;
  std::vector<TexturedQuad> visible;
  for (auto& q : scene()) {
    int behind = 0, left = 0, right = 0, up = 0, down = 0;
    for (const auto& c : q.corners) {
      const auto v = cam.to_camera({c.x(), c.y(), c.z()});
      behind += v[2] <= 0.01;
      left += v[0] < -tx * v[2];
      right += v[0] > tx * v[2];
      up += v[1] < -ty * v[2];
      down += v[1] > ty * v[2];
    }
    if (behind == 4 || left == 4 || right == 4 || up == 4 || down == 4) continue;
    visible.push_back(std::move(q));
  }
  cv::Mat img = render_view(visible, p, k);
  hal::Image out;
  out.stamp = sim_.time();
  out.width = img.cols;
  out.height = img.rows;
  out.bgr.resize(img.total() * 3);
  if (img.isContinuous()) std::copy(img.data, img.data + out.bgr.size(), out.bgr.begin());
  else
    for (int r = 0; r < img.rows; ++r) std::copy(img.ptr(r), img.ptr(r) + img.cols * 3, out.bgr.begin() + r * img.cols * 3);
  const auto ptu = sim_.ptu();
  out.pan = ptu.pan;
  out.tilt = ptu.tilt;
  out.zoom = ptu.zoom;
  out.hfov = k.hfov;
  out.camera_height = sim_.params().camera.height_above_floor;
  out.robot_pose = sim_.localization().pose;
  out.ptu_in_robot = {sim_.params().ptu.mount_x, sim_.params().ptu.mount_y, 0};
  return out;
}

}  // namespace actionpool::sim
