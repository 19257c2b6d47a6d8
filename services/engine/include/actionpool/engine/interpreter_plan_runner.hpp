#pragma once
// The aPlan interpreter as a pool's PlanRunner, with what it needs kept alive beside it: a uTask
// registry filled by the caller's registration function (the basic uTasks, the HAL uTasks, ...)
// and the library's workTasks. The pool service and the embedded demo both run their Actions'
// aPlans through it; the robot (its Resources and sensors) stays the caller's.
#include <functional>
#include <memory>

#include "actionpool/engine/interpreter.hpp"
#include "actionpool/engine/plan_runner.hpp"
#include "actionpool/engine/worktask_source.hpp"
#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/hal/utask.hpp"
#include "actionpool/proto/xml.hpp"

namespace actionpool::engine {

class InterpreterPlanRunner final : public PlanRunner {
 public:
  // loop and robot must outlive the runner and every run it started.
  InterpreterPlanRunner(hal::EventLoop& loop, hal::Robot& robot, proto::Library library,
                        const std::function<void(hal::UTaskRegistry&)>& register_utasks,
                        InterpreterOptions options = {});

  std::unique_ptr<PlanRun> start(const proto::Plan& plan, const proto::ValueMap& params,
                                 std::function<void(PlanResult)> done) override;

  Interpreter& interpreter() { return interpreter_; }
  const hal::UTaskRegistry& utasks() const { return registry_; }

 private:
  hal::UTaskRegistry registry_;  // filled before interpreter_ is constructed (declaration order)
  LibraryWorkTaskSource worktasks_;
  Interpreter interpreter_;
};

}  // namespace actionpool::engine
