// Sleep: the thesis' "non busy Sleep/wait for given time, good for cooling down CPU".
#include <algorithm>
#include <cmath>

#include "registration.hpp"

namespace actionpool::utasks::detail {

namespace {

using hal::Step;

class Sleep final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    const proto::Value* v = input(ctx, "sleepTime");
    if (!v) return Step::fail("sleepTime is missing", proto::Severity::Recoverable);
    auto seconds = v->as_double();
    if (!seconds || !std::isfinite(*seconds) || *seconds < 0)
      return Step::fail("sleepTime must be a number of seconds >= 0, got '" + v->as_string() + "'",
                        proto::Severity::Recoverable);
    end_ = ctx.loop.now() + *seconds;
    return Step::running(end_);
  }
  // Stepped when due, or early (after resume or a wake): it only reports whether time is up.
  Step step(hal::UTaskContext& ctx) override { return ctx.loop.now() >= end_ ? Step::done() : Step::running(end_); }
  void pause(hal::UTaskContext& ctx) override { remaining_ = std::max(0.0, end_ - ctx.loop.now()); }
  void resume(hal::UTaskContext& ctx) override { end_ = ctx.loop.now() + remaining_; }
  // abort: nothing to wind down.

 private:
  double end_ = 0;
  double remaining_ = 0;
};

}  // namespace

void register_sleep(hal::UTaskRegistry& registry) {
  registry.add({"Sleep",
                "",
                "non-busy wait for the given time; pause freezes the remaining time",
                {{"sleepTime", proto::ValueType::Double, true, "time to sleep [s], not negative", 0.0}},
                {}},
               [] { return std::make_unique<Sleep>(); });
}

}  // namespace actionpool::utasks::detail
