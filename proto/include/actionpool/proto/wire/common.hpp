#pragma once
// Wire records every service shares, and the messages every node answers (node.ping) or sends
// (heartbeat). A request type T has `kType` and `using Reply`; an event type has `kType` and
// `kEvent` (its topic is "<stream>.<kEvent>"). Binary frames after the JSON: `kFrames` (-1: any).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/model.hpp"
#include "actionpool/proto/wire/codec.hpp"

namespace actionpool::proto::wire {

inline constexpr Limits kNonNegative = at_least(0.0);
inline constexpr Limits kPositive = above(0.0);
inline constexpr Limits kProbability = between(0.0, 1.0);
inline constexpr Limits kIdLimits = at_least(1.0);          // pool Task / Action ids
inline constexpr Limits kObjectId = at_least(0.0);          // world-model ids (0 world, 1 robot)
inline constexpr Limits kName = length(1, 128);

// No fields: the body {} of many replies.
struct Empty {
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const Empty&, const Empty&) = default;
};

// proto::Error on the wire: {"code","message","source","severity"}.
struct ErrorInfo {
  ErrorCode code = ErrorCode::Failed;
  std::string message;
  std::string source;
  Severity severity = Severity::Fatal;
  static constexpr auto fields() {
    return std::tuple{field("code", &ErrorInfo::code), field("message", &ErrorInfo::message),
                      defaulted("source", &ErrorInfo::source), defaulted("severity", &ErrorInfo::severity)};
  }
  static ErrorInfo from(const Error& e) { return {e.code, e.message, e.source, e.severity}; }
  Error to_error() const { return Error{message, severity, source, code}; }
  friend bool operator==(const ErrorInfo&, const ErrorInfo&) = default;
};

// A pool's answer naming what it created.
struct TaskRef {
  Id task = 0;
  static constexpr auto fields() { return std::tuple{field("task", &TaskRef::task, kIdLimits)}; }
  friend bool operator==(const TaskRef&, const TaskRef&) = default;
};
struct ActionRef {
  Id action = 0;
  Id task = 0;
  static constexpr auto fields() {
    return std::tuple{field("action", &ActionRef::action, kIdLimits), field("task", &ActionRef::task, kIdLimits)};
  }
  friend bool operator==(const ActionRef&, const ActionRef&) = default;
};

// Where a subscriber's replica stands: a `*.state` reply's first fields (the Clone pattern).
// The snapshot is the state after event `seq` of `stream` in the publisher's `incarnation`.
struct StreamPosition {
  std::string stream;
  std::uint64_t seq = 0;
  std::string incarnation;
  static constexpr auto fields() {
    return std::tuple{field("stream", &StreamPosition::stream, kName), field("seq", &StreamPosition::seq),
                      field("incarnation", &StreamPosition::incarnation, kName)};
  }
  friend bool operator==(const StreamPosition&, const StreamPosition&) = default;
};

// ---- node.ping: is it there, who is it ------------------------------------------------------

struct NodeInfo {
  std::string node;          // e.g. "pool.base"
  std::string incarnation;   // changes on every start
  std::int64_t pid = 0;
  double time = 0;           // robot time now
  double uptime = 0;         // wall seconds since start
  double time_scale = 1;
  std::string requests;      // bound endpoints (as connectable addresses)
  std::string events;
  std::vector<std::string> serves;           // request types it answers
  std::map<std::string, std::uint64_t> streams;  // last seq per event stream
  static constexpr auto fields() {
    return std::tuple{field("node", &NodeInfo::node, kName), field("incarnation", &NodeInfo::incarnation, kName),
                      field("pid", &NodeInfo::pid, kNonNegative), field("time", &NodeInfo::time),
                      field("uptime", &NodeInfo::uptime, kNonNegative), field("time_scale", &NodeInfo::time_scale, kPositive),
                      defaulted("requests", &NodeInfo::requests), defaulted("events", &NodeInfo::events),
                      defaulted("serves", &NodeInfo::serves), defaulted("streams", &NodeInfo::streams)};
  }
  friend bool operator==(const NodeInfo&, const NodeInfo&) = default;
};

