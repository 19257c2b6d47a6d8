// The simulated camera's renderer against an independent ground truth: every pixel's ray is cast
// here with its own pinhole formulas, intersected with the quad's plane and the texture sampled.
#include <doctest/doctest.h>

#include <cmath>
#include <optional>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "actionpool/sim/camera_view.hpp"

using namespace actionpool;
using sim::CameraIntrinsics;
using sim::CameraPose;
using sim::TexturedQuad;

namespace {

struct Ray {
  Eigen::Vector3d origin, dir;
};

// Independent pinhole: forward (yaw, pitch), right = (sin yaw, -cos yaw, 0), down = forward x right;
// pixel centres at integers, principal point at the image centre, fx = (w/2) / tan(hfov/2).
Ray pixel_ray(const CameraPose& pose, const CameraIntrinsics& k, double u, double v) {
  const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw), cp = std::cos(pose.pitch), sp = std::sin(pose.pitch);
  const Eigen::Vector3d fwd(cp * cy, cp * sy, sp), right(sy, -cy, 0);
  const Eigen::Vector3d down = fwd.cross(right);
  const double f = (k.width / 2.0) / std::tan(k.hfov / 2.0);
  return {pose.position, (fwd + right * ((u - (k.width - 1) / 2.0) / f) + down * ((v - (k.height - 1) / 2.0) / f)).normalized()};
}

// Texture coordinates (pixel centres) where the ray through (u, v) meets a rectangular quad, if in front.
std::optional<cv::Point2d> hit(const TexturedQuad& q, const Ray& r) {
  const Eigen::Vector3d e1 = q.corners[1] - q.corners[0], e2 = q.corners[3] - q.corners[0];
  const Eigen::Vector3d n = e1.cross(e2);
  const double denom = n.dot(r.dir);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = n.dot(q.corners[0] - r.origin) / denom;
  if (t <= 0) return std::nullopt;
  const Eigen::Vector3d x = r.origin + t * r.dir - q.corners[0];
  const double a = x.dot(e1) / e1.squaredNorm(), b = x.dot(e2) / e2.squaredNorm();
  if (a < 0 || a > 1 || b < 0 || b > 1) return std::nullopt;
  return cv::Point2d(a * q.texture.cols - 0.5, b * q.texture.rows - 0.5);
}

cv::Vec4d sample(const cv::Mat& tex, cv::Point2d p) {
  const int x0 = static_cast<int>(std::floor(p.x)), y0 = static_cast<int>(std::floor(p.y));
  const double fx = p.x - x0, fy = p.y - y0;
  cv::Vec4d out(0, 0, 0, 0);
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) {
      const int x = std::clamp(x0 + dx, 0, tex.cols - 1), y = std::clamp(y0 + dy, 0, tex.rows - 1);
      const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
      if (tex.channels() == 4) {
        const cv::Vec4b c = tex.at<cv::Vec4b>(y, x);
        out += cv::Vec4d(c[0], c[1], c[2], c[3]) * w;
      } else {
        const cv::Vec3b c = tex.at<cv::Vec3b>(y, x);
        out += cv::Vec4d(c[0], c[1], c[2], 255) * w;
      }
    }
  return out;
}

// Ray-cast one opaque quad, supersampled `ss` x ss per pixel and averaged. mask = pixels fully covered.
cv::Mat raycast(const TexturedQuad& q, const CameraPose& pose, const CameraIntrinsics& k, cv::Mat& mask, int ss = 1) {
  cv::Mat img(k.height, k.width, CV_8UC3, cv::Scalar::all(0));
  mask = cv::Mat::zeros(k.height, k.width, CV_8UC1);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      cv::Vec4d acc(0, 0, 0, 0);
      int hits = 0;
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) {
          const double du = (i + 0.5) / ss - 0.5, dv = (j + 0.5) / ss - 0.5;
          if (auto p = hit(q, pixel_ray(pose, k, u + du, v + dv))) {
            acc += sample(q.texture, *p);
            ++hits;
          }
        }
      if (hits == ss * ss) {
        mask.at<uchar>(v, u) = 255;
        img.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(acc[0] / hits), cv::saturate_cast<uchar>(acc[1] / hits),
                                            cv::saturate_cast<uchar>(acc[2] / hits));
      }
    }
  return img;
}

