#pragma once
// uTask (thesis §6.2.2): an atomic operation through the HAL that can be executed, paused,
// resumed and aborted, and ends in success or an error string with a severity. The framework
// (the aPlan interpreter) owns the state machine; a uTask only fills the hooks below, and is
// stepped on the pool's EventLoop when it asks to be (Step::running(wake_at)) or when wake() is called.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/proto/error.hpp"
#include "actionpool/proto/value.hpp"

namespace actionpool::hal {

class Robot;

struct Step {
  enum class Kind { Running, Done, Failed } kind = Kind::Done;
  double wake_at = 0;        // Running: when to step again (robot time); <= now means "next turn"
  proto::Error error;        // Failed
  static Step running(double wake_at) { return {Kind::Running, wake_at, {}}; }
  static Step done() { return {Kind::Done, 0, {}}; }
  static Step fail(std::string message, proto::Severity severity = proto::Severity::Fatal) {
    return {Kind::Failed, 0, {std::move(message), severity, {}}};
  }
};

struct UTaskContext {
  EventLoop& loop;
  Robot& robot;                  // devices and services of this robot
  proto::ValueMap inputs;        // the node's Parameters, by uTask parameter name, resolved
  proto::ValueMap outputs;       // results by ReturnValue name; copied to plan variables on Done
  std::function<void()> wake;    // ask to be stepped on the next loop turn (from async callbacks)
  std::string resource;          // the node's category, e.g. "base" / "PS" / "ptu"
};

class UTask {
 public:
  virtual ~UTask() = default;
  virtual Step start(UTaskContext& ctx) = 0;
  virtual Step step(UTaskContext& ctx) = 0;
  virtual void pause(UTaskContext&) {}   // go to a safe state and hold
  virtual void resume(UTaskContext&) {}
  virtual void abort(UTaskContext&) {}   // interruption routine: wind down safely
};

// Parameter a uTask expects; used by validation and documentation.
struct UTaskParam {
  std::string name;
  proto::ValueType type = proto::ValueType::Unknown;
  bool required = false;
  std::string description;
  std::optional<double> minimum = std::nullopt;  // a number below it is refused before the plan runs
};

struct UTaskInfo {
  std::string name;        // "Sleep" for PS_uTaskSleep
  std::string category;    // resource it mainly uses; "" = usable from any category
  std::string description;
  std::vector<UTaskParam> params;
  std::vector<UTaskParam> returns;
};

// Registry keyed by uTask name; nodes are named <CATEGORY>_uTask<Name>.
class UTaskRegistry {
 public:
  using Factory = std::function<std::unique_ptr<UTask>()>;
  void add(UTaskInfo info, Factory factory);
  // node_name like "PS_uTaskSleep": nullptr if no uTask of that name exists.
  std::unique_ptr<UTask> create(std::string_view node_name) const;
  const UTaskInfo* info(std::string_view node_name) const;
  std::vector<UTaskInfo> list() const;
  // Split "PS_uTaskSleep" into {"PS", "Sleep"}; nullopt if the name does not follow the pattern.
  static std::optional<std::pair<std::string, std::string>> split_name(std::string_view node_name);

 private:
  struct Entry {
    UTaskInfo info;
    Factory factory;
  };
  std::vector<Entry> entries_;
  const Entry* find(std::string_view node_name) const;
};

}  // namespace actionpool::hal
