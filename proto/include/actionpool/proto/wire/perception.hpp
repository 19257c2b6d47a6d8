#pragma once
// Messages of the perception service (node "perception"; thesis §5.5, SPEC §1.10,
// perception/attention_controller.hpp): an agent runs only while some EL or Action demands it;
// demands are counted per demander. Events on stream "perception.agent" (started, stopped,
// error) carry the agent's status, including who demands it.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/wire/common.hpp"

namespace actionpool::proto::wire::perception {

inline constexpr std::string_view kNode = "perception";
inline constexpr std::string_view kStream = "perception.agent";
inline constexpr std::array<std::string_view, 2> kAgentStates{"stopped", "running"};

// `who` names the EL or Action ("EL pool.base/3/1", "Action pool.ptu/12").
struct Demand {
  static constexpr std::string_view kType = "perception.demand";
  using Reply = Empty;
  std::string agent;
  std::string who;
  static constexpr auto fields() {
    return std::tuple{field("agent", &Demand::agent, kName), field("who", &Demand::who, length(1, 256))};
  }
  friend bool operator==(const Demand&, const Demand&) = default;
};

struct Release {
  static constexpr std::string_view kType = "perception.release";
  using Reply = Empty;
  std::string agent;
  std::string who;
  static constexpr auto fields() {
    return std::tuple{field("agent", &Release::agent, kName), field("who", &Release::who, length(1, 256))};
  }
  friend bool operator==(const Release&, const Release&) = default;
};

// Every demand `who` holds, on every agent (its EL or Action ended).
struct ReleaseAll {
  static constexpr std::string_view kType = "perception.release_all";
  struct Reply {
    std::int64_t released = 0;
    static constexpr auto fields() { return std::tuple{field("released", &Reply::released, kNonNegative)}; }
    friend bool operator==(const Reply&, const Reply&) = default;
  };
  std::string who;
  static constexpr auto fields() {
    return std::tuple{field("who", &ReleaseAll::who, length(1, 256))};
  }
  friend bool operator==(const ReleaseAll&, const ReleaseAll&) = default;
};

struct AgentStatus {
  std::string name;
  std::string state = "stopped";
  std::map<std::string, std::int64_t> demands;   // demander -> count
  std::uint64_t steps = 0;
  double period = 0;
  std::optional<ErrorInfo> last_error;
  std::string reason;                             // "running: demanded by EL a, Action 3"
  static constexpr auto fields() {
    return std::tuple{field("name", &AgentStatus::name, kName), field("state", &AgentStatus::state, one_of(kAgentStates)),
                      defaulted("demands", &AgentStatus::demands, at_least(1.0)), defaulted("steps", &AgentStatus::steps),
                      field("period", &AgentStatus::period, kNonNegative), field("last_error", &AgentStatus::last_error),
                      defaulted("reason", &AgentStatus::reason)};
  }
  friend bool operator==(const AgentStatus&, const AgentStatus&) = default;
};

struct Status {
  static constexpr std::string_view kType = "perception.status";
  struct Reply {
    std::vector<AgentStatus> agents;
    static constexpr auto fields() { return std::tuple{field("agents", &Reply::agents)}; }
    friend bool operator==(const Reply&, const Reply&) = default;
  };
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const Status&, const Status&) = default;
};

struct PerceptionState {
  StreamPosition position;
  std::vector<AgentStatus> agents;
  static constexpr auto fields() {
    return std::tuple{field("position", &PerceptionState::position), field("agents", &PerceptionState::agents)};
  }
  friend bool operator==(const PerceptionState&, const PerceptionState&) = default;
};

struct State {
  static constexpr std::string_view kType = "perception.state";
  using Reply = PerceptionState;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const State&, const State&) = default;
};

struct AgentChanged {
  AgentStatus agent;
  static constexpr auto fields() { return std::tuple{field("agent", &AgentChanged::agent)}; }
  friend bool operator==(const AgentChanged&, const AgentChanged&) = default;
};
struct AgentStarted : AgentChanged { static constexpr std::string_view kType = "perception.agent.started", kEvent = "started"; };
struct AgentStopped : AgentChanged { static constexpr std::string_view kType = "perception.agent.stopped", kEvent = "stopped"; };
struct AgentFailed : AgentChanged { static constexpr std::string_view kType = "perception.agent.error", kEvent = "error"; };

}  // namespace actionpool::proto::wire::perception
