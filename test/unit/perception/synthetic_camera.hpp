#pragma once
// Test support (not a test): a textured picture and a pinhole render of it as a vertical plane in
// the world, through hal::camera_model (the same model the simulator's camera uses), written with
// plain OpenCV so the object-search tests do not depend on the simulator's renderer.
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "actionpool/hal/camera_model.hpp"
#include "actionpool/hal/sensors.hpp"

namespace synth {

// Blobs, boxes, lines and letters in many sizes: texture for SIFT at every scale.
inline cv::Mat textured_picture(unsigned seed, int w = 320, int h = 240) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> col(0, 255), x(0, w - 1), y(0, h - 1), r(3, std::max(4, w / 8));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(col(rng), col(rng), col(rng)));
  for (int i = 0; i < 40; ++i) cv::circle(img, {x(rng), y(rng)}, r(rng), cv::Scalar(col(rng), col(rng), col(rng)), cv::FILLED);
  for (int i = 0; i < 25; ++i)
    cv::rectangle(img, cv::Rect(x(rng), y(rng), r(rng), r(rng)), cv::Scalar(col(rng), col(rng), col(rng)), cv::FILLED);
  for (int i = 0; i < 15; ++i) cv::line(img, {x(rng), y(rng)}, {x(rng), y(rng)}, cv::Scalar(col(rng), col(rng), col(rng)), 2);
  const char* words[] = {"ACTION", "POOL", "MARY", "EL", "uTask"};
  for (int i = 0; i < 6; ++i)
    cv::putText(img, words[i % 5], {x(rng) / 2, y(rng)}, cv::FONT_HERSHEY_SIMPLEX, 0.4 + 0.1 * (i % 4),
                cv::Scalar(col(rng), col(rng), col(rng)), 2);
  return img;
}

inline actionpool::hal::Image to_hal(const cv::Mat& bgr) {
  actionpool::hal::Image im;
  im.width = bgr.cols;
  im.height = bgr.rows;
  im.bgr.assign(bgr.data, bgr.data + bgr.total() * 3);
  return im;
}

// A picture of width_m, centred at (x, y, z), facing `facing` (its normal's yaw), seen by the
// camera of `frame` (whose pose fields must be set). Fills frame.bgr.
inline void render_picture(actionpool::hal::Image& frame, const cv::Mat& picture, double width_m, double x, double y,
                           double z, double facing, unsigned noise_seed = 9) {
  const auto cam = actionpool::hal::camera_model(frame);
  const double h_m = width_m * picture.rows / picture.cols;
  // Seen from the front (looking along -normal) the viewer's right is (-sin, cos) of `facing`;
  // texture (0,0) is the top-left corner (the simulator's and hal::wall_plane's convention).
  const double rx = -std::sin(facing), ry = std::cos(facing);
  std::vector<cv::Point2f> src{{0, 0}, {static_cast<float>(picture.cols), 0},
                               {static_cast<float>(picture.cols), static_cast<float>(picture.rows)},
                               {0, static_cast<float>(picture.rows)}};
  const double hw = width_m / 2;
  const actionpool::hal::Vec3 c3[4] = {{x - rx * hw, y - ry * hw, z + h_m / 2}, {x + rx * hw, y + ry * hw, z + h_m / 2},
                                       {x + rx * hw, y + ry * hw, z - h_m / 2}, {x - rx * hw, y - ry * hw, z - h_m / 2}};
  std::vector<cv::Point2f> dst;
  for (const auto& p : c3) {
    const auto q = cam.project(p);
    dst.emplace_back(static_cast<float>((*q)[0]), static_cast<float>((*q)[1]));
  }
  // Texture pixel (0,0)'s centre is at texture coordinate (0.5, 0.5) of the plane's corner frame.
  for (auto& s : src) s -= cv::Point2f(0.5f, 0.5f);
  cv::Mat H = cv::getPerspectiveTransform(src, dst);
  cv::Mat img(frame.height, frame.width, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat noise(img.size(), CV_8UC3);
  cv::RNG rng(noise_seed);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(4));
  cv::add(img, noise, img);
  cv::Mat src_img = picture;
  const double shrink = std::abs(dst[1].x - dst[0].x) / picture.cols;
  if (shrink < 0.9) cv::GaussianBlur(picture, src_img, cv::Size(0, 0), 0.5 / shrink);
  cv::warpPerspective(src_img, img, H, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  frame.bgr.assign(img.data, img.data + img.total() * 3);
}

}  // namespace synth
