#pragma once
// Building blocks for engine tests: Actions and Tasks in code, and one pool on a VirtualLoop with
// the test Resource, the scripted aPlan runner and recording ports.
#include <memory>
#include <string>
#include <vector>

#include "actionpool/engine/action_pool.hpp"
#include "actionpool/engine/stats_store.hpp"
#include "engine/recording_ports.hpp"
#include "engine/scripted_plan_runner.hpp"
#include "engine/test_resource.hpp"

namespace actionpool::test {

// An Action at `location` whose aPlan takes `duration` seconds (prior time = duration, var 0).
inline proto::Action make_action(std::string name, std::vector<double> location, double duration = 1.0) {
  proto::Action a;
  a.name = std::move(name);
  a.location = std::move(location);
  a.sigma = {0.1, 0.1};
  a.time_mean = duration;
  a.time_var = 0;
  a.plan.parameters.push_back({"duration", proto::ValueType::Double, std::to_string(duration), "", 0});
  proto::PlanNode start;
  start.id = 1;
  start.name = "STARTSTATE";
  proto::PlanNode sleep;
  sleep.id = 2;
  sleep.name = "PS_uTaskSleep";
  proto::PlanNode fin;
  fin.id = 3;
  fin.name = "FINALSTATE";
  a.plan.nodes = {start, sleep, fin};
  a.plan.connections = {{1, 3, 2, 1, 0}, {2, 3, 3, 1, 0}};
  return a;
}

inline proto::TaskEntry entry(proto::Action a, int order, bool wall = false, bool last = false) {
  proto::TaskEntry e;
  e.filename = a.name + ".xml";
  e.order = order;
  e.wall = wall;
  e.last = last;
  e.action = std::move(a);
  return e;
}

inline proto::TaskEntry wall_entry(int order, bool last = false) {
  proto::TaskEntry e;
  e.wall = true;
  e.order = order;
  e.last = last;
  return e;
}

inline proto::Task make_task(std::string name, double priority, std::vector<proto::TaskEntry> entries) {
  proto::Task t;
  t.name = std::move(name);
  t.priority = priority;
  t.entries = std::move(entries);
  return t;
}

struct PoolFixture {
  hal::VirtualLoop loop;
  TestResource resource{loop};
  ScriptedPlanRunner runner{loop};
  engine::InMemoryStatsStore stats;
  RecordingElPort els{loop};
  RecordingObserver events;
  std::unique_ptr<engine::ActionPool> pool;

  explicit PoolFixture(engine::PoolConfig config = default_config(), engine::RemotePort* remote = nullptr) {
    pool = std::make_unique<engine::ActionPool>(config, loop, resource, runner, stats, &els, remote);
    pool->add_observer(&events);
  }
  static engine::PoolConfig default_config() {
    engine::PoolConfig c;
    c.name = "base";
    c.focus_bonus = 0;
    c.t_ave_initial = 5.0;
    return c;
  }
  engine::ActionPool& operator*() { return *pool; }
  engine::ActionPool* operator->() { return pool.get(); }
  proto::Id add(proto::Action a, double priority) {
    auto r = pool->add_action(std::move(a), priority);
    return r.value();
  }
  proto::Id add_task(proto::Task t, const engine::TaskStart& s = {}) {
    auto r = pool->add_task(std::move(t), s);
    return r.value();
  }
  engine::ActionStatus status(proto::Id action) { return pool->action(action)->status; }
  bool present(proto::Id action) { return pool->action(action).has_value(); }
};

}  // namespace actionpool::test