// Normalized cross-correlation of the grey values of a and b over mask.
double ncc(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat ga, gb;
  cv::cvtColor(a, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b, gb, cv::COLOR_BGR2GRAY);
  const cv::Scalar ma = cv::mean(ga, mask), mb = cv::mean(gb, mask);
  double sab = 0, saa = 0, sbb = 0;
  for (int r = 0; r < a.rows; ++r)
    for (int c = 0; c < a.cols; ++c) {
      if (!mask.at<uchar>(r, c)) continue;
      const double x = ga.at<uchar>(r, c) - ma[0], y = gb.at<uchar>(r, c) - mb[0];
      sab += x * y, saa += x * x, sbb += y * y;
    }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

cv::Mat eroded(const cv::Mat& mask, int px) {
  cv::Mat out;
  cv::erode(mask, out, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * px + 1, 2 * px + 1)));
  return out;
}

// A vertical wall facing -x at distance x0: texture (0,0) top-left as seen from the camera at the origin.
TexturedQuad wall_facing_camera(double x0, double y_left, double y_right, double bottom, double top, double px_per_m,
                                unsigned seed) {
  TexturedQuad q;
  q.corners = {Eigen::Vector3d(x0, y_left, top), Eigen::Vector3d(x0, y_right, top), Eigen::Vector3d(x0, y_right, bottom),
               Eigen::Vector3d(x0, y_left, bottom)};
  q.texture = sim::generate_wall_texture(seed, static_cast<int>((y_left - y_right) * px_per_m),
                                         static_cast<int>((top - bottom) * px_per_m));
  q.id = 7;
  return q;
}

CameraIntrinsics intrinsics(int w, int h, double hfov) {
  CameraIntrinsics k;
  k.width = w, k.height = h, k.hfov = hfov;
  return k;
}

}  // namespace

TEST_CASE("projection of known points follows the pinhole convention") {
  const CameraIntrinsics k = intrinsics(640, 480, M_PI / 2);  // fx = 320
  CHECK(k.fx() == doctest::Approx(320.0));
  CameraPose pose;
  pose.position = Eigen::Vector3d(0, 0, 1);
  const auto p = sim::projection(pose, k);
  auto proj = [&](Eigen::Vector3d x) {
    const Eigen::Vector3d h = p * x.homogeneous();
    return Eigen::Vector3d(h.x() / h.z(), h.y() / h.z(), h.z());
  };
  const Eigen::Vector3d ahead = proj({2, 0, 1});
  CHECK(ahead.x() == doctest::Approx(319.5));
  CHECK(ahead.y() == doctest::Approx(239.5));
  CHECK(ahead.z() == doctest::Approx(2.0));  // depth
  const Eigen::Vector3d right45 = proj({2, -2, 1});
  CHECK(right45.x() == doctest::Approx(639.5));  // the right edge of the image at hfov/2
  const Eigen::Vector3d up = proj({2, 0, 2});
  CHECK(up.y() == doctest::Approx(239.5 - 160));  // y down
  CHECK(proj({-1, 0, 1}).z() < 0);              // behind the camera

  pose.yaw = M_PI / 2;  // looking along +y
  const auto p2 = sim::projection(pose, k);
  const Eigen::Vector3d h2 = p2 * Eigen::Vector3d(0, 3, 1).homogeneous();
  CHECK(h2.x() / h2.z() == doctest::Approx(319.5));
  pose.yaw = 0;
  pose.pitch = M_PI / 4;  // tilted up
  const auto cam = sim::camera_model(pose, k);
  const auto px = cam.project({1, 0, 2});
  REQUIRE(px);
  CHECK((*px)[0] == doctest::Approx(319.5));
  CHECK((*px)[1] == doctest::Approx(239.5));
  CHECK_FALSE(cam.project({-1, 0, 1}));
  // ray() inverts project()
  const auto d = cam.ray(100, 50);
  const auto back = cam.project({pose.position.x() + 3 * d[0], pose.position.y() + 3 * d[1], pose.position.z() + 3 * d[2]});
  REQUIRE(back);
  CHECK((*back)[0] == doctest::Approx(100));
  CHECK((*back)[1] == doctest::Approx(50));
}

