#include "actionpool/perception/object_model.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "cv_image.hpp"
#include "object_model_impl.hpp"

namespace actionpool::perception {

namespace {

struct View {
  cv::Mat image;  // grey canvas
  cv::Matx33d H;  // frontal picture pixels -> canvas pixels
  double scale;   // nominal feature-size factor
};

cv::Mat background(cv::Size size, unsigned seed) {
  cv::Mat bg(size, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat noise(size, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(3));
  cv::add(bg, noise, bg);
  return bg;
}

// Render the picture through the homography `H` (picture -> canvas) onto a canvas that holds it
// with a margin; returns the view with H including the canvas offset.
View render(const cv::Mat& picture, const cv::Matx33d& H, double scale, unsigned seed) {
  std::vector<cv::Point2f> corners{{0, 0},
                                   {static_cast<float>(picture.cols), 0},
                                   {static_cast<float>(picture.cols), static_cast<float>(picture.rows)},
                                   {0, static_cast<float>(picture.rows)}};
  std::vector<cv::Point2f> warped;
  cv::perspectiveTransform(corners, warped, cv::Mat(H));
  cv::Rect2f box = cv::boundingRect(warped);
  const float margin = 0.15f * std::max(box.width, box.height) + 16;
  cv::Matx33d T(1, 0, margin - box.x, 0, 1, margin - box.y, 0, 0, 1);
  const cv::Matx33d Hc = T * H;
  cv::Size size(static_cast<int>(box.width + 2 * margin), static_cast<int>(box.height + 2 * margin));
  cv::Mat canvas = background(size, seed);
  // Smooth before shrinking so the view looks like a camera image, not an aliased one.
  cv::Mat src = picture;
  if (scale < 0.95) cv::GaussianBlur(picture, src, cv::Size(0, 0), 0.5 / scale);
  cv::warpPerspective(src, canvas, cv::Mat(Hc), size, cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  cv::Mat grey;
  cv::cvtColor(canvas, grey, cv::COLOR_BGR2GRAY);
  return View{grey, Hc, scale};
}

cv::Matx33d similarity(double scale, double angle_rad, cv::Point2d centre) {
  const double c = std::cos(angle_rad) * scale, s = std::sin(angle_rad) * scale;
  // rotate+scale about the picture centre
  return cv::Matx33d(c, -s, centre.x - c * centre.x + s * centre.y, s, c, centre.y - s * centre.x - c * centre.y, 0, 0, 1);
}

// A plane turned by `slant` about its vertical axis, seen by a pinhole whose focal length equals
// the picture width (about 53 degrees field of view).
cv::Matx33d slanted(double scale, double slant, cv::Size picture) {
  const double w = picture.width, h = picture.height, f = w;
  std::vector<cv::Point2f> src{{0, 0}, {static_cast<float>(w), 0}, {static_cast<float>(w), static_cast<float>(h)}, {0, static_cast<float>(h)}};
  std::vector<cv::Point2f> dst;
  for (const auto& p : src) {
    const double X = (p.x - w / 2) * scale, Y = (p.y - h / 2) * scale;
    const double Xr = X * std::cos(slant), Z = f + X * std::sin(slant);
    dst.emplace_back(static_cast<float>(f * Xr / Z + w / 2), static_cast<float>(f * Y / Z + h / 2));
  }
  cv::Mat H = cv::getPerspectiveTransform(src, dst);
  return cv::Matx33d(H);
}

}  // namespace

proto::Result<ObjectModel> ObjectModel::build(const ObjectModelSpec& spec) {
  auto fail = [&](std::string msg) {
    return proto::Error{"object model '" + spec.name + "': " + msg, proto::Severity::Fatal, "object search"};
  };
  if (auto why = detail::check_image(spec.picture)) return fail(*why);
  if (!(spec.width_m > 0)) return fail("width_m must be > 0 (the picture's physical width), not " + std::to_string(spec.width_m));
  const auto& rv = spec.views;
  if (!(rv.keep_fraction >= 0 && rv.keep_fraction <= 1)) return fail("keep_fraction must be in [0, 1]");

  cv::Mat picture = detail::view(spec.picture).clone();
  const cv::Point2d centre(picture.cols / 2.0, picture.rows / 2.0);
  auto sift = cv::SIFT::create(rv.max_features);

  // The frontal view at scale 1 defines the points; every other view must re-find them.
  unsigned seed = 1;
  View frontal = render(picture, cv::Matx33d::eye(), 1.0, seed++);
  std::vector<View> views;
  for (double s : rv.scales)
    if (std::abs(s - 1.0) > 1e-6 && s > 0) views.push_back(render(picture, similarity(s, 0, centre), s, seed++));
  for (double a : rv.rotations_deg) views.push_back(render(picture, similarity(0.8, a * std::numbers::pi / 180, centre), 0.8, seed++));
  for (double a : rv.slants_deg) views.push_back(render(picture, slanted(0.8, a * std::numbers::pi / 180, picture.size()), 0.8, seed++));

  std::vector<cv::KeyPoint> kp0;
  cv::Mat d0;
  sift->detectAndCompute(frontal.image, cv::noArray(), kp0, d0);
  const cv::Matx33d inv0 = frontal.H.inv();
  std::vector<cv::Point2f> pts0;  // in picture pixels
  std::vector<int> keep_idx;
  for (std::size_t i = 0; i < kp0.size(); ++i) {
    cv::Vec3d q = inv0 * cv::Vec3d(kp0[i].pt.x, kp0[i].pt.y, 1);
    cv::Point2f p(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
    if (p.x < 0 || p.y < 0 || p.x > picture.cols || p.y > picture.rows) continue;  // background
    pts0.push_back(p);
    keep_idx.push_back(static_cast<int>(i));
  }
  if (keep_idx.size() < 8) return fail("the picture has only " + std::to_string(keep_idx.size()) + " SIFT features; it needs texture");

  std::vector<int> found(keep_idx.size(), 0);
  std::vector<std::vector<cv::Mat>> alternatives(keep_idx.size());
  for (const auto& v : views) {
    std::vector<cv::KeyPoint> kp;
    cv::Mat d;
    sift->detectAndCompute(v.image, cv::noArray(), kp, d);
    std::vector<cv::Point2f> projected;
    cv::perspectiveTransform(pts0, projected, cv::Mat(v.H));
    const double r2 = rv.match_px * rv.match_px;
    for (std::size_t i = 0; i < keep_idx.size(); ++i) {
      const auto& k0 = kp0[static_cast<std::size_t>(keep_idx[i])];
      int best = -1;
      double best_d = 1e18;
      for (std::size_t j = 0; j < kp.size(); ++j) {
        const cv::Point2f dp = kp[j].pt - projected[i];
        if (dp.dot(dp) > r2) continue;
        const double ratio = kp[j].size / (k0.size * v.scale);
        if (ratio < 0.6 || ratio > 1.6) continue;
        const double dd = cv::norm(d.row(static_cast<int>(j)), d0.row(keep_idx[i]), cv::NORM_L2);
        if (dd < best_d) {
          best_d = dd;
          best = static_cast<int>(j);
        }
      }
      // Same place and scale but a different descriptor is another feature, not this one.
      if (best >= 0 && best_d < 250) {
        ++found[i];
        alternatives[i].push_back(d.row(best).clone());
      }
    }
  }

  auto impl = std::make_shared<Impl>();
  impl->object_id = spec.object_id;
  impl->name = spec.name;
  impl->width_m = spec.width_m;
  impl->height_m = spec.width_m * picture.rows / picture.cols;
  impl->width = picture.cols;
  impl->height = picture.rows;
  impl->views = views.size() + 1;
  const double need = rv.keep_fraction * static_cast<double>(views.size());
  for (std::size_t i = 0; i < keep_idx.size(); ++i) {
    if (static_cast<double>(found[i]) < need) continue;
    const int point = static_cast<int>(impl->points.size());
    impl->points.push_back(pts0[i]);
    impl->sizes.push_back(kp0[static_cast<std::size_t>(keep_idx[i])].size);
    impl->descriptors.push_back(d0.row(keep_idx[i]));
    impl->owner.push_back(point);
    for (const auto& alt : alternatives[i]) {
      impl->descriptors.push_back(alt);
      impl->owner.push_back(point);
    }
  }
  if (impl->points.size() < 8)
    return fail("only " + std::to_string(impl->points.size()) + " of " + std::to_string(keep_idx.size()) +
                " features are stable over the " + std::to_string(views.size()) + " reference views");
  return ObjectModel(std::move(impl));
}

const std::optional<proto::Id>& ObjectModel::object_id() const { return impl_->object_id; }
const std::string& ObjectModel::name() const { return impl_->name; }
double ObjectModel::width_m() const { return impl_->width_m; }
double ObjectModel::height_m() const { return impl_->height_m; }
int ObjectModel::picture_width() const { return impl_->width; }
int ObjectModel::picture_height() const { return impl_->height; }
std::size_t ObjectModel::reference_points() const { return impl_->points.size(); }
std::size_t ObjectModel::descriptors() const { return impl_->owner.size(); }
std::size_t ObjectModel::views() const { return impl_->views; }

}  // namespace actionpool::perception
