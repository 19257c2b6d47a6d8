#pragma once
// Shared machinery of the HAL uTasks: reading parameters with errors that name them, finding
// devices, and driving one Resource reservation from uTask hooks.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "actionpool/hal/resource.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/hal/utask.hpp"

namespace actionpool::utasks::hal_detail {

// How often a waiting uTask looks again even without a wake() (a driver that never calls back
// must not hang a plan forever unnoticed).
inline constexpr double kPoll = 0.5;

// Parameter reader: the first problem is kept as a Recoverable error naming the parameter
// ("Goto: parameter 'x' is missing"), since a user can fix the plan and resume.
class Params {
 public:
  Params(const hal::UTaskContext& ctx, std::string utask) : ctx_(ctx), utask_(std::move(utask)) {}
  bool has(std::string_view name) const;
  std::optional<double> number(std::string_view name);            // absent -> nullopt, no error
  std::optional<double> require_number(std::string_view name);
  double number_or(std::string_view name, double fallback) { return number(name).value_or(fallback); }
  std::optional<std::int64_t> integer(std::string_view name);
  std::optional<std::int64_t> require_integer(std::string_view name);
  std::optional<std::string> text(std::string_view name);
  std::optional<std::string> require_text(std::string_view name);
  // Report a bad value of a present parameter.
  void invalid(std::string_view name, const std::string& why);
  bool ok() const { return error_.empty(); }
  hal::Step failure() const { return hal::Step::fail(error_, proto::Severity::Recoverable); }

 private:
  const hal::UTaskContext& ctx_;
  std::string utask_;
  std::string error_;
  const proto::Value* find(std::string_view name) const;
  void missing(std::string_view name);
};

// Device failures are Fatal: the Action cannot do its job on this robot.
hal::Step fatal(std::string_view utask, const std::string& what);
hal::Step from_error(std::string_view utask, const proto::Error& e);

// The Resource named by the `resource` parameter, else `fallback` ("base", "ptu").
hal::Resource* find_resource(hal::UTaskContext& ctx, Params& p, std::string_view fallback, std::string* name);

// Robot pose in the map: localisation if the robot has it, else the base Resource's state.
std::optional<hal::Pose2> robot_pose(hal::Robot& robot);

// Pan and tilt that point the camera at world point (x, y, z) from robot pose `at`.
void look_at(const hal::CameraGeometry& cam, const hal::Pose2& at, double x, double y, double z, double* pan, double* tilt);

// Where the pointing parameters (objectID | x, y[, z] | pan[, tilt][, zoom] | zoom; sigma) want the
// PTU. nullopt with no error when none is given (the caller decides whether that is an error).
std::optional<hal::Target> ptu_target(hal::UTaskContext& ctx, Params& p, const hal::Resource& ptu);

// One reservation driven from uTask hooks: the completion arrives through ctx.wake; pause,
// resume and cancel go to the Reservation. A callback after cancel/destruction is harmless.
class ReservationDriver {
 public:
  void begin(hal::Resource& resource, const hal::Target& target, hal::UTaskContext& ctx);
  bool active() const { return reservation_ != nullptr && !finished(); }
  bool finished() const { return state_ && state_->done; }
  const std::optional<proto::Error>& error() const { return state_->error; }
  void pause();
  void resume();
  void cancel();

 private:
  struct State {
    bool done = false;
    std::optional<proto::Error> error;
  };
  std::shared_ptr<State> state_;
  std::unique_ptr<hal::Reservation> reservation_;
};

}  // namespace actionpool::utasks::hal_detail
