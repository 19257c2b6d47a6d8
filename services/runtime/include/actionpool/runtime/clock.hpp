#pragma once
// Robot time (SPEC §3): robot_time = time_scale × (wall − epoch), the same in every process of a
// robot. The launcher fixes the epoch and the scale and hands them to its children in the
// environment (ACTIONPOOL_EPOCH, seconds since 1970; ACTIONPOOL_TIME_SCALE), so the simulator in
// hal and every other service read the same time. The wall clock is the system clock sampled once
// per process and then advanced by the monotonic clock, so a clock step (NTP) during a run does
// not make robot time jump.
#include <string>
#include <utility>
#include <vector>

#include "actionpool/proto/result.hpp"

namespace actionpool::runtime {

inline constexpr const char* kEpochEnv = "ACTIONPOOL_EPOCH";
inline constexpr const char* kTimeScaleEnv = "ACTIONPOOL_TIME_SCALE";

class Clock {
 public:
  // epoch: wall seconds since 1970 at robot time 0; time_scale > 0 (robot seconds per wall second).
  explicit Clock(double epoch = wall_now(), double time_scale = 1.0);

  // From ACTIONPOOL_EPOCH / ACTIONPOOL_TIME_SCALE when set (the launcher's), else epoch = now and
  // the given scale (the robot config's). A malformed variable is an error naming it.
  static proto::Result<Clock> from_environment(double default_time_scale = 1.0);

  static double wall_now();  // seconds since 1970 (monotonic within a process)

  double now() const { return scale_ * (wall_now() - epoch_); }
  double epoch() const { return epoch_; }
  double time_scale() const { return scale_; }
  // Wall seconds until robot time t (negative if it has passed).
  double wall_until(double t) const { return (t - now()) / scale_; }
  // The variables a child process needs to share this clock.
  std::vector<std::pair<std::string, std::string>> environment() const;

 private:
  double epoch_;
  double scale_;
};

}  // namespace actionpool::runtime
