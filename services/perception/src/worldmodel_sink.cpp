#include "actionpool/perception/worldmodel_sink.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cv_image.hpp"

namespace actionpool::perception {

namespace wm = worldmodel;

namespace {

proto::Error sink_error(std::string message) {
  return proto::Error{std::move(message), proto::Severity::Recoverable, "world-model sink"};
}

// A variance of exactly zero would make the world model's Gaussian product singular on the
// next fusion: known-exact quantities get a tiny one.
double var_floor(double v) { return std::max(v, 1e-6); }

std::string describe(const ObjectObservation& o) {
  return o.object_id ? "object " + std::to_string(*o.object_id) : "track '" + o.track_key + "'";
}

wm::Observation measurement(Id object, const ObjectObservation& obs) {
  wm::Observation w;
  w.object = object;
  w.time = obs.stamp;
  w.detected = obs.evidence == Evidence::Detected && !obs.track_ended;
  // A dropped track is the agent's last word: a strong miss.
  w.sensor = wm::ExistenceModel{obs.track_ended ? 0.99 : obs.p_detect, obs.p_false_alarm};
  if (w.detected) {
    wm::Gaussian3 g;
    g.mean = {obs.x, obs.y, obs.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) g.cov[static_cast<std::size_t>(i * 3 + j)] = obs.cov(i, j);
    for (int i = 0; i < 3; ++i) g.cov[static_cast<std::size_t>(i * 4)] = var_floor(g.cov[static_cast<std::size_t>(i * 4)]);
    w.position = wm::PositionMeasurement{g, wm::kWorldId};
    if (obs.var(3) > 0) w.heading = wm::Gaussian1{obs.yaw, obs.var(3)};
    if (obs.has_velocity) w.velocity = wm::Velocity{obs.vx, obs.vy, 0, obs.omega};
  }
  return w;
}

// A filtered estimate in world coordinates becomes the object's stored state (pose, variances,
// covariances, velocity, evidence time); place A and B stay as they are.
void set_world_estimate(wm::Object& o, const ObjectObservation& obs) {
  o.place.x = obs.x;
  o.place.y = obs.y;
  o.place.z = obs.z;
  o.place.g = obs.yaw;
  o.place_var.x = var_floor(obs.var(0));
  o.place_var.y = var_floor(obs.var(1));
  o.place_var.z = var_floor(obs.var(2));
  if (obs.var(3) > 0) o.place_var.g = obs.var(3);
  o.place_var.xy = obs.cov(0, 1);
  o.place_var.xz = obs.cov(0, 2);
  o.place_var.yz = obs.cov(1, 2);
  if (obs.has_velocity) o.speed = wm::Velocity{obs.vx, obs.vy, 0, obs.omega};
  o.time = obs.stamp;
}

}  // namespace

WorldModelSink::WorldModelSink(wm::WorldModel& model, Options options) : model_(model), options_(options) {}

proto::Result<Id> WorldModelSink::resolve(const ObjectObservation& obs, bool* created) {
  *created = false;
  if (obs.object_id) return *obs.object_id;
  if (auto it = keys_.find(obs.track_key); it != keys_.end()) return it->second;
  auto found = model_.by_name(obs.track_key);
  if (!found.ok()) return proto::with_source(found.error(), "world-model sink");
  for (const auto& o : *found)
    if (o.cls == obs.cls) return keys_[obs.track_key] = o.id;
  if (obs.evidence != Evidence::Detected)
    return sink_error("a miss for " + describe(obs) + ", which the world model has no object for");
  // First sight: the measurement is the object's initial state.
  wm::Object o;
  o.name = obs.track_key;
  o.cls = obs.cls;
  o.node = wm::kWorldId;
  set_world_estimate(o, obs);
  o.existence = std::clamp(obs.existence, 0.001, 0.999);
  if (obs.cls == "human") o.shape = "cylinder";
  auto r = model_.create(o);
  if (!r.ok()) return proto::with_source(r.error(), "world-model sink");
  *created = true;
  ++created_;
  return keys_[obs.track_key] = r->id;
}

ObserveResult WorldModelSink::observe(const ObjectObservation& obs) {
  if (!obs.object_id && obs.track_key.empty()) return sink_error("observation has neither object_id nor track_key");
  for (double v : {obs.x, obs.y, obs.z, obs.yaw, obs.vx, obs.vy, obs.omega, obs.stamp})
    if (!std::isfinite(v)) return sink_error("observation of " + describe(obs) + " has a non-finite value");
  bool created = false;
  auto id = resolve(obs, &created);
  if (!id.ok()) return id.error();
  const Id object = id.value();
  if (created) return object;
  if (obs.filtered) {
    replace_.emplace_back(object, obs);
    return object;
  }
  if (obs.evidence == Evidence::OutOfView) return object;  // unfiltered: nothing was measured

  wm::Observation w = measurement(object, obs);
  if (auto valid = wm::validate(w); !valid.ok()) return proto::with_source(valid.error(), "world-model sink");
  batch_.push_back(std::move(w));
  return object;
}

proto::Status WorldModelSink::flush() {
  std::optional<proto::Error> first;
  if (!batch_.empty()) {
    const std::size_t n = batch_.size();
    std::vector<wm::Observation> sent = std::move(batch_);
    batch_.clear();
    auto r = model_.observe(sent, options_.durable);
    if (!r.ok()) {
      first = proto::with_source(r.error(), "world-model sink");
    } else if (!r->rejected.empty()) {
      const auto& [index, err] = r->rejected.front();
      first = sink_error(std::to_string(r->rejected.size()) + " of " + std::to_string(n) +
                         " observations refused; first (object " + std::to_string(sent[index].object) + "): " + err.message);
    }
  }
  std::vector<std::pair<Id, ObjectObservation>> todo = std::move(replace_);
  replace_.clear();
  std::vector<wm::Observation> fallback;
  for (const auto& [id, obs] : todo) {
    const bool seen = obs.evidence == Evidence::Detected && !obs.track_ended;
    const bool coasting = obs.evidence == Evidence::OutOfView && !obs.track_ended;
    auto r = model_.update(id, [&](wm::Object& o) {
      o.existence = std::clamp(obs.track_ended ? std::min(obs.existence, 0.05) : obs.existence, 0.001, 0.999);
      if (!seen && !coasting) return;
      if (o.node != wm::kWorldId) return;  // see below: fused in its parent's frame instead
      const double last_seen = o.time;
      set_world_estimate(o, obs);
      // Out of view: the estimate and its grown uncertainty, but the time stays the last sighting.
      if (coasting) o.time = last_seen;
    });
    if (!r.ok()) {
      if (!first) first = proto::with_source(r.error(), "world-model sink");
      continue;
    }
    // An object under another parent cannot take a world-frame pose as its local one: the
    // estimate is fused through the world model's frames instead.
    if (seen && r->node != wm::kWorldId) fallback.push_back(measurement(id, obs));
  }
  if (!fallback.empty()) {
    auto r = model_.observe(fallback, options_.durable);
    if (!r.ok() && !first) first = proto::with_source(r.error(), "world-model sink");
  }
  if (first) return *first;
  return {};
}

proto::Status WorldModelSink::store_texture(const TextureObservation& tex) {
  if (auto why = detail::check_image(tex.image))
    return sink_error("texture for object " + std::to_string(tex.object_id) + ": " + *why);
  cv::Mat img = detail::view(tex.image);
  std::vector<std::uint8_t> bytes;
  int quality = options_.jpeg_quality;
  // Fit the picture limit: lower the JPEG quality first, then the resolution.
  for (int attempt = 0; attempt < 12; ++attempt) {
    bytes.clear();
    if (!cv::imencode(".jpg", img, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
      return sink_error("texture for object " + std::to_string(tex.object_id) + ": JPEG encoding failed");
    if (bytes.size() <= wm::kMaxPictureBytes) break;
    if (quality > 60) {
      quality -= 15;
    } else {
      cv::Mat smaller;
      cv::resize(img, smaller, cv::Size(), 0.75, 0.75, cv::INTER_AREA);
      img = smaller;
    }
  }
  if (auto stored = model_.set_picture(tex.object_id, tex.front ? wm::PictureSide::Front : wm::PictureSide::Back, bytes);
      !stored.ok())
    return proto::with_source(stored.error(), "world-model sink");
  return {};
}

}  // namespace actionpool::perception
