#include "actionpool/perception/object_search_agent.hpp"

#include <algorithm>
#include <cmath>

namespace actionpool::perception {

ObjectSearchAgent::ObjectSearchAgent(hal::Camera& camera, ObservationSink& sink, std::vector<ObjectModel> models,
                                     SearchParams params, double period)
    : PerceptionAgent("object_search", period), camera_(camera), sink_(sink), models_(std::move(models)), params_(params) {}

std::optional<proto::Error> ObjectSearchAgent::on_step(double) {
  const hal::Image frame = camera_.capture();
  auto feats = ImageFeatures::extract(frame, params_.max_image_features);
  if (auto* e = std::get_if<proto::Error>(&feats)) return *e;
  const auto& features = std::get<ImageFeatures>(feats);
  ++frames_;
  last_.clear();
  std::optional<proto::Error> first_error;
  for (const auto& model : models_) {
    last_.push_back(find_object(model, features, frame, params_));
    const auto* s = std::get_if<ObjectSighting>(&last_.back());
    if (!s) continue;  // not in view: no evidence either way, the PTU looks elsewhere next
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
    if (auto* e = std::get_if<proto::Error>(&r); e && !first_error) first_error = *e;
  }
  if (auto e = sink_.flush(); e && !first_error) first_error = e;
  return first_error;
}

}  // namespace actionpool::perception
