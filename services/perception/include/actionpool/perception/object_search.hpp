#pragma once
// Camera object search (thesis Ch. 7.1.2): SIFT features of a camera frame matched to an
// ObjectModel (ratio test, RANSAC homography); distance from the ratio of matched feature scales
// to the reference scales (known object width, focal length from the field of view); bearing
// from the object centre in the image plus the PTU angles and the robot pose -> world position,
// with a covariance from the spread of the scale ratios and the match geometry.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/perception/object_model.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

struct SearchParams {
  double ratio = 0.8;          // Lowe's ratio test
  int min_inliers = 10;        // RANSAC inliers needed to accept a sighting
  double ransac_px = 5.0;
  int max_image_features = 0;  // 0 = all
  double depth_floor = 0.03;   // relative depth std never below this (model error)
  double pixel_floor = 1.0;    // [px] image-centre std never below this
  // Misses (ObjectSearchAgent with a locator): an object the world model puts in the frame, at
  // least this wide in pixels, that was not found, is evidence against it — weak evidence, since
  // it may be hidden behind something.
  double min_visible_px = 40;
  double miss_p_detect = 0.6, miss_p_false_alarm = 0.05;
};

// SIFT features of one camera frame, extracted once and matched against every model.
class ImageFeatures {
 public:
  struct Impl;
  static proto::Result<ImageFeatures> extract(const hal::Image& image, int max_features = 0);
  std::size_t size() const;
  const Impl& impl() const { return *impl_; }

 private:
  explicit ImageFeatures(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

struct ObjectSighting {
  int matches = 0, inliers = 0;
  double scale_ratio = 0, scale_ratio_sd = 0;  // image feature size / reference size
  double u = 0, v = 0;                         // object centre in the image [px]
  double depth = 0, depth_var = 0;             // along the optical axis [m]
  double bearing = 0, elevation = 0;           // world yaw and pitch of the ray to the centre
  double x = 0, y = 0, z = 0;                  // world position of the object centre
  std::array<double, 9> covariance{};          // of (x, y, z), row-major
};

struct SearchMiss {
  std::string reason;
  int matches = 0, inliers = 0;
};

using SearchResult = std::variant<ObjectSighting, SearchMiss>;

// `image` supplies the camera (hal::camera_model: robot pose, PTU mounting, pan, tilt, height, hfov).
SearchResult find_object(const ObjectModel& model, const ImageFeatures& features, const hal::Image& image,
                         const SearchParams& params = {});

}  // namespace actionpool::perception
