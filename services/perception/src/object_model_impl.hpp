#pragma once
// Private: the OpenCV side of ObjectModel and ImageFeatures, shared by object_model.cpp and
// object_search.cpp.
#include <vector>

#include <opencv2/core.hpp>

#include "actionpool/perception/object_model.hpp"
#include "actionpool/perception/object_search.hpp"

namespace actionpool::perception {

struct ObjectModel::Impl {
  std::optional<proto::Id> object_id;
  std::string name;
  double width_m = 0, height_m = 0;
  int width = 0, height = 0;  // frontal picture [px]
  std::size_t views = 0;
  std::vector<cv::Point2f> points;  // stable points, frontal picture pixels
  std::vector<float> sizes;         // their SIFT size in the frontal picture
  cv::Mat descriptors;              // one row per entry (point descriptors and view alternatives)
  std::vector<int> owner;           // entry -> point
};

struct ImageFeatures::Impl {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

}  // namespace actionpool::perception
