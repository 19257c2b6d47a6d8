#pragma once
// Messages of the listener service (node "listener"; thesis §5.3, SPEC §1.5): Event Listeners
// started and stopped by pools (ELstart / ELfinal through the engine's ElPort), added and removed
// by users, their thresholds changed; the `listener.state` snapshot. Events on stream "el":
// el.started, el.stopped, el.value (each evaluation's value, for dashboards), el.triggered,
// el.error. An EL is named by (pool, task, el): EL_ID within its Task of that pool; task 0 is
// an independent EL.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/wire/common.hpp"
#include "actionpool/proto/wire/pool.hpp"

namespace actionpool::proto::wire::listener {

inline constexpr std::string_view kNode = "listener";
inline constexpr std::string_view kStream = "el";

struct ElKey {
  std::string pool;
  Id task = 0;
  std::int64_t el = 0;
  static constexpr auto fields() {
    return std::tuple{field("pool", &ElKey::pool, kName), field("task", &ElKey::task, kNonNegative),
                      field("el", &ElKey::el, kNonNegative)};
  }
  friend bool operator==(const ElKey&, const ElKey&) = default;
  friend auto operator<=>(const ElKey&, const ElKey&) = default;
};

// An EL definition (ELheader, proto::ElDef): `kind` is the registered C++ EL kind (exeFilename
// without extension, e.g. human_too_close).
struct ElSpec {
  std::string kind;
  double threshold = 0;
  std::optional<Id> object;
  TriggerType type = TriggerType::Above;
  std::optional<double> rate_hz;
  std::string description;
  std::vector<pool::ResponseCommand> responses;
  static constexpr auto fields() {
    return std::tuple{field("kind", &ElSpec::kind, kName), field("threshold", &ElSpec::threshold),
                      field("object", &ElSpec::object, kObjectId), defaulted("type", &ElSpec::type),
                      field("rate_hz", &ElSpec::rate_hz, kPositive), defaulted("description", &ElSpec::description),
                      defaulted("responses", &ElSpec::responses)};
  }
  static ElSpec from(const ElDef& d);
  ElDef to_def() const;
  friend bool operator==(const ElSpec&, const ElSpec&) = default;
};

// From a pool (engine ElCommand Start): the Action `action` of Task `key.task` starts EL `key.el`.
struct StartEl {
  static constexpr std::string_view kType = "listener.start_el";
  using Reply = Empty;
  ElKey key;
  Id action = 0;
  ElSpec spec;
  std::string filename;   // as written in the interaction, for messages
  static constexpr auto fields() {
    return std::tuple{field("key", &StartEl::key), defaulted("action", &StartEl::action, kNonNegative),
                      field("spec", &StartEl::spec), defaulted("filename", &StartEl::filename)};
  }
  friend bool operator==(const StartEl&, const StartEl&) = default;
};

struct StopEl {
  static constexpr std::string_view kType = "listener.stop_el";
  using Reply = Empty;
  ElKey key;
  static constexpr auto fields() { return std::tuple{field("key", &StopEl::key)}; }
  friend bool operator==(const StopEl&, const StopEl&) = default;
};

// From a user: an EL by file name or definition; `key.task` 0 makes it independent.
struct AddEl {
  static constexpr std::string_view kType = "listener.add_el";
  using Reply = ElKey;
  std::string pool;                // where its responses go
  Id task = 0;
  std::optional<std::int64_t> el;  // EL_ID; the next free one when absent
  std::optional<std::string> filename;
  std::optional<ElSpec> spec;
  static constexpr auto fields() {
    return std::tuple{field("pool", &AddEl::pool, kName), defaulted("task", &AddEl::task, kNonNegative),
                      field("el", &AddEl::el, kNonNegative), field("filename", &AddEl::filename, kName),
                      field("spec", &AddEl::spec)};
  }
  std::optional<FieldError> validate() const {
    if (filename.has_value() == spec.has_value()) return FieldError{"", "give exactly one of filename or spec"};
    return std::nullopt;
  }
  static Json schema_rules() {
    return {{"oneOf", Json::array({{{"required", {"filename"}}}, {{"required", {"spec"}}}})}};
  }
  friend bool operator==(const AddEl&, const AddEl&) = default;
};

struct RemoveEl {
  static constexpr std::string_view kType = "listener.remove_el";
  using Reply = Empty;
  ElKey key;
  static constexpr auto fields() { return std::tuple{field("key", &RemoveEl::key)}; }
  friend bool operator==(const RemoveEl&, const RemoveEl&) = default;
};

struct SetThreshold {
  static constexpr std::string_view kType = "listener.set_threshold";
  using Reply = Empty;
  ElKey key;
  double threshold = 0;
  static constexpr auto fields() {
    return std::tuple{field("key", &SetThreshold::key), field("threshold", &SetThreshold::threshold)};
  }
  friend bool operator==(const SetThreshold&, const SetThreshold&) = default;
};

// An EL as the listener runs it.
struct ElInfo {
  ElKey key;
  Id action = 0;
  ElSpec spec;
  std::optional<double> value;     // the latest evaluation
  bool armed = true;               // false after triggering until the value crosses back (re-arm)
  std::uint64_t evaluations = 0;
  std::uint64_t triggers = 0;
  std::optional<ErrorInfo> error;
  std::vector<std::string> demands;  // perception agents it demands
  static constexpr auto fields() {
    return std::tuple{field("key", &ElInfo::key), defaulted("action", &ElInfo::action, kNonNegative),
                      field("spec", &ElInfo::spec), field("value", &ElInfo::value), defaulted("armed", &ElInfo::armed),
                      defaulted("evaluations", &ElInfo::evaluations), defaulted("triggers", &ElInfo::triggers),
                      field("error", &ElInfo::error), defaulted("demands", &ElInfo::demands)};
  }
  friend bool operator==(const ElInfo&, const ElInfo&) = default;
};

struct ListEls {
  static constexpr std::string_view kType = "listener.list";
  struct Reply {
    std::vector<ElInfo> els;
    static constexpr auto fields() { return std::tuple{field("els", &Reply::els)}; }
    friend bool operator==(const Reply&, const Reply&) = default;
  };
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const ListEls&, const ListEls&) = default;
};

