// Attention control (SPEC §1.10): an agent runs only while some EL or Action demands it; the
// first demand starts it, the last release stops it, and the status says who keeps it running.
#include <doctest/doctest.h>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/resource.hpp"
#include "actionpool/perception/attention_controller.hpp"
#include "actionpool/perception/pose_forwarder.hpp"
#include "actionpool/perception/recording_sink.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {
// Localisation that moves with the loop's clock, so every step has a new estimate.
struct ClockLocalization final : hal::Localization {
  const hal::EventLoop& loop;
  explicit ClockLocalization(const hal::EventLoop& l) : loop(l) {}
  hal::PoseEstimate pose() const override {
    hal::PoseEstimate e;
    e.stamp = loop.now();
    e.pose = {1.0 + 0.5 * loop.now(), 2.0, 0.3};
    e.covariance = {0.01, 0.002, 0, 0.002, 0.02, 0, 0, 0, 0.005};
    e.velocity = {0.5, 0, 0};
    return e;
  }
};

struct FailingAgent final : PerceptionAgent {
  int starts = 0;
  bool fail_start = true;
  FailingAgent() : PerceptionAgent("flaky", 1.0) {}
  proto::Status on_start(double) override {
    ++starts;
    if (fail_start) return error("no camera yet");
    return {};
  }
  proto::Status on_step(double) override { throw std::runtime_error("boom"); }
};
}  // namespace

TEST_CASE("an agent with no demand does not run; first demand starts it, last release stops it") {
  hal::VirtualLoop loop;
  ClockLocalization loc(loop);
  RecordingSink sink;
  PoseForwarder pose(loc, sink, 0.1);
  AttentionController attention(loop);
  REQUIRE(attention.add(pose).ok());

  loop.run_for(5.0);
  CHECK_FALSE(attention.running("pose_forwarder"));
  CHECK(sink.observations().empty());
  CHECK(attention.status("pose_forwarder")->reason == "stopped: no demand");

  REQUIRE(attention.demand("pose_forwarder", "EL robot_moved").ok());
  CHECK(attention.running("pose_forwarder"));
  REQUIRE(attention.demand("pose_forwarder", "Action 7").ok());
  loop.run_for(1.0);
  // Steps at t = 5.0, 5.1, ..., 6.0 (the one at 6.0 runs when time reaches it).
  const auto after_first_second = sink.observations().size();
  CHECK(after_first_second >= 10);
  CHECK(after_first_second <= 11);
  const auto st = *attention.status("pose_forwarder");
  CHECK(st.state == AgentState::Running);
  CHECK(st.demands.size() == 2);
  CHECK(st.reason == "running: demanded by Action 7, EL robot_moved");

  const auto& o = sink.observations().back();
  CHECK(o.object_id == hal::kRobotId);
  CHECK(o.cls == "robot");
  CHECK(o.yaw == doctest::Approx(0.3));
  CHECK(o.var(0) == doctest::Approx(0.01));
  CHECK(o.cov(0, 1) == doctest::Approx(0.002));
  CHECK(o.var(3) == doctest::Approx(0.005));  // theta -> yaw
  CHECK(o.var(2) == 0);                       // z unknown
  CHECK(o.vx == doctest::Approx(0.5));

  REQUIRE(attention.release("pose_forwarder", "EL robot_moved").ok());
  loop.run_for(1.0);
  CHECK(attention.running("pose_forwarder"));  // Action 7 still needs it
  REQUIRE(attention.release("pose_forwarder", "Action 7").ok());
  CHECK_FALSE(attention.running("pose_forwarder"));
  const auto written = sink.observations().size();
  loop.run_for(10.0);
  CHECK(sink.observations().size() == written);
  CHECK(loop.pending() == 0);  // no timer left behind

  // Restart on a new demand.
  REQUIRE(attention.demand("pose_forwarder", "EL again").ok());
  loop.run_for(0.35);
  CHECK(sink.observations().size() > written);
}

TEST_CASE("demands nest and release_all drops what an ended EL held") {
  hal::VirtualLoop loop;
  ClockLocalization loc(loop);
  RecordingSink sink;
  PoseForwarder pose(loc, sink, 0.1);
  AttentionController attention(loop);
  REQUIRE(attention.add(pose).ok());
  REQUIRE(attention.demand("pose_forwarder", "EL a").ok());
  REQUIRE(attention.demand("pose_forwarder", "EL a").ok());
  REQUIRE(attention.release("pose_forwarder", "EL a").ok());
  CHECK(attention.running("pose_forwarder"));
  CHECK(attention.status("pose_forwarder")->demands.at("EL a") == 1);
  CHECK(attention.release_all("EL a") == 1);
  CHECK_FALSE(attention.running("pose_forwarder"));
}

TEST_CASE("bad requests are errors that name what is wrong and change nothing") {
  hal::VirtualLoop loop;
  ClockLocalization loc(loop);
  RecordingSink sink;
  PoseForwarder pose(loc, sink);
  AttentionController attention(loop);
  REQUIRE(attention.add(pose).ok());
  auto e = attention.add(pose);
  REQUIRE(!e.ok());
  CHECK(e.error().message == "a perception agent named 'pose_forwarder' is already added");
  e = attention.demand("sonar", "EL x");
  REQUIRE(!e.ok());
  CHECK(e.error().message == "unknown perception agent 'sonar'");
  e = attention.release("pose_forwarder", "EL never");
  REQUIRE(!e.ok());
  CHECK(e.error().message == "'EL never' holds no demand on perception agent 'pose_forwarder'");
  e = attention.demand("pose_forwarder", "");
  REQUIRE(!e.ok());
  CHECK_FALSE(attention.running("pose_forwarder"));
  CHECK(attention.status().size() == 1);
  CHECK_FALSE(attention.status("sonar"));
}

TEST_CASE("a failing start is retried while demanded; a throwing step is reported, not fatal") {
  hal::VirtualLoop loop;
  FailingAgent flaky;
  AttentionController attention(loop);
  REQUIRE(attention.add(flaky).ok());
  REQUIRE(attention.demand("flaky", "Action 3").ok());
  CHECK_FALSE(attention.running("flaky"));
  CHECK(attention.status("flaky")->reason == "demanded by Action 3 but not started: no camera yet");
  loop.run_for(2.5);
  CHECK(flaky.starts == 3);  // t = 0, 1, 2
  flaky.fail_start = false;
  loop.run_for(1.0);
  CHECK(attention.running("flaky"));
  CHECK(flaky.steps() >= 1);
  REQUIRE(flaky.last_error());
  CHECK(flaky.last_error()->message == "step threw: boom");
  REQUIRE(attention.release("flaky", "Action 3").ok());
  CHECK(loop.pending() == 0);
}

TEST_CASE("the lifecycle refuses a step while stopped") {
  hal::VirtualLoop loop;
  ClockLocalization loc(loop);
  RecordingSink sink;
  PoseForwarder pose(loc, sink);
  auto e = pose.step(0);
  REQUIRE(!e.ok());
  CHECK(e.error().message == "step() on a stopped agent");
  CHECK(sink.observations().empty());
  REQUIRE(pose.start(0).ok());
  REQUIRE(pose.step(0).ok());
  REQUIRE(pose.step(0).ok());  // same stamp: forwarded once
  CHECK(pose.forwarded() == 1);
  pose.stop(0);
  CHECK(pose.state() == AgentState::Stopped);
}