TEST_CASE("texture_to_image maps the texture's corners onto the projected quad corners") {
  const CameraIntrinsics k = intrinsics(640, 480, 0.9);
  CameraPose pose;
  pose.position = Eigen::Vector3d(0, 0, 1.1);
  pose.yaw = 0.2;
  const TexturedQuad q = wall_facing_camera(3.0, 1.5, -1.5, 0.0, 2.0, 100, 3);
  const cv::Matx33d h = sim::texture_to_image(q, pose, k);
  const auto cam = sim::camera_model(pose, k);
  const cv::Point2d tex[4] = {{-0.5, -0.5}, {q.texture.cols - 0.5, -0.5}, {q.texture.cols - 0.5, q.texture.rows - 0.5},
                              {-0.5, q.texture.rows - 0.5}};
  for (int i = 0; i < 4; ++i) {
    const cv::Vec3d m = h * cv::Vec3d(tex[i].x, tex[i].y, 1);
    const auto c = cam.project({q.corners[static_cast<std::size_t>(i)].x(), q.corners[static_cast<std::size_t>(i)].y(),
                                q.corners[static_cast<std::size_t>(i)].z()});
    REQUIRE(c);
    CHECK(m[0] / m[2] == doctest::Approx((*c)[0]).epsilon(1e-6));
    CHECK(m[1] / m[2] == doctest::Approx((*c)[1]).epsilon(1e-6));
  }
}

TEST_CASE("a rendered wall matches the ray-cast ground truth, and a wrong pose does not") {
  const CameraIntrinsics k = intrinsics(640, 480, 0.9);
  CameraPose pose;
  pose.position = Eigen::Vector3d(0.1, -0.2, 1.05);
  pose.yaw = 0.25, pose.pitch = 0.08;
  const TexturedQuad wall = wall_facing_camera(2.6, 2.0, -1.5, 0.0, 2.4, 160, 11);
  cv::Mat mask;
  const cv::Mat truth = raycast(wall, pose, k, mask);
  const cv::Mat region = eroded(mask, 2);
  REQUIRE(cv::countNonZero(region) > k.width * k.height / 3);
  const cv::Mat img = sim::render_view({wall}, pose, k);
  REQUIRE(img.type() == CV_8UC3);
  const double score = ncc(img, truth, region);
  MESSAGE("NCC rendered vs ground truth: " << score);
  CHECK(score >= 0.9);

  CameraPose wrong = pose;
  wrong.yaw += 0.05;  // ~3 degrees: about 17 px of shift
  const double wrong_score = ncc(sim::render_view({wall}, wrong, k), truth, region);
  MESSAGE("NCC with a 0.05 rad yaw error: " << wrong_score);
  CHECK(wrong_score < 0.5);
}

TEST_CASE("a far wall is rendered from a matching pyramid level (no aliasing)") {
  const CameraIntrinsics k = intrinsics(320, 240, 0.9);
  CameraPose pose;
  pose.position = Eigen::Vector3d(0, 0, 1.2);
  pose.yaw = -0.1;
  // 400 px/m seen from 6 m: about 6 texture pixels per image pixel.
  const TexturedQuad wall = wall_facing_camera(6.0, 2.5, -2.5, 0.0, 2.5, 400, 5);
  cv::Mat mask;
  const cv::Mat truth = raycast(wall, pose, k, mask, 6);  // box-filtered by supersampling
  const cv::Mat region = eroded(mask, 2);
  const double score = ncc(sim::render_view({wall}, pose, k), truth, region);
  MESSAGE("NCC far wall vs supersampled ground truth: " << score);
  CHECK(score >= 0.9);
}

