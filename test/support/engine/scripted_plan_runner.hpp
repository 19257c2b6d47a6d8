#pragma once
// A PlanRunner for engine tests: an aPlan "runs" for a scripted time on the VirtualLoop and ends
// with success or a scripted error. Every start, pause, resume and abort is recorded.
//   duration: params["duration"], else the Plan's Parameter "duration", else default_duration.
//   error:    params["fail"] = "fatal" | "recoverable" ends the run with that error.
#include <memory>
#include <string>
#include <vector>

#include "actionpool/engine/plan_runner.hpp"
#include "actionpool/hal/event_loop.hpp"

namespace actionpool::test {

class ScriptedPlanRunner final : public engine::PlanRunner {
 public:
  struct Record {
    proto::ValueMap params;
    double started = 0;
    double ended = -1;
    int pauses = 0, resumes = 0, aborts = 0;
    bool finished = false;
  };

  explicit ScriptedPlanRunner(hal::EventLoop& loop, double default_duration = 1.0)
      : loop_(loop), default_duration_(default_duration) {}

  std::unique_ptr<engine::PlanRun> start(const proto::Plan& plan, const proto::ValueMap& params,
                                         std::function<void(engine::PlanResult)> done) override {
    double duration = default_duration_;
    for (const auto& p : plan.parameters)
      if (p.name == "duration") duration = std::stod(p.value);
    if (auto it = params.find("duration"); it != params.end() && it->second.as_double())
      duration = *it->second.as_double();
    std::string fail;
    if (auto it = params.find("fail"); it != params.end()) fail = it->second.as_string();
    records.push_back(Record{params, loop_.now()});
    return std::make_unique<Run>(*this, records.size() - 1, duration, fail, std::move(done));
  }

  std::vector<Record> records;
  int total(int Record::*field) const {
    int n = 0;
    for (const auto& r : records) n += r.*field;
    return n;
  }

 private:
  class Run final : public engine::PlanRun {
   public:
    Run(ScriptedPlanRunner& owner, std::size_t index, double duration, std::string fail,
        std::function<void(engine::PlanResult)> done)
        : owner_(owner), index_(index), remaining_(duration), fail_(std::move(fail)), done_(std::move(done)) {
      arm();
    }
    ~Run() override { owner_.loop_.cancel(timer_); }
    void pause() override {
      ++rec().pauses;
      if (!armed_) return;
      owner_.loop_.cancel(timer_);
      armed_ = false;
      remaining_ -= owner_.loop_.now() - armed_at_;
    }
    void resume() override {
      ++rec().resumes;
      if (!armed_ && !ended_) arm();
    }
    void abort() override {
      ++rec().aborts;
      owner_.loop_.cancel(timer_);
      armed_ = false;
      ended_ = true;
      rec().ended = owner_.loop_.now();
    }

   private:
    Record& rec() { return owner_.records[index_]; }
    void arm() {
      armed_ = true;
      armed_at_ = owner_.loop_.now();
      timer_ = owner_.loop_.call_after(remaining_, [this] {
        armed_ = false;
        ended_ = true;
        rec().ended = owner_.loop_.now();
        rec().finished = true;
        engine::PlanResult r;
        if (fail_ == "fatal") r.error = proto::Error{"scripted fatal error", proto::Severity::Fatal, "uTask test"};
        if (fail_ == "recoverable")
          r.error = proto::Error{"scripted missing parameter", proto::Severity::Recoverable, "uTask test"};
        done_(std::move(r));
      });
    }
    ScriptedPlanRunner& owner_;
    std::size_t index_;
    double remaining_;
    std::string fail_;
    std::function<void(engine::PlanResult)> done_;
    hal::EventLoop::TimerId timer_ = 0;
    bool armed_ = false, ended_ = false;
    double armed_at_ = 0;
  };

  hal::EventLoop& loop_;
  double default_duration_;
};

}  // namespace actionpool::test
