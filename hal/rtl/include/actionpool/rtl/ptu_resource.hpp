#pragma once
// The PTU Resource (SPEC §1.1): state = (pan, tilt, zoom); estimate = the slowest axis' angle /
// rate plus zoom time; an object target is looked at from the robot's current pose (the object's
// pose is read from the world model at every control step, so a moving human is followed).
#include <memory>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/resource.hpp"
#include "actionpool/rtl/motion_driver.hpp"

namespace actionpool::rtl {

// Pan and tilt that point the camera at a world point from a robot pose (zoom unchanged).
PtuPose look_at(const hal::Pose2& robot, double x, double y, double z, const PtuLimits& limits, double zoom = 1);

struct PtuParams {
  double default_sigma = 0.02;     // [rad] (zoom: 0.1)
  double control_period = 0.05;    // [s]
  double timeout_min = 10.0;       // [s]
};

class PtuResource final : public hal::Resource {
 public:
  PtuResource(hal::EventLoop& loop, PtuDriver& driver, const hal::Localization* localization,
              PtuParams params = {}, const hal::ObjectLocator* locator = nullptr);
  ~PtuResource() override;

  std::string name() const override { return "ptu"; }
  hal::ResourceState state() const override;
  std::unique_ptr<hal::Reservation> reserve(const hal::Target& target, hal::ReserveDone done) override;
  hal::Estimate estimate(const hal::ResourceState& from, const hal::Target& target) const override;
  void set_locator(const hal::ObjectLocator* locator) { locator_ = locator; }

  // Where the target wants the PTU now; an error names why it cannot (unknown object, limits).
  proto::Result<PtuPose> resolve(const hal::Target& target, const PtuPose& current) const;

  struct Run;

 private:
  hal::EventLoop& loop_;
  PtuDriver& driver_;
  const hal::Localization* localization_;
  PtuParams params_;
  const hal::ObjectLocator* locator_;
  std::shared_ptr<Run> run_;
  void tick(const std::shared_ptr<Run>& run);
  void finish(const std::shared_ptr<Run>& run, proto::Status status);
  friend class PtuReservation;
};

}  // namespace actionpool::rtl