struct ListenerState {
  StreamPosition position;
  std::vector<ElInfo> els;
  static constexpr auto fields() {
    return std::tuple{field("position", &ListenerState::position), field("els", &ListenerState::els)};
  }
  friend bool operator==(const ListenerState&, const ListenerState&) = default;
};

struct State {
  static constexpr std::string_view kType = "listener.state";
  using Reply = ListenerState;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const State&, const State&) = default;
};

// ---- events (stream "el") --------------------------------------------------------------------

// el.started / el.stopped / el.error: the EL as it is now.
struct ElChanged {
  ElInfo el;
  std::string reason;
  static constexpr auto fields() { return std::tuple{field("el", &ElChanged::el), defaulted("reason", &ElChanged::reason)}; }
  friend bool operator==(const ElChanged&, const ElChanged&) = default;
};
struct Started : ElChanged { static constexpr std::string_view kType = "el.started", kEvent = "started"; };
struct Stopped : ElChanged { static constexpr std::string_view kType = "el.stopped", kEvent = "stopped"; };
struct Failed : ElChanged { static constexpr std::string_view kType = "el.error", kEvent = "error"; };

// el.value: one evaluation, so a dashboard can draw the value against the threshold.
struct ElValue {
  static constexpr std::string_view kType = "el.value", kEvent = "value";
  ElKey key;
  double time = 0;
  double value = 0;
  double threshold = 0;
  static constexpr auto fields() {
    return std::tuple{field("key", &ElValue::key), field("time", &ElValue::time), field("value", &ElValue::value),
                      field("threshold", &ElValue::threshold)};
  }
  friend bool operator==(const ElValue&, const ElValue&) = default;
};

// el.triggered: the value crossed the threshold; the responses go to the pools.
struct Triggered {
  static constexpr std::string_view kType = "el.triggered", kEvent = "triggered";
  ElKey key;
  double time = 0;
  double value = 0;
  double threshold = 0;
  std::vector<pool::ResponseCommand> responses;
  static constexpr auto fields() {
    return std::tuple{field("key", &Triggered::key), field("time", &Triggered::time), field("value", &Triggered::value),
                      field("threshold", &Triggered::threshold), defaulted("responses", &Triggered::responses)};
  }
  friend bool operator==(const Triggered&, const Triggered&) = default;
};

}  // namespace actionpool::proto::wire::listener
