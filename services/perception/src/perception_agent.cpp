#include "actionpool/perception/perception_agent.hpp"

#include <exception>
#include <utility>

namespace actionpool::perception {

std::string_view to_string(AgentState state) {
  switch (state) {
    case AgentState::Stopped: return "stopped";
    case AgentState::Running: return "running";
  }
  return "unknown";
}

PerceptionAgent::PerceptionAgent(std::string name, double period) : name_(std::move(name)), period_(period) {}

proto::Error PerceptionAgent::error(std::string message, proto::Severity severity) const {
  return proto::Error{std::move(message), severity, "perception agent " + name_};
}

// The hooks are the agent author's code: an exception there is reported like an error return,
// so one faulty agent never takes the perception process down.
proto::Status PerceptionAgent::start(double now) {
  if (state_ == AgentState::Running) return {};
  proto::Status err;
  try {
    err = on_start(now);
  } catch (const std::exception& e) {
    err = error(std::string("start threw: ") + e.what(), proto::Severity::Fatal);
  }
  if (!err.ok()) {
    last_error_ = err.error();
    return err;
  }
  state_ = AgentState::Running;
  return {};
}

proto::Status PerceptionAgent::step(double now) {
  if (state_ != AgentState::Running) return error("step() on a stopped agent");
  proto::Status err;
  try {
    err = on_step(now);
  } catch (const std::exception& e) {
    err = error(std::string("step threw: ") + e.what(), proto::Severity::Fatal);
  }
  ++steps_;
  if (!err.ok()) last_error_ = err.error();
  return err;
}

void PerceptionAgent::stop(double now) {
  if (state_ == AgentState::Stopped) return;
  try {
    on_stop(now);
  } catch (const std::exception& e) {
    last_error_ = error(std::string("stop threw: ") + e.what(), proto::Severity::Fatal);
  }
  state_ = AgentState::Stopped;
}

}  // namespace actionpool::perception
