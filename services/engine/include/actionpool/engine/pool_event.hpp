#pragma once
// What an Action pool reports to the outside: one PoolEvent per state change, delivered to every
// PoolObserver on the pool's EventLoop. A Selected event carries the λ terms of every candidate
// (thesis eq. 5.1) so a UI can show why the winner won.
#include <span>
#include <string>
#include <string_view>

#include "actionpool/proto/error.hpp"
#include "actionpool/proto/model.hpp"

namespace actionpool::engine {

using proto::Id;

// The terms of eq. 5.1 for one candidate of one selection.
//   λ = p + exp(−t / t_ave)
//   t = t_p + t_r + sqrt(v_p + v_r)              running Action (t_r = 0 once reserved)
//   t = t_p + t_r + t_w + sqrt(v_p + v_r + v_w)  every other Action
struct CandidateTerms {
  Id action = 0;
  Id task = 0;
  double p = 0;        // priority incl. focus bonus and aging
  double t_p = 0, v_p = 0;
  double t_r = 0, v_r = 0;
  double t_w = 0, v_w = 0;
  double t_ave = 0;
  double t = 0;
  double lambda = 0;   // eq. 5.1
  double score = 0;    // what the policy ranks: λ, or λ minus the exploration penalty
  bool running = false;
  bool reachable = true;  // false: the resource cannot reach the target; not selectable
};

enum class EventKind {
  TaskAdded, TaskCompleted, TaskFailed, TaskRemoved, TaskPaused, TaskResumed, TaskRestarted,
  PriorityChanged,
  ActionAdded, Selected, Reserving, Reserved, Started, Interrupted, Completed, Failed, Removed,
  RemoteSent, RemoteDone,
  PoolPaused, PoolResumed, PolicyChanged,
  ElStarted, ElStopped,
  Error,
};
std::string_view to_string(EventKind kind);

struct PoolEvent {
  EventKind kind = EventKind::Error;
  double time = 0;           // robot time
  std::string pool;          // the pool's resource name
  Id task = 0;
  Id action = 0;
  std::string name;          // Action or Task name
  std::string detail;        // e.g. the abort stage of an interruption, the new policy
  std::optional<proto::Error> error;
  // Selected only; valid during the call. chosen points into candidates.
  std::span<const CandidateTerms> candidates;
  const CandidateTerms* chosen = nullptr;
};

// Called synchronously on the pool's loop; must not call back into the pool (post instead).
class PoolObserver {
 public:
  virtual ~PoolObserver() = default;
  virtual void on_event(const PoolEvent& event) = 0;
};

}  // namespace actionpool::engine
