#include "actionpool/perception/object_search.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "actionpool/hal/camera_model.hpp"
#include "cv_image.hpp"
#include "object_model_impl.hpp"

namespace actionpool::perception {

proto::Result<ImageFeatures> ImageFeatures::extract(const hal::Image& image, int max_features) {
  if (auto why = detail::check_image(image))
    return proto::Error{"camera frame: " + *why, proto::Severity::Recoverable, "object search"};
  cv::Mat grey;
  cv::cvtColor(detail::view(image), grey, cv::COLOR_BGR2GRAY);
  auto impl = std::make_shared<Impl>();
  cv::SIFT::create(std::max(0, max_features))->detectAndCompute(grey, cv::noArray(), impl->keypoints, impl->descriptors);
  return ImageFeatures(std::move(impl));
}

std::size_t ImageFeatures::size() const { return impl_->keypoints.size(); }

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

SearchResult find_object(const ObjectModel& model, const ImageFeatures& features, const hal::Image& image,
                         const SearchParams& params) {
  const auto& m = model.impl();
  const auto& f = features.impl();
  if (!(image.hfov > 0 && image.hfov < 3.1)) return SearchMiss{"camera frame has hfov " + std::to_string(image.hfov)};
  if (f.descriptors.empty() || m.descriptors.empty()) return SearchMiss{"no features in the frame"};

  // Ratio test against the nearest entry of a *different* reference point: a point's view
  // alternatives are not rivals.
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(f.descriptors, m.descriptors, knn, 6);
  std::vector<int> best_for_point(m.points.size(), -1);
  std::vector<float> best_dist(m.points.size(), 1e30f);
  for (std::size_t q = 0; q < knn.size(); ++q) {
    const auto& cand = knn[q];
    if (cand.empty()) continue;
    const int point = m.owner[static_cast<std::size_t>(cand[0].trainIdx)];
    float second = -1;
    for (std::size_t k = 1; k < cand.size(); ++k)
      if (m.owner[static_cast<std::size_t>(cand[k].trainIdx)] != point) {
        second = cand[k].distance;
        break;
      }
    if (second >= 0 && !(cand[0].distance < params.ratio * second)) continue;
    const auto p = static_cast<std::size_t>(point);
    if (cand[0].distance < best_dist[p]) {  // one image feature per reference point
      best_dist[p] = cand[0].distance;
      best_for_point[p] = static_cast<int>(q);
    }
  }
  std::vector<cv::Point2f> ref, img;
  std::vector<double> ratio;
  for (std::size_t p = 0; p < m.points.size(); ++p) {
    if (best_for_point[p] < 0) continue;
    const auto& kp = f.keypoints[static_cast<std::size_t>(best_for_point[p])];
    ref.push_back(m.points[p]);
    img.push_back(kp.pt);
    ratio.push_back(kp.size / m.sizes[p]);
  }
  const int matches = static_cast<int>(ref.size());
  if (matches < std::max(4, params.min_inliers))
    return SearchMiss{std::to_string(matches) + " matches, " + std::to_string(params.min_inliers) + " needed", matches, 0};

  std::vector<unsigned char> mask;
  cv::Mat Hm = cv::findHomography(ref, img, cv::RANSAC, params.ransac_px, mask, 2000, 0.995);
  if (Hm.empty()) return SearchMiss{"no homography fits the matches", matches, 0};
  const cv::Matx33d H(Hm);
  std::vector<double> in_ratio;
  double reproj_ss = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (!mask[i]) continue;
    in_ratio.push_back(ratio[i]);
    const cv::Vec3d q = H * cv::Vec3d(ref[i].x, ref[i].y, 1);
    const double du = q[0] / q[2] - img[i].x, dv = q[1] / q[2] - img[i].y;
    reproj_ss += du * du + dv * dv;
  }
  const int inliers = static_cast<int>(in_ratio.size());
  if (inliers < params.min_inliers)
    return SearchMiss{std::to_string(inliers) + " RANSAC inliers, " + std::to_string(params.min_inliers) + " needed", matches, inliers};

