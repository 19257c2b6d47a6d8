#pragma once
// Comparing images in tests: hal::Image <-> cv::Mat and normalized cross-correlation of grey values.
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "actionpool/hal/sensors.hpp"

namespace actionpool::test {

inline cv::Mat to_mat(const hal::Image& im) {
  return cv::Mat(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.bgr.data())).clone();
}

// NCC over `mask` (non-zero pixels; empty = everywhere) of the grey values of a and b (same size).
inline double ncc(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask = {}) {
  cv::Mat ga, gb;
  cv::cvtColor(a, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b, gb, cv::COLOR_BGR2GRAY);
  const cv::Mat m = mask.empty() ? cv::Mat(a.size(), CV_8UC1, cv::Scalar(255)) : mask;
  const cv::Scalar ma = cv::mean(ga, m), mb = cv::mean(gb, m);
  double sab = 0, saa = 0, sbb = 0;
  for (int r = 0; r < a.rows; ++r)
    for (int c = 0; c < a.cols; ++c) {
      if (!m.at<uchar>(r, c)) continue;
      const double x = ga.at<uchar>(r, c) - ma[0], y = gb.at<uchar>(r, c) - mb[0];
      sab += x * y, saa += x * x, sbb += y * y;
    }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

}  // namespace actionpool::test