TEST_CASE("a quad partly behind the camera is clipped at the near plane: no phantom") {
  const CameraIntrinsics k = intrinsics(640, 480, 1.2);
  CameraPose pose;
  pose.position = Eigen::Vector3d(0, 0, 1.0);
  pose.yaw = 0.6;  // looking forward-left along a wall that runs past the camera at y = 1
  TexturedQuad wall;
  wall.corners = {Eigen::Vector3d(-3, 1, 2), Eigen::Vector3d(5, 1, 2), Eigen::Vector3d(5, 1, 0), Eigen::Vector3d(-3, 1, 0)};
  wall.texture = sim::generate_wall_texture(21, 1200, 300);
  const cv::Mat img = sim::render_view({wall}, pose, k);
  cv::Mat mask;
  const cv::Mat truth = raycast(wall, pose, k, mask);
  const cv::Mat region = eroded(mask, 2);
  REQUIRE(cv::countNonZero(region) > 1000);
  const double score = ncc(img, truth, region);
  MESSAGE("NCC clipped wall vs ground truth: " << score);
  CHECK(score >= 0.9);
  // Outside the wall (with a margin) only the floor/ceiling shading may appear.
  const cv::Mat empty_bg = sim::render_view({}, pose, k);
  cv::Mat outside;
  cv::dilate(mask, outside, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  outside = outside == 0;
  REQUIRE(cv::countNonZero(outside) > 1000);
  cv::Mat diff;
  cv::absdiff(img, empty_bg, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  const int phantom = cv::countNonZero((diff > 10) & outside);
  CHECK(phantom == 0);

  SUBCASE("a quad wholly behind the camera draws nothing") {
    TexturedQuad behind = wall;
    for (auto& c : behind.corners) c = Eigen::Vector3d(-c.x() - 4, c.y(), c.z());
    pose.yaw = 0;
    CHECK(cv::norm(sim::render_view({behind}, pose, k), sim::render_view({}, pose, k), cv::NORM_INF) == 0);
  }
}

TEST_CASE("painter's order: the nearer quad covers the farther one whatever the input order") {
  const CameraIntrinsics k = intrinsics(320, 240, 0.9);
  CameraPose pose;
  pose.position = Eigen::Vector3d(0, 0, 1);
  auto flat = [](double x, double half, cv::Scalar colour) {
    TexturedQuad q;
    q.corners = {Eigen::Vector3d(x, half, 1 + half), Eigen::Vector3d(x, -half, 1 + half), Eigen::Vector3d(x, -half, 1 - half),
                 Eigen::Vector3d(x, half, 1 - half)};
    q.texture = cv::Mat(20, 20, CV_8UC3, colour);
    return q;
  };
  const TexturedQuad near_red = flat(2.0, 0.3, cv::Scalar(0, 0, 255));
  const TexturedQuad far_blue = flat(4.0, 1.5, cv::Scalar(255, 0, 0));
  const cv::Mat a = sim::render_view({near_red, far_blue}, pose, k);
  const cv::Mat b = sim::render_view({far_blue, near_red}, pose, k);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0);
  CHECK(a.at<cv::Vec3b>(120, 160) == cv::Vec3b(0, 0, 255));   // centre: red in front
  CHECK(a.at<cv::Vec3b>(120, 60) == cv::Vec3b(255, 0, 0));    // beside the red quad: blue behind
}

TEST_CASE("silhouettes are drawn through their alpha: transparent pixels show the wall behind") {
  const CameraIntrinsics k = intrinsics(480, 360, 0.9);
  CameraPose pose;
  pose.position = Eigen::Vector3d(0, 0, 1.0);
  TexturedQuad wall;
  wall.corners = {Eigen::Vector3d(5, 3, 2.5), Eigen::Vector3d(5, -3, 2.5), Eigen::Vector3d(5, -3, 0), Eigen::Vector3d(5, 3, 0)};
  wall.texture = cv::Mat(50, 120, CV_8UC3, cv::Scalar(0, 200, 0));
  TexturedQuad human;
  human.corners = {Eigen::Vector3d(2.5, 0.3, 1.75), Eigen::Vector3d(2.5, -0.3, 1.75), Eigen::Vector3d(2.5, -0.3, 0),
                   Eigen::Vector3d(2.5, 0.3, 0)};
  human.texture = sim::generate_silhouette(4, 120, 350);
  REQUIRE(human.texture.type() == CV_8UC4);
  const cv::Mat img = sim::render_view({human, wall}, pose, k);
  const cv::Mat behind = sim::render_view({wall}, pose, k);
  int opaque = 0, clear = 0, wrong = 0;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      auto p = hit(human, pixel_ray(pose, k, u, v));
      if (!p) continue;
      // Only judge pixels whose 5x5 texture neighbourhood has one alpha value.
      const int x = cvRound(p->x), y = cvRound(p->y);
      if (x < 2 || y < 2 || x >= human.texture.cols - 2 || y >= human.texture.rows - 2) continue;
      cv::Mat a;
      cv::extractChannel(human.texture(cv::Rect(x - 2, y - 2, 5, 5)), a, 3);
      double lo, hi;
      cv::minMaxLoc(a, &lo, &hi);
      const cv::Vec3b got = img.at<cv::Vec3b>(v, u);
      if (hi == 0) {
        ++clear;
        wrong += got != behind.at<cv::Vec3b>(v, u);
      } else if (lo == 255) {
        ++opaque;
        const cv::Vec4d s = sample(human.texture, *p);
        wrong += std::abs(got[0] - s[0]) + std::abs(got[1] - s[1]) + std::abs(got[2] - s[2]) > 60;
      }
    }
  CHECK(opaque > 2000);
  CHECK(clear > 2000);
  CHECK(wrong < (opaque + clear) / 100);
}
