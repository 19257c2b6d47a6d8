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

WallStitcher::WallStitcher(const hal::WallPlane& wall, double pixels_per_metre, const StitchParams& params)
    : wall_(wall),
      ppm_(pixels_per_metre),
      params_(params),
      width_(std::max(1, static_cast<int>(std::lround(wall.width * pixels_per_metre)))),
      height_(std::max(1, static_cast<int>(std::lround(wall.height * pixels_per_metre)))),
      sum_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3, 0.0f),
      weight_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0.0f) {}

namespace {

struct Rectified {
  cv::Mat colour;  // CV_8UC3, texture size
  cv::Mat weight;  // CV_32F, 0 where the image does not see the wall
};

Rectified rectify(const cv::Mat& src, const cv::Mat& feather_w, const cv::Matx33d& m, cv::Size size) {
  Rectified r;
  // m maps destination (wall) pixels to source (image) pixels: the inverse map of the warp.
  cv::warpPerspective(src, r.colour, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
  cv::warpPerspective(feather_w, r.weight, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT,
                      cv::Scalar(0));
  // Wall points behind the camera map into the image too (projective sign): drop them.
  for (int v = 0; v < size.height; ++v) {
    auto* w = r.weight.ptr<float>(v);
    for (int u = 0; u < size.width; ++u)
      if (w[u] > 0 && m(2, 0) * u + m(2, 1) * v + m(2, 2) <= 0.05) w[u] = 0;
  }
  return r;
}

}  // namespace

bool WallStitcher::add(const hal::Image& image) {
  if (!valid_image(image)) return false;
  const hal::CameraModel cam = hal::camera_model(image);
  const cv::Matx33d m = wall_to_image(wall_, ppm_, cam);
  const cv::Mat src(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  const cv::Mat fw = feather(image.width, image.height);
  const cv::Size size(width_, height_);
  Rectified r = rectify(src, fw, m, size);

  std::array<double, 2> shift{0, 0};
  if (params_.register_overlaps && used_ > 0) {
    // Overlap with the mosaic so far; phase correlation of the two there gives the translation
    // that the pose error of this image caused on the wall.
    const cv::Mat mosaic_w(height_, width_, CV_32F, weight_.data());
    cv::Mat overlap = (mosaic_w > 1e-3f) & (r.weight > 0.05f);
    const cv::Rect box = cv::boundingRect(overlap);
    if (box.width >= 32 && box.height >= 32 && cv::countNonZero(overlap) > 1500) {
      cv::Mat a(box.size(), CV_32F), b(box.size(), CV_32F);
      double mean_a = 0, mean_b = 0;
      int n = 0;
      for (int v = 0; v < box.height; ++v)
        for (int u = 0; u < box.width; ++u) {
          const int x = box.x + u, y = box.y + v;
          const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
          const float wsum = weight_[i];
          const cv::Vec3b c = r.colour.at<cv::Vec3b>(y, x);
          a.at<float>(v, u) = wsum > 1e-3f ? (0.114f * sum_[3 * i] + 0.587f * sum_[3 * i + 1] + 0.299f * sum_[3 * i + 2]) / wsum : 0;
          b.at<float>(v, u) = 0.114f * c[0] + 0.587f * c[1] + 0.299f * c[2];
          if (overlap.at<uchar>(y, x)) mean_a += a.at<float>(v, u), mean_b += b.at<float>(v, u), ++n;
        }
      mean_a /= n, mean_b /= n;
      // Outside the overlap both are flat (their mean), so only shared structure correlates.
      for (int v = 0; v < box.height; ++v)
        for (int u = 0; u < box.width; ++u)
          if (!overlap.at<uchar>(box.y + v, box.x + u)) {
            a.at<float>(v, u) = static_cast<float>(mean_a);
            b.at<float>(v, u) = static_cast<float>(mean_b);
          }
      cv::Mat window;
      cv::createHanningWindow(window, box.size(), CV_32F);
      double response = 0;
      const cv::Point2d d = cv::phaseCorrelate(a, b, window, &response);
      const double limit = params_.max_correction * ppm_;
      if (response > 0.05 && std::hypot(d.x, d.y) < limit) {
        // b(x) ~ a(x - d): sample this image at x + d to put it where the mosaic has it.
        shift = {d.x, d.y};
        r = rectify(src, fw, m * cv::Matx33d(1, 0, d.x, 0, 1, d.y, 0, 0, 1), size);
      }
    }
  }

  bool seen = false;
  for (int v = 0; v < height_; ++v) {
    const auto* c = r.colour.ptr<cv::Vec3b>(v);
    const auto* w = r.weight.ptr<float>(v);
    for (int u = 0; u < width_; ++u) {
      if (w[u] <= 0) continue;
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(u);
      for (int ch = 0; ch < 3; ++ch) sum_[3 * i + static_cast<std::size_t>(ch)] += w[u] * c[u][ch];
      weight_[i] += w[u];
      seen = true;
    }
  }
  if (seen) {
    corrections_.push_back(shift);
    ++used_;
  }
  return seen;
}

StitchResult WallStitcher::result() const {
  StitchResult r;
  r.pixels_per_metre = ppm_;
  r.images_used = used_;
  cv::Mat colour(height_, width_, CV_8UC3, cv::Scalar::all(0));
  cv::Mat covered(height_, width_, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(u);
      if (weight_[i] <= 1e-6f) continue;
      covered.at<uchar>(v, u) = 255;
      for (std::size_t ch = 0; ch < 3; ++ch)
        colour.at<cv::Vec3b>(v, u)[static_cast<int>(ch)] =
            static_cast<std::uint8_t>(std::clamp(sum_[3 * i + ch] / weight_[i] + 0.5f, 0.0f, 255.0f));
    }
  // The mosaic sits where the first image put it; move it to the mean of all images' placements.
  if (!corrections_.empty()) {
    double mx = 0, my = 0;
    for (const auto& c : corrections_) mx += c[0], my += c[1];
    mx /= static_cast<double>(corrections_.size()), my /= static_cast<double>(corrections_.size());
    if (std::hypot(mx, my) > 0.25) {
      const cv::Matx23d t(1, 0, -mx, 0, 1, -my);
      cv::Mat moved, moved_cover;
      cv::warpAffine(colour, moved, t, colour.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
      cv::warpAffine(covered, moved_cover, t, covered.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT);
      colour = moved;
      covered = moved_cover;
    }
  }
  r.texture.width = width_;
  r.texture.height = height_;
  r.texture.bgr.assign(colour.data, colour.data + colour.total() * 3);
  r.coverage = static_cast<double>(cv::countNonZero(covered)) / static_cast<double>(covered.total());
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

proto::Result<StitchResult> stitch_wall(const hal::WallPlane& wall, const std::vector<const hal::Image*>& images,
                                        const StitchParams& params) {
  auto bad = [](std::string m) {
    return proto::Error{std::move(m), proto::Severity::Recoverable, {}, proto::ErrorCode::InvalidArgument};
  };
  if (!(wall.width > 0 && wall.height > 0)) return bad("the wall segment has no size");
  double ppm = params.pixels_per_metre;
  if (ppm <= 0)
    for (const auto* im : images) ppm = std::max(ppm, im ? wall_resolution(wall, *im) : 0.0);
  ppm = std::min(ppm, params.max_pixels_per_metre);
  if (!(ppm > 0)) return bad("no image sees the wall");
  WallStitcher st(wall, ppm, params);
  for (const auto* im : images)
    if (im) st.add(*im);
  StitchResult r = st.result();
  if (r.images_used == 0) return bad("no image sees the wall");
  return r;
}

}  // namespace actionpool::utasks
