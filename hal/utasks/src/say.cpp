// Say: speak a text (thesis §7.2.4: greet a human who stops by the robot). The uTask lasts about
// as long as the utterance, so the PTU/base timelines show the greeting.
#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks::hal_detail {

namespace {

using hal::Step;

class Say final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "Say");
    const auto text = p.require_text("text");
    const bool wait = p.integer("wait").value_or(1) != 0;
    if (!p.ok()) return p.failure();
    hal::Speaker* speaker = ctx.robot.speaker();
    if (!speaker) return fatal("Say", "robot has no speaker");
    speaker->say(*text);
    // About 14 characters per second of speech, at least half a second.
    remaining_ = wait ? std::max(0.5, static_cast<double>(text->size()) / 14.0) : 0;
    end_ = ctx.loop.now() + remaining_;
    return Step::running(end_);
  }
  Step step(hal::UTaskContext& ctx) override { return ctx.loop.now() >= end_ ? Step::done() : Step::running(end_); }
  void pause(hal::UTaskContext& ctx) override { remaining_ = std::max(0.0, end_ - ctx.loop.now()); }
  void resume(hal::UTaskContext& ctx) override { end_ = ctx.loop.now() + remaining_; }

 private:
  double end_ = 0, remaining_ = 0;
};

}  // namespace

void register_say(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"Say",
                "",
                "say a text through the robot's speaker; lasts about as long as the utterance",
                {{"text", ValueType::String, true, "what to say"},
                 {"wait", ValueType::Integer, false, "1 = last as long as the speech (default), 0 = return at once"}},
                {}},
               [] { return std::make_unique<Say>(); });
}

}  // namespace actionpool::utasks::hal_detail
