#pragma once
// Messages of the HAL service (node "hal"; SPEC §1.1, §1.8, §6; hal/api): reservations of a
// Resource (the context switch) with cancel / pause / resume, uTask execution for the pools'
// aPlans, Resource state and estimates, and the sensors. Long operations are accepted at once
// and report on stream "hal.exec" (hal.exec.reservation, hal.exec.utask); `hal.state` is their
// snapshot. Sensor streams are latest-value: hal.localization.pose, hal.laser.scan (ranges as
// float32 little-endian in one binary frame), hal.camera.image (BGR bytes in one binary frame),
// hal.resource.state.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/wire/common.hpp"

namespace actionpool::proto::wire::hal {

inline constexpr std::string_view kNode = "hal";
inline constexpr std::string_view kExecStream = "hal.exec";
inline constexpr std::string_view kPoseStream = "hal.localization";
inline constexpr std::string_view kLaserStream = "hal.laser";
inline constexpr std::string_view kCameraStream = "hal.camera";
inline constexpr std::string_view kResourceStream = "hal.resource";

// Where a reservation or uTask execution is.
inline constexpr std::array<std::string_view, 6> kPhases{"running", "paused", "done", "failed", "cancelled", "aborted"};
inline constexpr Limits kPhase = one_of(kPhases);

// A Resource's state (hal::ResourceState): base (x, y, θ), ptu (pan, tilt, zoom).
struct ResourceState {
  std::string resource;
  std::vector<double> pose;
  std::vector<double> variance;
  double stamp = 0;
  static constexpr auto fields() {
    return std::tuple{field("resource", &ResourceState::resource, kName), field("pose", &ResourceState::pose),
                      defaulted("variance", &ResourceState::variance, kNonNegative), field("stamp", &ResourceState::stamp)};
  }
  friend bool operator==(const ResourceState&, const ResourceState&) = default;
};

// ---- reservations ----------------------------------------------------------------------------

// Bring `resource` to `target`; the client names the reservation (unique per client) so a retry
// of the same request cannot start a second motion.
struct Reserve {
  static constexpr std::string_view kType = "hal.reserve";
  using Reply = Empty;
  std::string reservation;
  std::string resource;
  TargetSpec target;
  static constexpr auto fields() {
    return std::tuple{field("reservation", &Reserve::reservation, kName), field("resource", &Reserve::resource, kName),
                      field("target", &Reserve::target)};
  }
  friend bool operator==(const Reserve&, const Reserve&) = default;
};

template <class Self>
struct ReservationCommand {
  using Reply = Empty;
  std::string reservation;
  static constexpr auto fields() { return std::tuple{field("reservation", &Self::reservation, kName)}; }
  friend bool operator==(const ReservationCommand&, const ReservationCommand&) = default;
};
struct CancelReservation : ReservationCommand<CancelReservation> { static constexpr std::string_view kType = "hal.cancel"; };
struct PauseReservation : ReservationCommand<PauseReservation> { static constexpr std::string_view kType = "hal.pause"; };
struct ResumeReservation : ReservationCommand<ResumeReservation> { static constexpr std::string_view kType = "hal.resume"; };

struct ReservationInfo {
  std::string reservation;
  std::string resource;
  std::string owner;           // the node that asked
  TargetSpec target;
  std::string phase = "running";
  std::optional<ErrorInfo> error;
  double started = 0, ended = 0;
  static constexpr auto fields() {
    return std::tuple{field("reservation", &ReservationInfo::reservation, kName), field("resource", &ReservationInfo::resource, kName),
                      defaulted("owner", &ReservationInfo::owner), field("target", &ReservationInfo::target),
                      field("phase", &ReservationInfo::phase, kPhase), field("error", &ReservationInfo::error),
                      defaulted("started", &ReservationInfo::started), defaulted("ended", &ReservationInfo::ended)};
  }
  friend bool operator==(const ReservationInfo&, const ReservationInfo&) = default;
};

// ---- uTasks (thesis §6.2.2) ------------------------------------------------------------------

// Run one uTask node of an aPlan: `name` as in the aPlan (<RESOURCE>_uTask<Name>), inputs by
// the uTask's parameter names, already resolved by the interpreter.
struct StartUTask {
  static constexpr std::string_view kType = "hal.utask.start";
  using Reply = Empty;
  std::string execution;       // named by the client, as reservations are
  std::string name;
  std::string resource;
  ValueMap inputs;
  static constexpr auto fields() {
    return std::tuple{field("execution", &StartUTask::execution, kName), field("name", &StartUTask::name, kName),
                      defaulted("resource", &StartUTask::resource), defaulted("inputs", &StartUTask::inputs)};
  }
  friend bool operator==(const StartUTask&, const StartUTask&) = default;
};

template <class Self>
struct ExecutionCommand {
  using Reply = Empty;
  std::string execution;
  static constexpr auto fields() { return std::tuple{field("execution", &Self::execution, kName)}; }
  friend bool operator==(const ExecutionCommand&, const ExecutionCommand&) = default;
};
struct PauseUTask : ExecutionCommand<PauseUTask> { static constexpr std::string_view kType = "hal.utask.pause"; };
struct ResumeUTask : ExecutionCommand<ResumeUTask> { static constexpr std::string_view kType = "hal.utask.resume"; };
struct AbortUTask : ExecutionCommand<AbortUTask> { static constexpr std::string_view kType = "hal.utask.abort"; };

struct UTaskInfo {
  std::string execution;
  std::string name;
  std::string owner;
  std::string phase = "running";
  ValueMap outputs;            // set when done
  std::optional<ErrorInfo> error;
  double started = 0, ended = 0;
  static constexpr auto fields() {
    return std::tuple{field("execution", &UTaskInfo::execution, kName), field("name", &UTaskInfo::name, kName),
                      defaulted("owner", &UTaskInfo::owner), field("phase", &UTaskInfo::phase, kPhase),
                      defaulted("outputs", &UTaskInfo::outputs), field("error", &UTaskInfo::error),
                      defaulted("started", &UTaskInfo::started), defaulted("ended", &UTaskInfo::ended)};
  }
  friend bool operator==(const UTaskInfo&, const UTaskInfo&) = default;
};

// ---- Resource state and estimates ------------------------------------------------------------

struct GetResource {
  static constexpr std::string_view kType = "hal.resource";
  using Reply = ResourceState;
  std::string resource;
  static constexpr auto fields() { return std::tuple{field("resource", &GetResource::resource, kName)}; }
  friend bool operator==(const GetResource&, const GetResource&) = default;
};

struct EstimateInfo {
  double time = 0, variance = 0;
  bool reachable = true;
  static constexpr auto fields() {
    return std::tuple{field("time", &EstimateInfo::time, kNonNegative), field("variance", &EstimateInfo::variance, kNonNegative),
                      field("reachable", &EstimateInfo::reachable)};
  }
  friend bool operator==(const EstimateInfo&, const EstimateInfo&) = default;
};

// t_r, v_r for each target from `from` (default: the resource's state now), without moving.
struct Estimate {
  static constexpr std::string_view kType = "hal.estimate";
  struct Reply {
    std::vector<EstimateInfo> estimates;
    static constexpr auto fields() { return std::tuple{field("estimates", &Reply::estimates)}; }
    friend bool operator==(const Reply&, const Reply&) = default;
  };
  std::string resource;
  std::optional<std::vector<double>> from;
  std::vector<TargetSpec> targets;
  static constexpr auto fields() {
    return std::tuple{field("resource", &Estimate::resource, kName), field("from", &Estimate::from),
                      field("targets", &Estimate::targets)};
  }
  friend bool operator==(const Estimate&, const Estimate&) = default;
};

// ---- sensors ---------------------------------------------------------------------------------

struct PoseEstimate {
  static constexpr std::string_view kType = "hal.localization.pose", kEvent = "pose";
  double stamp = 0;
  Pose2D pose;
  std::array<double, 9> covariance{};
  Pose2D velocity;             // vx, vy (map frame), omega
  static constexpr auto fields() {
    return std::tuple{field("stamp", &PoseEstimate::stamp), field("pose", &PoseEstimate::pose),
                      defaulted("covariance", &PoseEstimate::covariance), defaulted("velocity", &PoseEstimate::velocity)};
  }
  friend bool operator==(const PoseEstimate&, const PoseEstimate&) = default;
};

// A planar scan; the ranges (float32, little-endian, `count` of them) are the one binary frame.
struct LaserScan {
  static constexpr std::string_view kType = "hal.laser.scan", kEvent = "scan";
  static constexpr int kFrames = 1;
  double stamp = 0;
  double angle_min = 0, angle_increment = 0;
  double range_min = 0.02, range_max = 5.6;
  std::uint64_t count = 0;
  Pose2D sensor_in_robot;
  Pose2D robot_pose;
  static constexpr auto fields() {
    return std::tuple{field("stamp", &LaserScan::stamp), field("angle_min", &LaserScan::angle_min),
                      field("angle_increment", &LaserScan::angle_increment),
                      field("range_min", &LaserScan::range_min, kNonNegative),
                      field("range_max", &LaserScan::range_max, kPositive), field("count", &LaserScan::count),
                      defaulted("sensor_in_robot", &LaserScan::sensor_in_robot), field("robot_pose", &LaserScan::robot_pose)};
  }
  friend bool operator==(const LaserScan&, const LaserScan&) = default;
};

// A camera frame (hal::Image); the BGR bytes (width × height × 3) are the one binary frame.
struct ImageInfo {
  static constexpr std::string_view kType = "hal.camera.image", kEvent = "image";
  static constexpr int kFrames = 1;
  double stamp = 0;
  std::int64_t width = 0, height = 0;
  double pan = 0, tilt = 0, zoom = 1;
  double hfov = 0;
  double camera_height = 0;
  Pose2D robot_pose;
  Pose2D ptu_in_robot;
  static constexpr auto fields() {
    return std::tuple{field("stamp", &ImageInfo::stamp), field("width", &ImageInfo::width, between(1.0, 8192.0)),
                      field("height", &ImageInfo::height, between(1.0, 8192.0)), field("pan", &ImageInfo::pan),
                      field("tilt", &ImageInfo::tilt), field("zoom", &ImageInfo::zoom, kPositive),
                      field("hfov", &ImageInfo::hfov, kPositive), defaulted("camera_height", &ImageInfo::camera_height),
                      field("robot_pose", &ImageInfo::robot_pose), defaulted("ptu_in_robot", &ImageInfo::ptu_in_robot)};
  }
  friend bool operator==(const ImageInfo&, const ImageInfo&) = default;
};

// A frame on demand (the camera stream runs only while someone asks for it).
struct Capture {
  static constexpr std::string_view kType = "hal.capture";
  using Reply = ImageInfo;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const Capture&, const Capture&) = default;
};

