#include "actionpool/perception/object_search_agent.hpp"

#include <algorithm>
#include <cmath>

#include "actionpool/hal/camera_model.hpp"

namespace actionpool::perception {

ObjectSearchAgent::ObjectSearchAgent(hal::Camera& camera, ObservationSink& sink, std::vector<ObjectModel> models,
                                     SearchParams params, double period, const hal::ObjectLocator* locator)
    : PerceptionAgent("object_search", period),
      camera_(camera),
      locator_(locator),
      sink_(sink),
      models_(std::move(models)),
      params_(params) {}

bool ObjectSearchAgent::expected_in_view(const ObjectModel& model, const hal::Image& frame) const {
  if (!locator_ || !model.object_id()) return false;
  const auto pose = locator_->locate(*model.object_id());
  if (!pose) return false;
  const hal::CameraModel cam = hal::camera_model(frame);
  const auto px = cam.project({pose->x, pose->y, pose->z});
  if (!px) return false;  // behind the camera
  const auto& [u, v] = *px;
  if (u < 0 || v < 0 || u > frame.width - 1 || v > frame.height - 1) return false;
  const double depth = cam.to_camera({pose->x, pose->y, pose->z})[2];
  return cam.fx() * model.width_m() / depth >= params_.min_visible_px;  // big enough to be found
}

proto::Status ObjectSearchAgent::on_step(double) {
  const hal::Image frame = camera_.capture();
  auto feats = ImageFeatures::extract(frame, params_.max_image_features);
  if (!feats.ok()) return feats.error();
  const auto& features = feats.value();
  ++frames_;
  last_.clear();
  std::optional<proto::Error> first_error;
  for (const auto& model : models_) {
    last_.push_back(find_object(model, features, frame, params_));
    const auto* s = std::get_if<ObjectSighting>(&last_.back());
    if (!s) {
      // Not found: evidence against the object only where it should have been seen.
      if (!expected_in_view(model, frame)) continue;
      ObjectObservation miss;
      miss.object_id = model.object_id();
      miss.cls = "object";
      miss.name = model.name();
      miss.source = name();
      miss.stamp = frame.stamp;
      miss.evidence = Evidence::Missed;
      miss.existence = 0;
      miss.p_detect = params_.miss_p_detect;
      miss.p_false_alarm = params_.miss_p_false_alarm;
      auto r = sink_.observe(miss);
      if (!r.ok() && !first_error) first_error = r.error();
      continue;
    }
    ObjectObservation o;
    o.object_id = model.object_id();
    if (!o.object_id) o.track_key = "object_search/" + model.name();
    o.cls = "object";
    o.name = model.name();
    o.source = name();
    o.stamp = frame.stamp;
    o.x = s->x;
    o.y = s->y;
    o.z = s->z;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) o.set_cov(i, j, s->covariance[static_cast<std::size_t>(i * 3 + j)]);
    o.evidence = Evidence::Detected;
    // RANSAC inliers beyond the minimum make a chance match ever less likely.
    o.existence = std::clamp(1.0 - std::pow(0.5, s->inliers - params_.min_inliers + 1), 0.5, 0.999);
    auto r = sink_.observe(o);
    if (!r.ok() && !first_error) first_error = r.error();
  }
  if (auto e = sink_.flush(); !e.ok() && !first_error) first_error = e.error();
  if (first_error) return *first_error;
  return {};
}

}  // namespace actionpool::perception
