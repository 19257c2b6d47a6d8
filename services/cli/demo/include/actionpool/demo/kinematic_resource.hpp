#pragma once
// A simple Resource that moves in a straight line at a nominal speed (and turns at a nominal rate
// when the pose has a third, angular axis). Not part of the product: used by the embedded demo,
// the benchmarks and tests that need a believable context-switch cost without the simulator. Object targets are resolved
// through an optional ObjectLocator at estimation and reservation time.
#include <memory>
#include <string>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/resource.hpp"

namespace actionpool::demo {

struct KinematicConfig {
  std::string name = "base";
  std::vector<double> pose{0, 0, 0};  // x, y[, theta]
  double speed = 0.5;                 // m/s along the straight line
  double turn_rate = 0.0;             // rad/s for the third axis; 0 = ignore heading
  double time_stddev_ratio = 0.1;     // sqrt(v_r) = ratio · t_r
};

class KinematicResource final : public hal::Resource {
 public:
  KinematicResource(hal::EventLoop& loop, KinematicConfig config, const hal::ObjectLocator* locator = nullptr);
  ~KinematicResource() override;

  std::string name() const override { return config_.name; }
  hal::ResourceState state() const override;
  std::unique_ptr<hal::Reservation> reserve(const hal::Target& target, hal::ReserveDone done) override;
  hal::Estimate estimate(const hal::ResourceState& from, const hal::Target& target) const override;
  void estimate_batch(const hal::ResourceState& from, std::span<const hal::Target* const> targets,
                      std::span<hal::Estimate> out) const override;

  // How far the resource has moved so far (schedule quality figures).
  double distance_travelled() const { return travelled_; }

  struct Motion;

 private:
  std::optional<std::vector<double>> goal_of(const hal::Target& target) const;
  double travel_time(const std::vector<double>& from, const std::vector<double>& to) const;
  void settle(Motion& m) const;

  hal::EventLoop& loop_;
  KinematicConfig config_;
  const hal::ObjectLocator* locator_;
  std::vector<double> pose_;
  std::shared_ptr<Motion> motion_;  // the reservation in progress, if any
  double travelled_ = 0;
  friend class KinematicReservation;
};

}  // namespace actionpool::demo
