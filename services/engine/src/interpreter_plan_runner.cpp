#include "actionpool/engine/interpreter_plan_runner.hpp"

namespace actionpool::engine {

namespace {
const hal::UTaskRegistry& filled(hal::UTaskRegistry& registry, const std::function<void(hal::UTaskRegistry&)>& fill) {
  if (fill) fill(registry);
  return registry;
}
}  // namespace

InterpreterPlanRunner::InterpreterPlanRunner(hal::EventLoop& loop, hal::Robot& robot, proto::Library library,
                                             const std::function<void(hal::UTaskRegistry&)>& register_utasks,
                                             InterpreterOptions options)
    : worktasks_(std::move(library)),
      interpreter_(loop, robot, filled(registry_, register_utasks), &worktasks_, std::move(options)) {}

std::unique_ptr<PlanRun> InterpreterPlanRunner::start(const proto::Plan& plan, const proto::ValueMap& params,
                                                      std::function<void(PlanResult)> done) {
  return interpreter_.start(plan, params, std::move(done));
}

}  // namespace actionpool::engine
