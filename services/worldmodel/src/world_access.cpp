#include "actionpool/worldmodel/world_access.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace actionpool::worldmodel {

Result<std::unique_ptr<WorldModelAccess>> WorldModelAccess::open(const std::string& url, WorldModel::Options options) {
  auto m = WorldModel::open(url, std::move(options));
  if (!m.ok()) return m.error();
  return std::make_unique<WorldModelAccess>(std::move(m.value()));
}

WorldModelAccess::WorldModelAccess(WorldModel model) : model_(std::move(model)) {}

hal::ObjectInfo WorldModelAccess::info(const Object& o, double now, const WorldModel::Options& noise) {
  WorldPose w = extrapolate_world(o, now, noise.process_noise, noise.heading_noise);
  hal::ObjectInfo i;
  i.id = o.id;
  i.name = o.name;
  i.cls = o.cls;
  i.pose = hal::ObjectPose{w.pose.x, w.pose.y, w.pose.z, w.pose.g,
                           w.position_cov[0], w.position_cov[4], w.position_cov[8], o.time};
  i.shape = o.shape;
  i.size = o.size;
  i.shape_ratio = o.shape_ratio;
  i.existence = o.existence;
  return i;
}

std::optional<hal::ObjectInfo> WorldModelAccess::object(Id id) const {
  std::lock_guard lk(mutex_);
  auto o = model_.get(id);
  if (!o.ok()) return std::nullopt;
  return info(*o, model_.now(), model_.options());
}

std::vector<hal::ObjectInfo> WorldModelAccess::by_class(std::string_view cls) const {
  std::lock_guard lk(mutex_);
  std::vector<hal::ObjectInfo> out;
  auto r = model_.by_class(cls);
  if (!r.ok()) return out;
  double now = model_.now();
  for (const Object& o : *r) out.push_back(info(o, now, model_.options()));
  return out;
}

proto::Status WorldModelAccess::store_texture(Id id, const hal::Image& image, bool front) {
  std::lock_guard lk(mutex_);
  auto jpeg = encode_jpeg(image, model_.options().max_picture_bytes);
  if (!jpeg.ok()) return proto::with_source(jpeg.error(), "world model: texture of object " + std::to_string(id));
  if (auto e = model_.set_picture(id, front ? PictureSide::Front : PictureSide::Back, *jpeg); !e.ok())
    return proto::with_source(e.error(), "world model: texture of object " + std::to_string(id));
  return {};
}

Result<std::vector<std::uint8_t>> encode_jpeg(const hal::Image& image, std::size_t max_bytes) {
  if (image.width <= 0 || image.height <= 0 ||
      image.bgr.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    return make_error(ErrorCode::InvalidArgument, "image is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                                      " but has " + std::to_string(image.bgr.size()) + " bytes of BGR");
  cv::Mat mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  std::vector<std::uint8_t> out;
  for (int halvings = 0; halvings < 8; ++halvings) {
    for (int quality : {90, 75, 60, 45, 30}) {
      cv::imencode(".jpg", mat, out, {cv::IMWRITE_JPEG_QUALITY, quality});
      if (out.size() <= max_bytes) return out;
    }
    if (mat.cols < 16 || mat.rows < 16) break;
    cv::Mat half;
    cv::resize(mat, half, cv::Size(mat.cols / 2, mat.rows / 2), 0, 0, cv::INTER_AREA);
    mat = half;
  }
  return make_error(ErrorCode::InvalidArgument, "image does not fit in " + std::to_string(max_bytes) + " bytes as JPEG");
}

}  // namespace actionpool::worldmodel
