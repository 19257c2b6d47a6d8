#pragma once
// The seam between the Action pool and the aPlan interpreter: the pool starts an Action's aPlan
// after reservation and ELstart, and may pause, resume or abort it. done is called once, on the
// pool's EventLoop, and never after abort().
#include <functional>
#include <memory>
#include <optional>

#include "actionpool/proto/error.hpp"
#include "actionpool/proto/model.hpp"
#include "actionpool/proto/value.hpp"

namespace actionpool::engine {

struct PlanResult {
  std::optional<proto::Error> error;  // nullopt: the aPlan reached FINALSTATE
  proto::ValueMap returns;            // the aPlan's ReturnValues by name
};

class PlanRun {
 public:
  virtual ~PlanRun() = default;
  virtual void pause() = 0;   // the running uTask goes to a safe state and holds
  virtual void resume() = 0;
  virtual void abort() = 0;   // the running uTask's interruption routine is called
};

class PlanRunner {
 public:
  virtual ~PlanRunner() = default;
  // params: values that override the Plan's own Parameters by name (Task and Action parameters,
  // targets), already merged by the caller.
  virtual std::unique_ptr<PlanRun> start(const proto::Plan& plan, const proto::ValueMap& params,
                                         std::function<void(PlanResult)> done) = 0;
};

}  // namespace actionpool::engine
