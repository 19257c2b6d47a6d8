#pragma once
// An ObservationSink that keeps everything it is given, in order: for tests and for running agents
// without a world model. Track keys map to ids it hands out (from 100, below are reserved).
#include <map>
#include <string>
#include <vector>

#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

class RecordingSink final : public ObservationSink {
 public:
  ObserveResult observe(const ObjectObservation& obs) override;
  proto::Status store_texture(const TextureObservation& tex) override;
  proto::Status flush() override;

  const std::vector<ObjectObservation>& observations() const { return observations_; }
  const std::vector<TextureObservation>& textures() const { return textures_; }
  std::size_t flushes() const { return flushes_; }
  // The id a track key was given, if it was seen.
  std::optional<Id> id_of(const std::string& track_key) const;
  void clear();

 private:
  std::vector<ObjectObservation> observations_;
  std::vector<TextureObservation> textures_;
  std::map<std::string, Id> ids_;
  Id next_id_ = 100;
  std::size_t flushes_ = 0;
};

}  // namespace actionpool::perception
