// The hal service as a process (actionpool-hal over ipc://): a reservation and uTasks served
// over the wire and reported on hal.exec, the sensor streams, and bad input that gets an error
// reply and changes nothing.
#include <doctest/doctest.h>

#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "actionpool/proto/wire/hal.hpp"
#include "stack.hpp"

using namespace actionpool;
using namespace actionpool::test;
namespace whal = proto::wire::hal;
using proto::ErrorCode;

namespace {

std::optional<whal::ReservationInfo> reservation(const whal::HalState& s, const std::string& name) {
  for (const auto& r : s.reservations)
    if (r.reservation == name) return r;
  return std::nullopt;
}
std::optional<whal::UTaskInfo> execution(const whal::HalState& s, const std::string& name) {
  for (const auto& u : s.utasks)
    if (u.execution == name) return u;
  return std::nullopt;
}

struct HalFixture {
  Stack stack{{"base", "ptu"}, 4.0};
  runtime::Loop loop{stack.clock()};
  std::unique_ptr<runtime::Client> hal;
  HalFixture() {
    stack.start("hal");
    hal = stack.client(loop, "hal");
  }
  whal::HalState state() {
    auto s = call(loop, *hal, whal::State{});
    REQUIRE(s.ok());
    return s.value();
  }
  // Polls hal.state until pred holds (bounded).
  bool wait_state(const std::function<bool(const whal::HalState&)>& pred, double timeout = 30) {
    const double deadline = runtime::Clock::wall_now() + timeout;
    while (runtime::Clock::wall_now() < deadline) {
      if (pred(state())) return true;
      loop_until(loop, [] { return false; }, 0.05);
    }
    return false;
  }
};

}  // namespace

TEST_CASE("hal serves a reservation over the wire: accepted at once, driven, reported done") {
  HalFixture f;
  auto before = call(f.loop, *f.hal, whal::GetResource{"base"});
  REQUIRE(before.ok());
  REQUIRE(before.value().pose.size() == 3);
  whal::Reserve req{"test/r1", "base", {std::nullopt, {before.value().pose[0] + 0.6, before.value().pose[1]}, {0.15, 0.15}}};
  REQUIRE(call(f.loop, *f.hal, req).ok());
  // A retry of the same name starts no second motion; another target under that name is refused.
  REQUIRE(call(f.loop, *f.hal, req).ok());
  auto other = req;
  other.target.location[0] += 1;
  auto refused = call(f.loop, *f.hal, other);
  REQUIRE(!refused.ok());
  CHECK(refused.error().code == ErrorCode::Conflict);

  REQUIRE(f.wait_state([](const whal::HalState& s) {
    auto r = reservation(s, "test/r1");
    return r && r->phase == "done";
  }));
  auto after = call(f.loop, *f.hal, whal::GetResource{"base"});
  REQUIRE(after.ok());
  CHECK(after.value().pose[0] == doctest::Approx(before.value().pose[0] + 0.6).epsilon(0.05));
  auto s = f.state();
  CHECK(s.driver == "sim");
  CHECK(s.position.stream == "hal.exec");
  CHECK(s.position.seq >= 2);  // running, done
  CHECK(reservation(s, "test/r1")->owner == "test");

  auto unknown = call(f.loop, *f.hal, whal::Reserve{"test/r2", "arm", {1, {}, {}}});
  REQUIRE(!unknown.ok());
  CHECK(unknown.error().code == ErrorCode::NotFound);
}

TEST_CASE("hal cancels, pauses and resumes a reservation") {
  HalFixture f;
  auto at = call(f.loop, *f.hal, whal::GetResource{"base"}).value();
  REQUIRE(call(f.loop, *f.hal, whal::Reserve{"test/far", "base", {std::nullopt, {at.pose[0] + 3, at.pose[1]}, {}}}).ok());
  REQUIRE(call(f.loop, *f.hal, whal::PauseReservation{{"test/far"}}).ok());
  CHECK(reservation(f.state(), "test/far")->phase == "paused");
  REQUIRE(call(f.loop, *f.hal, whal::ResumeReservation{{"test/far"}}).ok());
  REQUIRE(call(f.loop, *f.hal, whal::CancelReservation{{"test/far"}}).ok());
  CHECK(reservation(f.state(), "test/far")->phase == "cancelled");
  auto again = call(f.loop, *f.hal, whal::PauseReservation{{"test/far"}});
  REQUIRE(!again.ok());
  CHECK(again.error().code == ErrorCode::Conflict);
  auto none = call(f.loop, *f.hal, whal::CancelReservation{{"test/none"}});
  REQUIRE(!none.ok());
  CHECK(none.error().code == ErrorCode::NotFound);
}

