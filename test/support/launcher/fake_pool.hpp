#pragma once
// A fake Action pool and listener for the command-line client's tests until (and beside) the real
// services: the pool.* requests the CLI sends, answered from a small in-memory model with the
// real wire types, and a pool event per change; unknown Task names are not_found, like a pool.
#include <map>
#include <string>

#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/runtime/node.hpp"

namespace actionpool::test {

class FakePool {
 public:
  FakePool(runtime::Node& node, std::string resource) : node_(node), name_(std::move(resource)) {
    namespace wp = proto::wire::pool;
    using proto::ErrorCode;
    using proto::make_error;
    node.handle<wp::AddTask>([this](const wp::AddTask& r, runtime::RequestContext&) -> proto::Result<proto::wire::TaskRef> {
      if (!r.name || r.name->rfind("nope", 0) == 0)
        return make_error(ErrorCode::NotFound, "no Task file '" + r.name.value_or("") + "' in the library");
      wp::TaskInfo t;
      t.id = next_++;
      t.name = *r.name;
      t.priority = r.priority.value_or(1.0);
      tasks_[t.id] = t;
      publish("task_added", t.id, t.name);
      return proto::wire::TaskRef{t.id};
    });
    node.handle<wp::ListTasks>([this](const wp::ListTasks&, runtime::RequestContext&) -> proto::Result<wp::ListTasks::Reply> {
      wp::ListTasks::Reply out;
      for (const auto& [id, t] : tasks_) out.tasks.push_back(t);
      return out;
    });
    node.handle<wp::GetTask>([this](const wp::GetTask& r, runtime::RequestContext&) -> proto::Result<wp::TaskInfo> {
      auto it = tasks_.find(r.task);
      if (it == tasks_.end()) return make_error(ErrorCode::NotFound, "no Task " + std::to_string(r.task) + " in pool '" + name_ + "'");
      return it->second;
    });
    node.handle<wp::ListActions>([](const wp::ListActions&, runtime::RequestContext&) -> proto::Result<wp::ListActions::Reply> {
      return wp::ListActions::Reply{};
    });
    auto change = [this](proto::Id id, const char* status, const char* kind) -> proto::Result<proto::wire::Empty> {
      auto it = tasks_.find(id);
      if (it == tasks_.end()) return make_error(ErrorCode::NotFound, "no Task " + std::to_string(id) + " in pool '" + name_ + "'");
      publish(kind, id, it->second.name);
      if (std::string(status) == "removed") tasks_.erase(it);
      else it->second.status = status;
      return proto::wire::Empty{};
    };
    node.handle<wp::PauseTask>([change](const wp::PauseTask& r, runtime::RequestContext&) { return change(r.task, "paused", "task_paused"); });
    node.handle<wp::ResumeTask>([change](const wp::ResumeTask& r, runtime::RequestContext&) { return change(r.task, "active", "task_resumed"); });
    node.handle<wp::RemoveTask>([change](const wp::RemoveTask& r, runtime::RequestContext&) { return change(r.task, "removed", "task_removed"); });
    node.handle<wp::Pause>([this](const wp::Pause&, runtime::RequestContext&) -> proto::Result<proto::wire::Empty> {
      paused_ = true;
      return proto::wire::Empty{};
    });
    node.handle<wp::Resume>([this](const wp::Resume&, runtime::RequestContext&) -> proto::Result<proto::wire::Empty> {
      paused_ = false;
      return proto::wire::Empty{};
    });
    node.handle<wp::SetPolicy>([this](const wp::SetPolicy& r, runtime::RequestContext&) -> proto::Result<proto::wire::Empty> {
      policy_ = r.policy;
      return proto::wire::Empty{};
    });
    node.handle_snapshot<wp::State>(wp::stream_of(name_), [this](const wp::State&, runtime::RequestContext&) -> proto::Result<wp::PoolState> {
      wp::PoolState s;
      s.name = name_;
      s.paused = paused_;
      s.policy = policy_;
      for (const auto& [id, t] : tasks_) s.tasks.push_back(t);
      return s;
    });
  }

 private:
  void publish(const std::string& kind, proto::Id task, const std::string& name) {
    proto::wire::pool::PoolEventBody b;
    b.kind = kind;
    b.pool = name_;
    b.task = task;
    b.name = name;
    node_.publish(proto::wire::pool::stream_of(name_), proto::wire::pool::event_type(kind), kind, proto::wire::encode(b));
  }

  runtime::Node& node_;
  std::string name_;
  std::map<proto::Id, proto::wire::pool::TaskInfo> tasks_;
  proto::Id next_ = 1;
  bool paused_ = false;
  std::string policy_ = "greedy";
};

// The listener's list: one fixed EL, so the table has a row.
inline void fake_listener(runtime::Node& node) {
  namespace wl = proto::wire::listener;
  node.handle<wl::ListEls>([](const wl::ListEls&, runtime::RequestContext&) -> proto::Result<wl::ListEls::Reply> {
    wl::ElInfo e;
    e.key = {"base", 1, 1};
    e.action = 2;
    e.spec.kind = "human_too_close";
    e.spec.threshold = 1.5;
    e.spec.type = proto::TriggerType::Below;
    e.value = 2.25;
    e.evaluations = 10;
    e.demands = {"human_detector"};
    return wl::ListEls::Reply{{e}};
  });
}

}  // namespace actionpool::test
