#pragma once
// Pose forwarder (SPEC §1.10): the robot's localisation estimate, with its covariance and velocity,
// as an observation of world-model object 1 (the robot). Forwards each new estimate once.
#include "actionpool/hal/sensors.hpp"
#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/perception/perception_agent.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

class PoseForwarder final : public PerceptionAgent {
 public:
  PoseForwarder(hal::Localization& localization, ObservationSink& sink, double period = 0.1);
  std::uint64_t forwarded() const { return forwarded_; }

 protected:
  proto::Status on_start(double now) override;
  proto::Status on_step(double now) override;

 private:
  hal::Localization& localization_;
  ObservationSink& sink_;
  std::optional<double> last_stamp_;
  std::uint64_t forwarded_ = 0;
};

}  // namespace actionpool::perception
