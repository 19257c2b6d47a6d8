#include "actionpool/utasks/stitching.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "actionpool/hal/camera_model.hpp"

namespace actionpool::utasks {

namespace {

// Homography from wall-texture pixels (pixel centres; s = (u + 0.5) / ppm metres from the left
// edge, t = (v + 0.5) / ppm down from the top) to image pixels; its third row is the depth.
cv::Matx33d wall_to_image(const hal::WallPlane& wall, double ppm, const hal::CameraModel& cam) {
  const auto p = cam.projection();
  const hal::Vec3 r = wall.right();
  const hal::Vec3 a = wall.point(0.5 / ppm, 0.5 / ppm);
  // Columns: d/du = right / ppm, d/dv = down / ppm, origin a.
  const double du[4] = {r[0] / ppm, r[1] / ppm, r[2] / ppm, 0};
  const double dv[4] = {0, 0, -1 / ppm, 0};
  const double o[4] = {a[0], a[1], a[2], 1};
  cv::Matx33d m;
  for (int row = 0; row < 3; ++row) {
    const double* pr = &p[static_cast<std::size_t>(4 * row)];
    m(row, 0) = pr[0] * du[0] + pr[1] * du[1] + pr[2] * du[2] + pr[3] * du[3];
    m(row, 1) = pr[0] * dv[0] + pr[1] * dv[1] + pr[2] * dv[2] + pr[3] * dv[3];
    m(row, 2) = pr[0] * o[0] + pr[1] * o[1] + pr[2] * o[2] + pr[3] * o[3];
  }
  return m;
}

// Feathering weight of each source pixel: a tent that is 1 in the image centre and 0 at the border.
cv::Mat feather(int width, int height) {
  cv::Mat w(height, width, CV_32F);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float fx = std::min(x + 0.5f, width - 0.5f - x) / (width / 2.0f);
      const float fy = std::min(y + 0.5f, height - 0.5f - y) / (height / 2.0f);
      w.at<float>(y, x) = fx * fy;
    }
  return w;
}

bool valid_image(const hal::Image& im) {
  return im.width > 0 && im.height > 0 && im.hfov > 0 &&
         im.bgr.size() == static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3;
}

}  // namespace

WallStitcher::WallStitcher(const hal::WallPlane& wall, double pixels_per_metre)
    : wall_(wall),
      ppm_(pixels_per_metre),
      width_(std::max(1, static_cast<int>(std::lround(wall.width * pixels_per_metre)))),
      height_(std::max(1, static_cast<int>(std::lround(wall.height * pixels_per_metre)))),
      sum_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3, 0.0f),
      weight_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0.0f) {}

bool WallStitcher::add(const hal::Image& image) {
  if (!valid_image(image)) return false;
  const hal::CameraModel cam = hal::camera_model(image);
  const cv::Matx33d m = wall_to_image(wall_, ppm_, cam);
  const cv::Mat src(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  cv::Mat colour, weight;
  const cv::Size size(width_, height_);
  // m maps destination (wall) pixels to source (image) pixels: the inverse map of the warp.
  cv::warpPerspective(src, colour, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
  cv::warpPerspective(feather(image.width, image.height), weight, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  bool seen = false;
  for (int v = 0; v < height_; ++v) {
    const auto* c = colour.ptr<cv::Vec3b>(v);
    const auto* w = weight.ptr<float>(v);
    for (int u = 0; u < width_; ++u) {
      if (w[u] <= 0) continue;
      // Wall points behind the camera map into the image too (projective sign): drop them.
      if (m(2, 0) * u + m(2, 1) * v + m(2, 2) <= 0.05) continue;
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(u);
      for (int ch = 0; ch < 3; ++ch) sum_[3 * i + static_cast<std::size_t>(ch)] += w[u] * c[u][ch];
      weight_[i] += w[u];
      seen = true;
    }
  }
  used_ += seen;
  return seen;
}

StitchResult WallStitcher::result() const {
  StitchResult r;
  r.pixels_per_metre = ppm_;
  r.images_used = used_;
  r.texture.width = width_;
  r.texture.height = height_;
  r.texture.bgr.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3, 0);
  std::size_t covered = 0;
  for (std::size_t i = 0; i < weight_.size(); ++i) {
    if (weight_[i] <= 1e-6f) continue;
    ++covered;
    for (std::size_t ch = 0; ch < 3; ++ch)
      r.texture.bgr[3 * i + ch] = static_cast<std::uint8_t>(std::clamp(sum_[3 * i + ch] / weight_[i] + 0.5f, 0.0f, 255.0f));
  }
  r.coverage = weight_.empty() ? 0 : static_cast<double>(covered) / static_cast<double>(weight_.size());
  return r;
}

double wall_resolution(const hal::WallPlane& wall, const hal::Image& image) {
  if (!valid_image(image)) return 0;
  const hal::CameraModel cam = hal::camera_model(image);
  const hal::Vec3 n = wall.normal();
  const hal::Vec3 ray = cam.ray(cam.cx(), cam.cy());
  const double denom = n[0] * ray[0] + n[1] * ray[1] + n[2] * ray[2];
  double depth = 0;
  if (std::abs(denom) > 1e-9) {
    const double t = (n[0] * (wall.centre[0] - cam.position[0]) + n[1] * (wall.centre[1] - cam.position[1]) +
                      n[2] * (wall.centre[2] - cam.position[2])) / denom;
    depth = t;
  }
  if (!(depth > 0)) depth = cam.to_camera(wall.centre)[2];
  return depth > 0 ? cam.fx() / depth : 0;
}

std::variant<StitchResult, proto::Error> stitch_wall(const hal::WallPlane& wall, const std::vector<const hal::Image*>& images,
                                                     const StitchParams& params) {
  auto bad = [](std::string m) { return proto::Error{std::move(m), proto::Severity::Recoverable, {}}; };
  if (!(wall.width > 0 && wall.height > 0)) return bad("the wall segment has no size");
  double ppm = params.pixels_per_metre;
  if (ppm <= 0)
    for (const auto* im : images) ppm = std::max(ppm, im ? wall_resolution(wall, *im) : 0.0);
  ppm = std::min(ppm, params.max_pixels_per_metre);
  if (!(ppm > 0)) return bad("no image sees the wall");
  WallStitcher st(wall, ppm);
  for (const auto* im : images)
    if (im) st.add(*im);
  StitchResult r = st.result();
  if (r.images_used == 0) return bad("no image sees the wall");
  return r;
}

}  // namespace actionpool::utasks
