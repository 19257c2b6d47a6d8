#pragma once
// A Resource for engine tests: straight-line motion at 1 m/s on a plane (KinematicResource), plus
// a record of every reserve / cancel / pause / resume, how often estimate_batch ran, and scripted
// reservation failures.
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "actionpool/demo/kinematic_resource.hpp"

namespace actionpool::test {

class TestResource final : public hal::Resource {
 public:
  struct Calls {
    std::vector<std::vector<double>> reserves;  // target location of each reserve()
    std::vector<std::optional<proto::Id>> reserve_objects;
    std::vector<std::vector<double>> reserve_sigmas;
    int cancels = 0, pauses = 0, resumes = 0;
    int batches = 0;               // estimate_batch calls
    std::size_t batch_size = 0;    // targets in the last one
  };

  TestResource(hal::EventLoop& loop, std::vector<double> start = {0, 0}, const hal::ObjectLocator* locator = nullptr,
               double speed = 1.0)
      : loop_(loop), inner_(loop, demo::KinematicConfig{"base", std::move(start), speed, 0.0, 0.1}, locator) {}

  std::string name() const override { return "base"; }
  hal::ResourceState state() const override { return inner_.state(); }
  hal::Estimate estimate(const hal::ResourceState& from, const hal::Target& t) const override {
    return inner_.estimate(from, t);
  }
  void estimate_batch(const hal::ResourceState& from, std::span<const hal::Target* const> targets,
                      std::span<hal::Estimate> out) const override {
    ++calls.batches;
    calls.batch_size = targets.size();
    inner_.estimate_batch(from, targets, out);
  }
  std::unique_ptr<hal::Reservation> reserve(const hal::Target& target, hal::ReserveDone done) override {
    calls.reserves.push_back(target.location);
    calls.reserve_objects.push_back(target.object_id);
    calls.reserve_sigmas.push_back(target.sigma);
    if (!failures.empty()) {
      proto::Error e = failures.front();
      failures.pop_front();
      loop_.post([done, e] { done(e); });
      return std::make_unique<Recorded>(*this, nullptr);
    }
    return std::make_unique<Recorded>(*this, inner_.reserve(target, std::move(done)));
  }

  mutable Calls calls;
  std::deque<proto::Error> failures;  // the next reserve() calls fail with these
  demo::KinematicResource& inner() { return inner_; }

 private:
  class Recorded final : public hal::Reservation {
   public:
    Recorded(TestResource& o, std::unique_ptr<hal::Reservation> r) : o_(o), r_(std::move(r)) {}
    void cancel() override {
      ++o_.calls.cancels;
      if (r_) r_->cancel();
    }
    void pause() override {
      ++o_.calls.pauses;
      if (r_) r_->pause();
    }
    void resume() override {
      ++o_.calls.resumes;
      if (r_) r_->resume();
    }

   private:
    TestResource& o_;
    std::unique_ptr<hal::Reservation> r_;
  };
  hal::EventLoop& loop_;
  demo::KinematicResource inner_;
};

}  // namespace actionpool::test
