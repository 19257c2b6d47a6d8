#pragma once
// The aPlan interpreter (thesis §6.2.2, Table 6.4, Appendix B; SPEC §1.8): runs a Plan's flow
// graph of uTasks, IFs and workTasks on a pool's EventLoop, from STARTSTATE along the Connections
// to FINALSTATE, passing typed values through plan variables. It owns the uTask state machine:
// uTasks only fill start/step/pause/resume/abort hooks. Everything runs on the loop's thread;
// pause(), resume() and abort() must be called from it too.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "actionpool/engine/plan_runner.hpp"
#include "actionpool/engine/worktask_source.hpp"
#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/hal/utask.hpp"

namespace actionpool::engine {

// A node of a running aPlan is entered (for the execution log, the dashboard and tests).
struct NodeEvent {
  int depth = 0;        // 0: the Action's aPlan, 1: a workTask it runs, ...
  int node_id = 0;
  std::string node_name;
  std::string path;     // e.g. "workTask LookAround (node 3) > uTask PS_uTaskSleep (node 2)"
  double time = 0;      // robot time of entry
};
using NodeObserver = std::function<void(const NodeEvent&)>;

struct InterpreterOptions {
  // A loop of nodes that take no time (IF, SetVariable, Counter, Sleep(0), a uTask done on the
  // next turn ...) could spin forever and starve the pool or freeze its clock. After this many
  // node entries and "next turn" steps at one robot time, counted across uTask starts, the
  // interpreter yields to the loop ...
  int max_transitions_per_turn = 256;
  // ... and continues `yield_delay` seconds of robot time later. Non-zero so that robot time moves
  // on under a VirtualLoop too (a runaway loop then costs time instead of freezing the clock).
  // The same holds for a uTask that keeps asking to be stepped "next turn" (wake_at <= now).
  double yield_delay = 1e-3;
  // Deepest allowed nesting of workTasks (a guard against absurd, not recursive, trees; recursion
  // is refused on its own).
  int max_worktask_depth = 16;
  NodeObserver observer;  // called for every run that was started without its own observer
};

class Interpreter final : public PlanRunner {
 public:
  // loop, robot, utasks and worktasks (may be null: no workTasks) must outlive every run.
  Interpreter(hal::EventLoop& loop, hal::Robot& robot, const hal::UTaskRegistry& utasks,
              const WorkTaskSource* worktasks = nullptr, InterpreterOptions options = {});
  ~Interpreter() override;

  // The whole plan, with its workTasks, is checked before anything runs; a plan that does not
  // validate ends with that error (done is still called later on the loop, never inside start).
  // The returned run aborts itself (silently) if destroyed while still running.
  std::unique_ptr<PlanRun> start(const proto::Plan& plan, const proto::ValueMap& params,
                                 std::function<void(PlanResult)> done) override;
  std::unique_ptr<PlanRun> start(const proto::Plan& plan, const proto::ValueMap& params,
                                 std::function<void(PlanResult)> done, NodeObserver observer);

  // Every problem of the plan and its workTasks (unknown uTask or workTask, broken connections,
  // nodes that cannot reach a FINALSTATE, parameters that are neither a plan variable nor a
  // literal of their type, misspelt var_ names, ...), each naming the node; each workTask is
  // compiled once. `variables`: names the caller will pass to start() besides the Plan's own
  // Parameters. engine/check.hpp runs this with the values too (what `actionpool validate` uses).
  std::vector<proto::Error> validate(const proto::Plan& plan,
                                     const std::vector<std::string>& variables = {}) const;

  const InterpreterOptions& options() const { return options_; }

 private:
  hal::EventLoop& loop_;
  hal::Robot& robot_;
  const hal::UTaskRegistry& utasks_;
  const WorkTaskSource* worktasks_;
  InterpreterOptions options_;
};

}  // namespace actionpool::engine
