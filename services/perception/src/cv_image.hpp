#pragma once
// Private: between the HAL's plain BGR images and OpenCV (OpenCV stays out of public headers).
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "actionpool/hal/sensors.hpp"

namespace actionpool::perception::detail {

// Why an image is unusable, or nullopt.
inline std::optional<std::string> check_image(const hal::Image& im) {
  if (im.width <= 0 || im.height <= 0)
    return "image is " + std::to_string(im.width) + "x" + std::to_string(im.height);
  if (im.bgr.size() != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3)
    return "image of " + std::to_string(im.width) + "x" + std::to_string(im.height) + " has " +
           std::to_string(im.bgr.size()) + " bytes, not width*height*3";
  return std::nullopt;
}

// A read-only view of the image's bytes (valid while `im` lives); check_image() first.
inline cv::Mat view(const hal::Image& im) {
  return cv::Mat(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.bgr.data()));
}

inline hal::Image to_image(const cv::Mat& bgr, const hal::Image& meta = {}) {
  hal::Image out = meta;
  cv::Mat m = bgr;
  if (m.channels() == 1) cv::Mat(m).convertTo(m, CV_8U);
  out.width = m.cols;
  out.height = m.rows;
  out.bgr.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows) * 3);
  cv::Mat dst(m.rows, m.cols, CV_8UC3, out.bgr.data());
  m.copyTo(dst);
  return out;
}

}  // namespace actionpool::perception::detail