TEST_CASE("hal runs uTasks for the pools: done with outputs, failures and unknown names as errors") {
  HalFixture f;
  proto::ValueMap in{{"varName1", proto::Value("x")}, {"varName2", proto::Value(7)}, {"varName3", proto::Value(1.5)}};
  REQUIRE(call(f.loop, *f.hal, whal::StartUTask{"test/u1", "PS_uTaskTemplate", "PS", in}).ok());
  REQUIRE(call(f.loop, *f.hal, whal::StartUTask{"test/u2", "PS_uTaskSleep", "PS", {{"sleepTime", proto::Value(0.5)}}}).ok());
  REQUIRE(call(f.loop, *f.hal, whal::StartUTask{"test/u3", "base_uTaskSay", "base", {{"text", proto::Value("hello")}}}).ok());
  REQUIRE(f.wait_state([](const whal::HalState& s) {
    for (const char* n : {"test/u1", "test/u2", "test/u3"})
      if (!execution(s, n) || execution(s, n)->phase != "done") return false;
    return true;
  }));
  auto s = f.state();
  CHECK(execution(s, "test/u1")->outputs.at("retName1") == proto::Value(7));
  CHECK(execution(s, "test/u2")->ended - execution(s, "test/u2")->started >= doctest::Approx(0.5).epsilon(0.05));

  // Sleep, paused and resumed; an abort ends one that would run for a long time.
  REQUIRE(call(f.loop, *f.hal, whal::StartUTask{"test/long", "PS_uTaskSleep", "PS", {{"sleepTime", proto::Value(600.0)}}}).ok());
  REQUIRE(call(f.loop, *f.hal, whal::PauseUTask{{"test/long"}}).ok());
  CHECK(execution(f.state(), "test/long")->phase == "paused");
  REQUIRE(call(f.loop, *f.hal, whal::ResumeUTask{{"test/long"}}).ok());
  REQUIRE(call(f.loop, *f.hal, whal::AbortUTask{{"test/long"}}).ok());
  CHECK(execution(f.state(), "test/long")->phase == "aborted");

  auto unknown = call(f.loop, *f.hal, whal::StartUTask{"test/u4", "PS_uTaskFly", "PS", {}});
  REQUIRE(!unknown.ok());
  CHECK(unknown.error().code == ErrorCode::NotFound);
  REQUIRE(call(f.loop, *f.hal, whal::StartUTask{"test/u5", "PS_uTaskSleep", "PS", {}}).ok());
  REQUIRE(f.wait_state([](const whal::HalState& st) {
    auto u = execution(st, "test/u5");
    return u && u->phase == "failed";
  }));
  CHECK(execution(f.state(), "test/u5")->error.has_value());
}

