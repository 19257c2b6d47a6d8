// Stable names of the engine's enums, as the query API and the event stream show them.
#include <cctype>
#include <string>

#include "actionpool/engine/action_pool.hpp"
#include "actionpool/engine/pool_event.hpp"
#include "actionpool/engine/selection_policy.hpp"

namespace actionpool::engine {

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::TaskAdded: return "task_added";
    case EventKind::TaskCompleted: return "task_completed";
    case EventKind::TaskFailed: return "task_failed";
    case EventKind::TaskRemoved: return "task_removed";
    case EventKind::TaskPaused: return "task_paused";
    case EventKind::TaskResumed: return "task_resumed";
    case EventKind::TaskRestarted: return "task_restarted";
    case EventKind::PriorityChanged: return "priority_changed";
    case EventKind::ActionAdded: return "added";
    case EventKind::Selected: return "selected";
    case EventKind::Reserving: return "reserving";
    case EventKind::Reserved: return "reserved";
    case EventKind::Started: return "started";
    case EventKind::Interrupted: return "interrupted";
    case EventKind::Completed: return "completed";
    case EventKind::Failed: return "failed";
    case EventKind::Removed: return "removed";
    case EventKind::RemoteSent: return "remote_sent";
    case EventKind::RemoteDone: return "remote_done";
    case EventKind::PoolPaused: return "paused";
    case EventKind::PoolResumed: return "resumed";
    case EventKind::PolicyChanged: return "policy_changed";
    case EventKind::ElStarted: return "el_started";
    case EventKind::ElStopped: return "el_stopped";
    case EventKind::Error: return "error";
  }
  return "unknown";
}

std::string_view to_string(SelectionPolicy policy) {
  switch (policy) {
    case SelectionPolicy::Greedy: return "greedy";
    case SelectionPolicy::Roulette: return "roulette";
    case SelectionPolicy::Exploratory: return "exploratory";
  }
  return "greedy";
}

std::optional<SelectionPolicy> parse_selection_policy(std::string_view text) {
  std::string t;
  for (char c : text) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (t == "greedy") return SelectionPolicy::Greedy;
  if (t == "roulette") return SelectionPolicy::Roulette;
  if (t == "exploratory") return SelectionPolicy::Exploratory;
  return std::nullopt;
}

std::string_view to_string(ActionStatus status) {
  switch (status) {
    case ActionStatus::Waiting: return "waiting";
    case ActionStatus::Reserving: return "reserving";
    case ActionStatus::ElStart: return "el_start";
    case ActionStatus::Running: return "running";
    case ActionStatus::ElFinal: return "el_final";
    case ActionStatus::Sending: return "sending";
    case ActionStatus::RemotePending: return "remote_pending";
    case ActionStatus::Placeholder: return "placeholder";
  }
  return "unknown";
}

std::string_view to_string(TaskStatus status) {
  switch (status) {
    case TaskStatus::Active: return "active";
    case TaskStatus::Paused: return "paused";
    case TaskStatus::Idle: return "idle";
    case TaskStatus::Completed: return "completed";
    case TaskStatus::Failed: return "failed";
    case TaskStatus::Removed: return "removed";
  }
  return "unknown";
}

}  // namespace actionpool::engine