struct Ping {
  static constexpr std::string_view kType = "node.ping";
  using Reply = NodeInfo;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const Ping&, const Ping&) = default;
};

// ---- heartbeat: published by every node on topic "hb.<node>" --------------------------------

struct Heartbeat {
  static constexpr std::string_view kType = "heartbeat";
  static constexpr std::string_view kEvent = "heartbeat";
  std::string node;
  std::string incarnation;
  std::int64_t pid = 0;
  double interval = 1;       // wall seconds until the next one
  bool stopping = false;     // the last one, sent on a clean shutdown
  std::map<std::string, std::uint64_t> streams;  // last seq per stream: a lost tail shows as a gap
  static constexpr auto fields() {
    return std::tuple{field("node", &Heartbeat::node, kName), field("incarnation", &Heartbeat::incarnation, kName),
                      field("pid", &Heartbeat::pid, kNonNegative), field("interval", &Heartbeat::interval, kPositive),
                      defaulted("stopping", &Heartbeat::stopping), defaulted("streams", &Heartbeat::streams)};
  }
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

inline std::string heartbeat_topic(std::string_view node) { return "hb." + std::string(node); }

// ---- records several services use -----------------------------------------------------------

// A target object of a Task (thesis Table 6.2 Target parameter).
struct TargetInfo {
  Id id = 0;
  std::string name;
  static constexpr auto fields() {
    return std::tuple{field("id", &TargetInfo::id, kObjectId), defaulted("name", &TargetInfo::name)};
  }
  friend bool operator==(const TargetInfo&, const TargetInfo&) = default;
};

// Where a resource should go (SPEC §1.1): an object, or a location with tolerances.
struct TargetSpec {
  std::optional<Id> object;
  std::vector<double> location;
  std::vector<double> sigma;
  static constexpr auto fields() {
    return std::tuple{field("object", &TargetSpec::object, kObjectId), defaulted("location", &TargetSpec::location),
                      defaulted("sigma", &TargetSpec::sigma, kNonNegative)};
  }
  std::optional<FieldError> validate() const {
    if (!object && location.empty()) return FieldError{"", "give an object or a location"};
    return std::nullopt;
  }
  static Json schema_rules() {
    return {{"anyOf", Json::array({{{"required", {"object"}}},
                                   {{"required", {"location"}}, {"properties", {{"location", {{"minItems", 1}}}}}}})}};
  }
  friend bool operator==(const TargetSpec&, const TargetSpec&) = default;
};

struct Point {
  double x = 0, y = 0, z = 0;
  static constexpr auto fields() {
    return std::tuple{field("x", &Point::x), field("y", &Point::y), defaulted("z", &Point::z)};
  }
  friend bool operator==(const Point&, const Point&) = default;
};

// A planar pose with its 3x3 covariance of (x, y, theta), row-major.
struct Pose2D {
  double x = 0, y = 0, theta = 0;
  static constexpr auto fields() {
    return std::tuple{field("x", &Pose2D::x), field("y", &Pose2D::y), field("theta", &Pose2D::theta)};
  }
  friend bool operator==(const Pose2D&, const Pose2D&) = default;
};

template <> struct EnumNames<RemoteKind> {
  static constexpr std::array<std::pair<RemoteKind, std::string_view>, 4> values{{
      {RemoteKind::None, "none"}, {RemoteKind::Unmonitored, "unmonitored"},
      {RemoteKind::Monitored, "monitored"}, {RemoteKind::Mutual, "mutual"}}};
};
template <> struct EnumNames<TriggerType> {
  static constexpr std::array<std::pair<TriggerType, std::string_view>, 2> values{{
      {TriggerType::Above, "above"}, {TriggerType::Below, "below"}}};
};

}  // namespace actionpool::proto::wire
