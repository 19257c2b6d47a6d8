#pragma once
// The camera object search perception agent: each step grabs a frame, extracts its SIFT features
// once and looks for every reference object in it; a sighting becomes an "object" observation of
// the model's world-model object (or the key "object_search/<name>").
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/perception/object_search.hpp"
#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/perception/perception_agent.hpp"

namespace actionpool::perception {

class ObjectSearchAgent final : public PerceptionAgent {
 public:
  ObjectSearchAgent(hal::Camera& camera, ObservationSink& sink, std::vector<ObjectModel> models,
                    SearchParams params = {}, double period = 0.5);
  // Per model, the last frame's result (sighting or why not).
  const std::vector<SearchResult>& last_results() const { return last_; }
  std::uint64_t frames() const { return frames_; }

 protected:
  std::optional<proto::Error> on_step(double now) override;

 private:
  hal::Camera& camera_;
  ObservationSink& sink_;
  std::vector<ObjectModel> models_;
  SearchParams params_;
  std::vector<SearchResult> last_;
  std::uint64_t frames_ = 0;
};

}  // namespace actionpool::perception
