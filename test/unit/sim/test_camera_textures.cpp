// Procedural ground-truth pictures: repeatable for a seed, different across seeds, and with real
// structure — SIFT finds many features and can locate a picture in a perspective render of it.
#include <doctest/doctest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "actionpool/sim/camera_view.hpp"

using namespace actionpool;

namespace {

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3;
}

std::vector<cv::KeyPoint> sift_keypoints(const cv::Mat& img, cv::Mat* descriptors = nullptr) {
  auto sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> kp;
  cv::Mat grey, desc;
  cv::cvtColor(img, grey, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  sift->detectAndCompute(grey, cv::noArray(), kp, descriptors ? *descriptors : desc);
  return kp;
}

}  // namespace

TEST_CASE("same seed gives the same texture, another seed a different one") {
  const cv::Mat a = sim::generate_wall_texture(42, 600, 375);
  const cv::Mat b = sim::generate_wall_texture(42, 600, 375);
  const cv::Mat c = sim::generate_wall_texture(43, 600, 375);
  REQUIRE(a.type() == CV_8UC3);
  CHECK(a.cols == 600);
  CHECK(a.rows == 375);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0);
  CHECK(mean_abs_diff(a, c) > 25);

  const cv::Mat o1 = sim::generate_object_picture(7, 200, 150), o2 = sim::generate_object_picture(7, 200, 150);
  CHECK(cv::norm(o1, o2, cv::NORM_INF) == 0);
  CHECK(mean_abs_diff(o1, sim::generate_object_picture(8, 200, 150)) > 25);
  // Object pictures and wall textures of the same seed are unrelated.
  CHECK(mean_abs_diff(sim::generate_wall_texture(7, 200, 150), o1) > 25);

  const cv::Mat s1 = sim::generate_silhouette(3, 100, 300), s2 = sim::generate_silhouette(3, 100, 300);
  CHECK(cv::norm(s1, s2, cv::NORM_INF) == 0);
  CHECK(cv::norm(s1, sim::generate_silhouette(9, 100, 300), cv::NORM_L1) > 0);
}

TEST_CASE("wall textures have structure at several scales, not just noise") {
  const cv::Mat tex = sim::generate_wall_texture(5, 800, 500);
  const auto kp = sift_keypoints(tex);
  MESSAGE("SIFT keypoints on an 800x500 wall texture: " << kp.size());
  CHECK(kp.size() >= 300);
  // Keypoints at small and at large scales, and spread over the whole texture (stitching needs
  // features in every overlap).
  int small = 0, large = 0;
  cv::Mat cells = cv::Mat::zeros(4, 4, CV_32S);
  for (const auto& k : kp) {
    small += k.size < 6;
    large += k.size > 20;
    cells.at<int>(std::min(3, static_cast<int>(k.pt.y * 4 / tex.rows)), std::min(3, static_cast<int>(k.pt.x * 4 / tex.cols)))++;
  }
  CHECK(small > 30);
  CHECK(large > 20);
  double lo, hi;
  cv::minMaxLoc(cells, &lo, &hi);
  CHECK(lo >= 5);
  // Unlike noise, the texture survives blurring: a blurred copy still correlates with the original.
  cv::Mat grey, blurred;
  cv::cvtColor(tex, grey, cv::COLOR_BGR2GRAY);
  cv::GaussianBlur(grey, blurred, cv::Size(0, 0), 3.0);
  cv::Mat score;
  cv::matchTemplate(grey, blurred, score, cv::TM_CCOEFF_NORMED);
  CHECK(score.at<float>(0, 0) > 0.6);
}

TEST_CASE("SIFT locates an object picture in a perspective render of it") {
  const cv::Mat picture = sim::generate_object_picture(12, 240, 180);
  sim::TexturedQuad q;
  q.corners = {Eigen::Vector3d(1.5, 0.25, 1.2), Eigen::Vector3d(1.7, -0.05, 1.2), Eigen::Vector3d(1.7, -0.05, 0.975),
               Eigen::Vector3d(1.5, 0.25, 0.975)};
  q.texture = picture;
  sim::CameraPose pose;
  pose.position = Eigen::Vector3d(0, 0, 1.1);
  pose.yaw = 0.05;
  sim::CameraIntrinsics k;
  const cv::Mat img = sim::render_view({q}, pose, k);

  cv::Mat d1, d2;
  const auto k1 = sift_keypoints(picture, &d1);
  const auto k2 = sift_keypoints(img, &d2);
  REQUIRE(k1.size() > 50);
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(d1, d2, knn, 2);
  std::vector<cv::Point2f> src, dst;
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < 0.75f * m[1].distance) {
      src.push_back(k1[static_cast<std::size_t>(m[0].queryIdx)].pt);
      dst.push_back(k2[static_cast<std::size_t>(m[0].trainIdx)].pt);
    }
  REQUIRE(src.size() >= 10);
  cv::Mat inliers;
  const cv::Mat h = cv::findHomography(src, dst, cv::RANSAC, 3.0, inliers);
  REQUIRE(!h.empty());
  MESSAGE("SIFT matches " << src.size() << ", RANSAC inliers " << cv::countNonZero(inliers));
  CHECK(cv::countNonZero(inliers) >= 20);
  // The recovered homography agrees with the true one at the picture's corners within 3 px.
  const cv::Matx33d truth = sim::texture_to_image(q, pose, k);
  const cv::Matx33d found(h);
  for (const cv::Vec3d& c : {cv::Vec3d(0, 0, 1), cv::Vec3d(239, 0, 1), cv::Vec3d(239, 179, 1), cv::Vec3d(0, 179, 1)}) {
    const cv::Vec3d a = truth * c, b = found * c;
    CHECK(std::hypot(a[0] / a[2] - b[0] / b[2], a[1] / a[2] - b[1] / b[2]) < 3.0);
  }
}

TEST_CASE("silhouettes are opaque where the body is and transparent around it") {
  const cv::Mat s = sim::generate_silhouette(1, 100, 300);
  REQUIRE(s.type() == CV_8UC4);
  cv::Mat alpha;
  cv::extractChannel(s, alpha, 3);
  CHECK(alpha.at<uchar>(0, 0) == 0);                         // corners: background
  CHECK(alpha.at<uchar>(299, 0) == 0);
  CHECK(alpha.at<uchar>(99, 50) == 255);                     // chest
  CHECK(alpha.at<uchar>(20, 50) == 255);                     // head
  CHECK(alpha.at<uchar>(280, 50) == 0);                      // between the legs
  const double covered = cv::countNonZero(alpha) / 30000.0;
  CHECK(covered > 0.25);
  CHECK(covered < 0.7);
  // Transparent pixels carry no colour.
  cv::Mat bgr;
  cv::cvtColor(s, bgr, cv::COLOR_BGRA2BGR);
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  CHECK(cv::countNonZero(grey & (alpha == 0)) == 0);
}
