#pragma once
// The ObservationSink onto the world model (services/worldmodel, SPEC §1.9): measurements are
// batched and fused in one transaction per flush() (SPEC §9: batched commits); a filtered estimate
// (ObjectObservation::filtered) replaces the object's state instead, one update per object and
// frame (a miss then changes only the existence: the world model stores no predictions); a track key seen
// for the first time becomes a world-model object named after the key (found again by name after
// a restart); textures are JPEG-encoded into the object's front/back picture.
// Built only with the world-model library (target actionpool::perception_worldmodel).
#include <map>
#include <string>
#include <vector>

#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/worldmodel/world_model.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

class WorldModelSink final : public ObservationSink {
 public:
  struct Options {
    bool durable = false;   // observation batches may lose the last moments on a crash (SPEC §7)
    int jpeg_quality = 90;  // textures; lowered (then the picture shrunk) to fit the size limit
  };

  explicit WorldModelSink(worldmodel::WorldModel& model) : WorldModelSink(model, Options{}) {}
  WorldModelSink(worldmodel::WorldModel& model, Options options);

  ObserveResult observe(const ObjectObservation& obs) override;
  proto::Status store_texture(const TextureObservation& tex) override;
  proto::Status flush() override;

  std::size_t pending() const { return batch_.size() + replace_.size(); }
  std::size_t created() const { return created_; }

 private:
  proto::Result<Id> resolve(const ObjectObservation& obs, bool* created);

  worldmodel::WorldModel& model_;
  Options options_;
  std::map<std::string, Id> keys_;
  std::vector<worldmodel::Observation> batch_;
  std::vector<std::pair<Id, ObjectObservation>> replace_;
  std::size_t created_ = 0;
};

}  // namespace actionpool::perception
