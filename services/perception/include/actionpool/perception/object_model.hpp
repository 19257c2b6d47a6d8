#pragma once
// The reference of a searched object (thesis Ch. 7.1.2): SIFT feature points of its picture,
// learned from several views — scaled, rotated and slanted (perspective) renderings of the
// reference picture. The thesis keeps only points found in all reference images; we keep points
// re-found in at least `keep_fraction` of the views and add the view descriptors as alternatives
// of the same point, so matching copes with perspective. Feature positions and sizes are in the
// frontal picture's pixels, whose width is `width_m` metres: the scale ratio gives distance.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/model.hpp"

namespace actionpool::perception {

struct ReferenceViews {
  std::vector<double> scales{1.0, 0.7, 0.5};     // frontal views at these scales
  std::vector<double> rotations_deg{-25, 25};    // in-plane, at scale 0.8
  std::vector<double> slants_deg{-45, 45};       // out-of-plane about the vertical axis, scale 0.8
  double keep_fraction = 0.5;  // a point must be re-found in this share of the views
  double match_px = 3.0;       // where the known warp puts it, within this many pixels
  int max_features = 2000;     // per view (strongest first)
};

struct ObjectModelSpec {
  std::optional<proto::Id> object_id;  // the world-model object, if known
  std::string name;
  hal::Image picture;                  // frontal, BGR, filling the frame
  double width_m = 0;                  // physical width of what the picture shows
  ReferenceViews views;
};

class ObjectModel {
 public:
  struct Impl;
  static proto::Result<ObjectModel> build(const ObjectModelSpec& spec);

  const std::optional<proto::Id>& object_id() const;
  const std::string& name() const;
  double width_m() const;
  double height_m() const;
  int picture_width() const;
  int picture_height() const;
  std::size_t reference_points() const;  // stable feature points kept
  std::size_t descriptors() const;       // including the views' alternatives
  std::size_t views() const;
  const Impl& impl() const { return *impl_; }

 private:
  explicit ObjectModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

}  // namespace actionpool::perception
