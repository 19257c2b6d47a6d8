#include "actionpool/perception/attention_controller.hpp"

namespace actionpool::perception {

namespace {
proto::Error attention_error(std::string message) {
  return proto::Error{std::move(message), proto::Severity::Recoverable, "attention control"};
}
}  // namespace

AttentionController::AttentionController(hal::EventLoop& loop) : loop_(loop) {}

AttentionController::~AttentionController() {
  for (auto& slot : slots_) {
    if (slot.timer) loop_.cancel(*slot.timer);
    slot.agent->stop(loop_.now());
  }
}

proto::Status AttentionController::add(PerceptionAgent& agent) {
  if (find(agent.name())) return attention_error("a perception agent named '" + agent.name() + "' is already added");
  if (!(agent.period() > 0))
    return attention_error("perception agent '" + agent.name() + "' has period " + std::to_string(agent.period()) +
                           "; it must be > 0 s");
  slots_.push_back(Slot{&agent, {}, std::nullopt, 0});
  return {};
}

AttentionController::Slot* AttentionController::find(std::string_view agent) {
  for (auto& s : slots_)
    if (s.agent->name() == agent) return &s;
  return nullptr;
}

const AttentionController::Slot* AttentionController::find(std::string_view agent) const {
  for (const auto& s : slots_)
    if (s.agent->name() == agent) return &s;
  return nullptr;
}

proto::Status AttentionController::demand(std::string_view agent, std::string_view who) {
  Slot* slot = find(agent);
  if (!slot) return attention_error("unknown perception agent '" + std::string(agent) + "'");
  if (who.empty()) return attention_error("a demand on '" + std::string(agent) + "' must name who demands it");
  ++slot->demands[std::string(who)];
  update(*slot);
  return {};
}

proto::Status AttentionController::release(std::string_view agent, std::string_view who) {
  Slot* slot = find(agent);
  if (!slot) return attention_error("unknown perception agent '" + std::string(agent) + "'");
  auto it = slot->demands.find(std::string(who));
  if (it == slot->demands.end())
    return attention_error("'" + std::string(who) + "' holds no demand on perception agent '" + std::string(agent) + "'");
  if (--it->second == 0) slot->demands.erase(it);
  update(*slot);
  return {};
}

int AttentionController::release_all(std::string_view who) {
  int n = 0;
  for (auto& slot : slots_) {
    auto it = slot.demands.find(std::string(who));
    if (it == slot.demands.end()) continue;
    n += it->second;
    slot.demands.erase(it);
    update(slot);
  }
  return n;
}

void AttentionController::update(Slot& slot) {
  const bool wanted = !slot.demands.empty();
  if (wanted && !slot.agent->running()) {
    // A failed start (no sensor yet) is retried at the agent's period while the demand lasts; the
    // agent keeps its error in last_error(), which status() reports.
    static_cast<void>(slot.agent->start(loop_.now()));
    slot.next_due = loop_.now() + (slot.agent->running() ? 0.0 : slot.agent->period());
    schedule(slot);
  } else if (!wanted) {
    if (slot.timer) loop_.cancel(*slot.timer);
    slot.timer.reset();
    slot.agent->stop(loop_.now());
  }
}

void AttentionController::schedule(Slot& slot) {
  if (slot.timer) loop_.cancel(*slot.timer);
  const auto index = static_cast<std::size_t>(&slot - slots_.data());
  slot.timer = loop_.call_at(slot.next_due, [this, index] { tick(index); });
}

void AttentionController::tick(std::size_t index) {
  Slot& slot = slots_[index];
  slot.timer.reset();
  if (slot.demands.empty()) return;
  const double now = loop_.now();
  // Errors stay in the agent's last_error() (reported by status()); the schedule goes on.
  if (!slot.agent->running()) {
    static_cast<void>(slot.agent->start(now));
  }
  if (slot.agent->running()) static_cast<void>(slot.agent->step(now));
  // Fixed rate without drift; a step that overran its period is not caught up in a burst.
  slot.next_due += slot.agent->period();
  if (slot.next_due <= now) slot.next_due = now + slot.agent->period();
  schedule(slot);
}

bool AttentionController::running(std::string_view agent) const {
  const Slot* slot = find(agent);
  return slot && slot->agent->running();
}

AgentStatus AttentionController::describe(const Slot& slot) const {
  AgentStatus s;
  s.name = slot.agent->name();
  s.state = slot.agent->state();
  s.demands = slot.demands;
  s.steps = slot.agent->steps();
  s.period = slot.agent->period();
  s.last_error = slot.agent->last_error();
  if (slot.demands.empty()) {
    s.reason = "stopped: no demand";
  } else {
    std::string who;
    for (const auto& [name, count] : slot.demands) {
      if (!who.empty()) who += ", ";
      who += name;
      if (count > 1) who += " (x" + std::to_string(count) + ")";
    }
    if (slot.agent->running())
      s.reason = "running: demanded by " + who;
    else
      s.reason = "demanded by " + who + " but not started: " +
                 (slot.agent->last_error() ? slot.agent->last_error()->message : std::string("start pending"));
  }
  return s;
}

std::optional<AgentStatus> AttentionController::status(std::string_view agent) const {
  const Slot* slot = find(agent);
  if (!slot) return std::nullopt;
  return describe(*slot);
}

std::vector<AgentStatus> AttentionController::status() const {
  std::vector<AgentStatus> out;
  out.reserve(slots_.size());
  for (const auto& s : slots_) out.push_back(describe(s));
  return out;
}

}  // namespace actionpool::perception