TEST_CASE("hal streams pose, laser scans with their ranges frame, Resource states, and camera frames on demand") {
  HalFixture f;
  struct Latest final : runtime::Replica {
    std::map<std::string, int> counts;
    std::size_t laser_bytes = 0, image_bytes = 0;
    std::uint64_t laser_count = 0;
    std::int64_t image_w = 0, image_h = 0;
    proto::Status load(const proto::wire::Json&) override { return {}; }
    void apply(const runtime::ReceivedEvent& e) override {
      ++counts[e.event.type];
      if (e.event.type == whal::LaserScan::kType && !e.frames.empty()) {
        laser_bytes = e.frames[0].size();
        laser_count = proto::wire::decode<whal::LaserScan>(e.event.body).value().count;
      }
      if (e.event.type == whal::ImageInfo::kType && !e.frames.empty()) {
        image_bytes = e.frames[0].size();
        auto info = proto::wire::decode<whal::ImageInfo>(e.event.body).value();
        image_w = info.width;
        image_h = info.height;
      }
    }
  } latest;
  std::vector<std::unique_ptr<runtime::Subscription>> subs;
  for (auto stream : {whal::kPoseStream, whal::kLaserStream, whal::kResourceStream, whal::kCameraStream})
    subs.push_back(f.stack.subscribe(f.loop, "hal", std::string(stream), "", latest));
  REQUIRE(loop_until(f.loop, [&] {
    return latest.counts["hal.localization.pose"] >= 3 && latest.counts["hal.laser.scan"] >= 3 &&
           latest.counts["hal.resource.state"] >= 6;
  }, 20));
  CHECK(latest.laser_count > 100);
  CHECK(latest.laser_bytes == latest.laser_count * sizeof(float));
  CHECK(latest.counts["hal.camera.image"] == 0);  // nobody demanded it
  REQUIRE(call(f.loop, *f.hal, whal::StreamCamera{"test", true, 10.0}).ok());
  REQUIRE(loop_until(f.loop, [&] { return latest.counts["hal.camera.image"] >= 2; }, 20));
  CHECK(latest.image_bytes == static_cast<std::size_t>(latest.image_w * latest.image_h * 3));
  REQUIRE(call(f.loop, *f.hal, whal::StreamCamera{"test", false, std::nullopt}).ok());

  auto scan = call(f.loop, *f.hal, whal::Scan{});
  REQUIRE(scan.ok());
  CHECK(scan.value().frames.at(0).size() == scan.value().body.count * sizeof(float));
  auto frame = call(f.loop, *f.hal, whal::Capture{});
  REQUIRE(frame.ok());
  CHECK(frame.value().frames.at(0).size() == static_cast<std::size_t>(frame.value().body.width * frame.value().body.height * 3));
  auto est = call(f.loop, *f.hal, whal::Estimate{"base", std::nullopt, {{std::nullopt, {4.0, 6.0}, {}}, {std::nullopt, {1.5, 6.0}, {}}}});
  REQUIRE(est.ok());
  REQUIRE(est.value().estimates.size() == 2);
  CHECK(est.value().estimates[0].time > est.value().estimates[1].time);
}

TEST_CASE("hal: malformed, oversized, unknown-type and wrong-version requests get error replies and change nothing") {
  HalFixture f;
  REQUIRE(call(f.loop, *f.hal, whal::StartUTask{"test/keep", "PS_uTaskSleep", "PS", {{"sleepTime", proto::Value(600.0)}}}).ok());
  auto before = f.state();

  zmq::context_t ctx;
  zmq::socket_t dealer(ctx, zmq::socket_type::dealer);
  dealer.set(zmq::sockopt::linger, 0);
  dealer.connect(f.stack.requests("hal"));
  auto send_and_read = [&](std::vector<std::string> parts) -> proto::wire::Json {
    zmq::multipart_t m;
    for (auto& p : parts) m.addstr(p);
    m.send(dealer);
    zmq::pollitem_t item{dealer.handle(), 0, ZMQ_POLLIN, 0};
    REQUIRE(zmq::poll(&item, 1, std::chrono::milliseconds(10000)) > 0);
    zmq::multipart_t r(dealer);
    return proto::wire::Json::parse(r.popstr());
  };
  const std::string big(16u << 20, 'x');
  const std::vector<std::pair<std::string, std::string>> cases{
      {R"({"v":1,"id":"m1","type":"hal.reserve","body":{"reservation":"x",)", "bad_request"},
      {R"({"v":1,"id":"m2","type":"hal.reserve","body":{"reservation":"x","resource":"base","target":{}}})", "bad_request"},
      {R"({"v":1,"id":"m3","type":"hal.utask.start","body":{"execution":"x","name":7}})", "bad_request"},
      {R"({"v":1,"id":"m4","type":"hal.fly","body":{}})", "unknown_type"},
      {R"({"v":1,"id":"m5","type":"pool.add_task","body":{"name":"patrol"}})", "unknown_type"},
      {R"({"v":2,"id":"m6","type":"hal.reserve","body":{"reservation":"x","resource":"base","target":{"object":5}}})", "unsupported_version"},
      {R"({"v":1,"id":"m7","type":"hal.say","body":{"text":")" + big + R"("}})", "too_large"},
      {R"({"v":1,"id":"m8","type":"hal.utask.abort","body":{"execution":"nope"}})", "not_found"},
  };
  for (const auto& [text, code] : cases) {
    auto reply = send_and_read({text});
    CAPTURE(text.substr(0, 120));
    CHECK(reply["ok"] == false);
    CHECK(reply["error"]["code"] == code);
  }
  auto after = f.state();
  CHECK(after.reservations == before.reservations);
  CHECK(after.utasks == before.utasks);
  CHECK(after.position == before.position);  // no hal.exec event happened
}
