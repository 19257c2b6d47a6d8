#pragma once
// Attention control (SPEC §1.10, beyond the thesis, which left agent scheduling "for future work",
// §5.5): an agent runs only while some active Event Listener or Action demands its output. Demands
// are counted per agent and per demander; the first demand starts the agent, the last release
// stops it. Running agents are stepped on the EventLoop at their period. Call from the loop thread.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/perception/perception_agent.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

// Which agent runs and why (for the API and dashboard).
struct AgentStatus {
  std::string name;
  AgentState state = AgentState::Stopped;
  std::map<std::string, int> demands;  // demander ("EL human_too_close", "Action 12") -> count
  std::uint64_t steps = 0;
  double period = 0;
  std::optional<proto::Error> last_error;
  std::string reason;  // "running: demanded by EL a, Action 3" / "stopped: no demand"
};

class AttentionController {
 public:
  explicit AttentionController(hal::EventLoop& loop);
  ~AttentionController();  // stops every running agent and cancels its timer
  AttentionController(const AttentionController&) = delete;
  AttentionController& operator=(const AttentionController&) = delete;

  // The agent must outlive the controller. A second agent with the same name is refused.
  proto::Status add(PerceptionAgent& agent);

  // `who` names the EL or Action; demands nest (two demands need two releases).
  proto::Status demand(std::string_view agent, std::string_view who);
  proto::Status release(std::string_view agent, std::string_view who);
  // An EL or Action ended: drop every demand it holds, on every agent. Returns how many.
  int release_all(std::string_view who);

  bool running(std::string_view agent) const;
  std::optional<AgentStatus> status(std::string_view agent) const;
  std::vector<AgentStatus> status() const;  // in the order agents were added

 private:
  struct Slot {
    PerceptionAgent* agent = nullptr;
    std::map<std::string, int> demands;
    std::optional<hal::EventLoop::TimerId> timer;
    double next_due = 0;
  };
  Slot* find(std::string_view agent);
  const Slot* find(std::string_view agent) const;
  void update(Slot& slot);  // start or stop to match the demand
  void schedule(Slot& slot);
  void tick(std::size_t index);
  AgentStatus describe(const Slot& slot) const;

  hal::EventLoop& loop_;
  std::vector<Slot> slots_;
};

}  // namespace actionpool::perception
