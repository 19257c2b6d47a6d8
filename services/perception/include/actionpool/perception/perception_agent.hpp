#pragma once
// A perception agent (thesis §5.5, SPEC §1.10): one instance per perception process, turning sensor
// data into world-model observations. The framework (AttentionController) owns the lifecycle —
// Stopped -> start -> Running -> step ... -> stop -> Stopped — and the agent fills the hooks.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

enum class AgentState { Stopped, Running };
std::string_view to_string(AgentState state);

class PerceptionAgent {
 public:
  // `period`: seconds between steps while running (the sensor's rate; a step without new sensor
  // data is cheap and writes nothing).
  PerceptionAgent(std::string name, double period);
  virtual ~PerceptionAgent() = default;
  PerceptionAgent(const PerceptionAgent&) = delete;
  PerceptionAgent& operator=(const PerceptionAgent&) = delete;

  const std::string& name() const { return name_; }
  double period() const { return period_; }
  AgentState state() const { return state_; }
  bool running() const { return state_ == AgentState::Running; }
  std::uint64_t steps() const { return steps_; }
  const std::optional<proto::Error>& last_error() const { return last_error_; }

  // Lifecycle. start() on a running agent and stop() on a stopped one do nothing; step() on a
  // stopped agent is refused with an error (the framework never does it). Hook errors are kept in
  // last_error(); a failed start leaves the agent stopped.
  proto::Status start(double now);
  proto::Status step(double now);
  void stop(double now);

 protected:
  virtual proto::Status on_start(double /*now*/) { return {}; }
  virtual proto::Status on_step(double now) = 0;
  virtual void on_stop(double /*now*/) {}
  proto::Error error(std::string message, proto::Severity severity = proto::Severity::Recoverable) const;

 private:
  std::string name_;
  double period_;
  AgentState state_ = AgentState::Stopped;
  std::uint64_t steps_ = 0;
  std::optional<proto::Error> last_error_;
};

}  // namespace actionpool::perception
