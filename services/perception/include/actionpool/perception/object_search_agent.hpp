#pragma once
// The camera object search perception agent: each step grabs a frame, extracts its SIFT features
// once and looks for every reference object in it; a sighting becomes an "object" observation of
// the model's world-model object (or the key "object_search/<name>"). With an ObjectLocator (the
// world model), a known object that should be in the frame and is not found is reported missed.
#include <vector>

#include "actionpool/hal/resource.hpp"
#include "actionpool/hal/sensors.hpp"
#include "actionpool/perception/object_search.hpp"
#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/perception/perception_agent.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

class ObjectSearchAgent final : public PerceptionAgent {
 public:
  ObjectSearchAgent(hal::Camera& camera, ObservationSink& sink, std::vector<ObjectModel> models,
                    SearchParams params = {}, double period = 0.5, const hal::ObjectLocator* locator = nullptr);
  // Per model, the last frame's result (sighting or why not).
  const std::vector<SearchResult>& last_results() const { return last_; }
  std::uint64_t frames() const { return frames_; }

 protected:
  proto::Status on_step(double now) override;

 private:
  bool expected_in_view(const ObjectModel& model, const hal::Image& frame) const;

  hal::Camera& camera_;
  const hal::ObjectLocator* locator_;
  ObservationSink& sink_;
  std::vector<ObjectModel> models_;
  SearchParams params_;
  std::vector<SearchResult> last_;
  std::uint64_t frames_ = 0;
};

}  // namespace actionpool::perception