struct Scan {
  static constexpr std::string_view kType = "hal.scan";
  using Reply = LaserScan;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const Scan&, const Scan&) = default;
};

// The camera stream's demand: on while any client holds one (by name), like perception agents.
struct StreamCamera {
  static constexpr std::string_view kType = "hal.stream_camera";
  using Reply = Empty;
  std::string who;
  bool on = true;
  std::optional<double> rate_hz;
  static constexpr auto fields() {
    return std::tuple{field("who", &StreamCamera::who, kName), defaulted("on", &StreamCamera::on),
                      field("rate_hz", &StreamCamera::rate_hz, above_at_most(0.0, 60.0))};
  }
  friend bool operator==(const StreamCamera&, const StreamCamera&) = default;
};

struct Say {
  static constexpr std::string_view kType = "hal.say";
  using Reply = Empty;
  std::string text;
  static constexpr auto fields() { return std::tuple{field("text", &Say::text, length(1, 4096))}; }
  friend bool operator==(const Say&, const Say&) = default;
};

// ---- snapshot and exec events ----------------------------------------------------------------

struct HalState {
  StreamPosition position;     // of stream "hal.exec"
  std::string robot;
  std::string driver;
  std::vector<ResourceState> resources;
  std::vector<ReservationInfo> reservations;  // active ones and the recently ended
  std::vector<UTaskInfo> utasks;
  static constexpr auto fields() {
    return std::tuple{field("position", &HalState::position), field("robot", &HalState::robot),
                      field("driver", &HalState::driver), field("resources", &HalState::resources),
                      field("reservations", &HalState::reservations), field("utasks", &HalState::utasks)};
  }
  friend bool operator==(const HalState&, const HalState&) = default;
};

struct State {
  static constexpr std::string_view kType = "hal.state";
  using Reply = HalState;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const State&, const State&) = default;
};

struct ReservationEvent : ReservationInfo {
  static constexpr std::string_view kType = "hal.exec.reservation", kEvent = "reservation";
};
struct UTaskEvent : UTaskInfo {
  static constexpr std::string_view kType = "hal.exec.utask", kEvent = "utask";
};
struct ResourceEvent : ResourceState {
  static constexpr std::string_view kType = "hal.resource.state", kEvent = "state";
};

}  // namespace actionpool::proto::wire::hal