  // The picture must map to a convex quad of the same orientation (a real view of a plane).
  std::vector<cv::Point2f> corners{{0, 0}, {static_cast<float>(m.width), 0},
                                   {static_cast<float>(m.width), static_cast<float>(m.height)},
                                   {0, static_cast<float>(m.height)}};
  std::vector<cv::Point2f> quad;
  cv::perspectiveTransform(corners, quad, Hm);
  if (!cv::isContourConvex(quad) || cv::contourArea(quad, true) <= 0)
    return SearchMiss{"the homography folds the object picture (a false match)", matches, inliers};

  // Thesis Ch. 7.1.2: distance from the average ratio of the matched feature scales to the
  // reference scales (the median here: robust to a wrong octave). The picture spans width_m at
  // depth Z as fx * width_m / Z pixels, so Z = fx * width_m / (picture width * ratio).
  const double s_feat = median(in_ratio);
  std::vector<double> dev;
  for (double r : in_ratio) dev.push_back(std::abs(r - s_feat));
  // A slanted picture is foreshortened across the slant axis only, and a feature's scale follows
  // roughly the geometric mean of the two local scales; the homography's Jacobian at the centre
  // gives them, and the larger one is the distance's. (Ours: the thesis shot its objects frontally.)
  const double cx0 = m.width / 2.0, cy0 = m.height / 2.0;
  const cv::Vec3d h0 = H * cv::Vec3d(cx0, cy0, 1), hx = H * cv::Vec3d(cx0 + 1, cy0, 1), hy = H * cv::Vec3d(cx0, cy0 + 1, 1);
  const double sx = std::hypot(hx[0] / hx[2] - h0[0] / h0[2], hx[1] / hx[2] - h0[1] / h0[2]);
  const double sy = std::hypot(hy[0] / hy[2] - h0[0] / h0[2], hy[1] / hy[2] - h0[1] / h0[2]);
  const double anisotropy = (sx > 0 && sy > 0) ? std::max(sx, sy) / std::min(sx, sy) : 1.0;
  const double s = s_feat * std::sqrt(anisotropy);
  const double s_sd = 1.4826 * median(dev) * std::sqrt(anisotropy);
  const hal::CameraModel cam = hal::camera_model(image);  // the one pinhole model (hal)
  const double fx = cam.fx();
  const double Z = fx * m.width_m / (m.width * s);
  // The foreshortening model is approximate: a quarter of its correction is counted as error.
  const double slant_err = 0.25 * (std::sqrt(anisotropy) - 1);
  const double rel_var = (s_sd * s_sd) / (s * s) / inliers + params.depth_floor * params.depth_floor + slant_err * slant_err;

  // Bearing: the picture's centre through the homography, plus the PTU angles and robot pose.
  const cv::Vec3d c = H * cv::Vec3d(m.width / 2.0, m.height / 2.0, 1);
  const double u = c[0] / c[2], v = c[1] / c[2];
  const auto R = cam.rotation();  // rows: right, down, forward
  const Eigen::Vector3d right(R[0], R[1], R[2]), down(R[3], R[4], R[5]), fwd(R[6], R[7], R[8]);
  const auto r = cam.ray(u, v);
  Eigen::Vector3d ray(r[0], r[1], r[2]);
  ray /= ray.dot(fwd);  // unit depth along the optical axis
  const Eigen::Vector3d centre(cam.position[0], cam.position[1], cam.position[2]);
  const Eigen::Vector3d pos = centre + Z * ray;

  // Covariance: depth along the ray, image-centre uncertainty across it.
  const double var_px = reproj_ss / inliers / inliers + params.pixel_floor * params.pixel_floor;
  const double var_Z = Z * Z * rel_var;
  const Eigen::Matrix3d C = var_Z * ray * ray.transpose() +
                            (Z / fx) * (Z / fx) * var_px * (right * right.transpose() + down * down.transpose());

  ObjectSighting out;
  out.matches = matches;
  out.inliers = inliers;
  out.scale_ratio = s;
  out.scale_ratio_sd = s_sd;
  out.u = u;
  out.v = v;
  out.depth = Z;
  out.depth_var = var_Z;
  out.bearing = std::atan2(ray.y(), ray.x());
  out.elevation = std::atan2(ray.z(), ray.head<2>().norm());
  out.x = pos.x();
  out.y = pos.y();
  out.z = pos.z();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.covariance[static_cast<std::size_t>(i * 3 + j)] = C(i, j);
  return out;
}

}  // namespace actionpool::perception
