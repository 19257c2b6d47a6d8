#include "actionpool/perception/recording_sink.hpp"

namespace actionpool::perception {

ObserveResult RecordingSink::observe(const ObjectObservation& obs) {
  Id id = 0;
  if (obs.object_id) {
    id = *obs.object_id;
  } else if (obs.track_key.empty()) {
    return proto::Error{"observation has neither object_id nor track_key", proto::Severity::Recoverable,
                        "RecordingSink"};
  } else {
    auto [it, inserted] = ids_.try_emplace(obs.track_key, next_id_);
    if (inserted) ++next_id_;
    id = it->second;
  }
  observations_.push_back(obs);
  observations_.back().object_id = id;
  return id;
}

proto::Status RecordingSink::store_texture(const TextureObservation& tex) {
  const auto& im = tex.image;
  if (im.width <= 0 || im.height <= 0 ||
      im.bgr.size() != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3)
    return proto::Error{"texture for object " + std::to_string(tex.object_id) + " is not a " +
                            std::to_string(im.width) + "x" + std::to_string(im.height) + " BGR image",
                        proto::Severity::Recoverable, "RecordingSink"};
  textures_.push_back(tex);
  return {};
}

proto::Status RecordingSink::flush() {
  ++flushes_;
  return {};
}

std::optional<Id> RecordingSink::id_of(const std::string& track_key) const {
  auto it = ids_.find(track_key);
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

void RecordingSink::clear() {
  observations_.clear();
  textures_.clear();
  flushes_ = 0;
}

}  // namespace actionpool::perception
