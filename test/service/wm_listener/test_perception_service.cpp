// The perception service as a process (actionpool-perception) between a stand-in hal (a Node in
// the test publishing hal.localization.pose and serving hal.stream_camera) and actionpool-worldmodel:
// an agent runs only while demanded and says who demands it; its observations reach the world
// model over the wire (wm.observe); the camera is streamed only while an agent needs it; a
// listener's EL demands its agents from the real perception service and releases them.
#include <doctest/doctest.h>

#include <csignal>
#include <cstring>
#include <sys/wait.h>

#include "actionpool/proto/wire/hal.hpp"
#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/perception.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "kv_service.hpp"
#include "pg_cluster.hpp"
#include "stack.hpp"
#include "synthetic_world.hpp"

namespace wire = actionpool::proto::wire;
namespace wm = actionpool::proto::wire::wm;
namespace hw = actionpool::proto::wire::hal;
namespace lw = actionpool::proto::wire::listener;
namespace perw = actionpool::proto::wire::perception;
namespace runtime = actionpool::runtime;
using actionpool::proto::ErrorCode;
using actionpool::test::PgTestDatabase;
using actionpool::test::run_until;
using actionpool::test::Service;
using actionpool::test::TestRobot;

namespace {

runtime::ClientOptions client_to(const std::string& endpoint) {
  runtime::ClientOptions o;
  o.name = "test";
  o.endpoint = endpoint;
  o.timeout = 10.0;
  o.retries = 0;
  return o;
}

// hal as perception sees it: the pose stream every 20 ms, and who asks for the camera.
struct FakeHal {
  std::unique_ptr<runtime::Node> node;
  std::vector<hw::StreamCamera> camera_requests;
  hw::PoseEstimate pose;
  runtime::Loop& loop;
  std::optional<synth::Walker> walker;  // when set: laser scans of it every 0.1 s
  bool broken_scans = false;            // scans with angle_increment 0
  std::mt19937 rng{4};
  int scans = 0;
  FakeHal(runtime::Loop& l, const TestRobot& robot) : loop(l) {
    runtime::NodeOptions o;
    o.name = "hal";
    o.requests = robot.at("hal").requests;
    o.events = robot.at("hal").events;
    o.heartbeat_interval = 0;
    auto n = runtime::Node::create(loop, o);
    REQUIRE(n.ok());
    node = std::move(n.value());
    node->handle<hw::StreamCamera>([this](const hw::StreamCamera& q, runtime::RequestContext&) -> actionpool::proto::Result<wire::Empty> {
      camera_requests.push_back(q);
      return wire::Empty{};
    });
    pose.pose = {1.5, -0.5, 0.3};
    for (int i = 0; i < 3; ++i) pose.covariance[static_cast<std::size_t>(i * 4)] = 0.01;
    tick();
    scan_tick();
  }
  void scan_tick() {
    if (walker) {
      synth::Scene scene;
      scene.walls = synth::room(8, 6);
      const double t = loop.now();
      for (const auto& leg : walker->legs(t)) scene.circles.push_back(leg);
      const auto scan = synth::cast(scene, {pose.pose.x, pose.pose.y, pose.pose.theta}, t, rng);
      hw::LaserScan body;
      body.stamp = scan.stamp;
      body.angle_min = scan.angle_min;
      body.angle_increment = broken_scans ? 0.0 : scan.angle_increment;
      body.range_min = scan.range_min;
      body.range_max = scan.range_max;
      body.count = scan.ranges.size();
      body.robot_pose = pose.pose;
      runtime::Frame ranges(scan.ranges.size() * sizeof(float));
      std::memcpy(ranges.data(), scan.ranges.data(), ranges.size());
      node->publish(hw::kLaserStream, body, {std::move(ranges)});
      ++scans;
    }
    loop.call_after(0.1, [this] { scan_tick(); });
  }
  void tick() {
    pose.stamp = loop.now();
    node->publish(hw::kPoseStream, pose);
    loop.call_after(0.02, [this] { tick(); });
  }
};

class AgentEvents final : public runtime::Replica {
 public:
  actionpool::proto::Status load(const wire::Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& e) override {
    auto c = wire::decode<perw::AgentChanged>(e.event.body, "/body");
    REQUIRE(c.ok());
    events.emplace_back(e.event.type, c->agent);
  }
  std::vector<std::pair<std::string, perw::AgentStatus>> events;
};

struct Stack {
  PgTestDatabase db{"perc"};
  TestRobot robot;
  runtime::Loop loop;
  FakeHal hal{loop, robot};
  Service worldmodel{"actionpool-worldmodel", robot, {{"DATABASE_URL", db.url()}}};
  Service perception{"actionpool-perception", robot};
  runtime::Client wm{loop, client_to(worldmodel.endpoints().requests)};
  runtime::Client pc{loop, client_to(perception.endpoints().requests)};
  AgentEvents events;
  runtime::Subscription sub{loop, [&] {
                              runtime::SubscriptionOptions o;
                              o.name = "sub";
                              o.events = perception.endpoints().events;
                              o.requests = perception.endpoints().requests;
                              o.stream = std::string(perw::kStream);
                              o.snapshot_type = std::string(perw::State::kType);
                              o.snapshot_timeout = 5.0;
                              return o;
                            }(),
                            events};

  template <class T>
  auto call(runtime::Client& c, const T& req) {
    std::optional<actionpool::proto::Result<runtime::ReplyOf<typename T::Reply>>> out;
    c.call<T>(req, [&](auto r) { out = std::move(r); });
    REQUIRE(run_until(loop, [&] { return out.has_value(); }, 15));
    return std::move(*out);
  }
  perw::AgentStatus agent(const std::string& name) {
    auto r = call(pc, perw::Status{});
    REQUIRE(r.ok());
    for (auto& a : r->agents)
      if (a.name == name) return a;
    FAIL("no agent " << name);
    return {};
  }
};

}  // namespace

TEST_CASE("an agent runs only while demanded, says who demands it, and writes to the world model over the wire") {
  Stack s;
  REQUIRE(run_until(s.loop, [&] { return s.sub.synced(); }));
  auto idle = s.call(s.pc, perw::Status{});
  REQUIRE(idle.ok());
  REQUIRE(idle->agents.size() == 3);
  for (const auto& a : idle->agents) CHECK(a.state == "stopped");

  REQUIRE(s.call(s.pc, perw::Demand{"pose_forwarder", "Action pool.base/12"}).ok());
  REQUIRE(s.call(s.pc, perw::Demand{"pose_forwarder", "EL base/3/1"}).ok());
  auto running = s.agent("pose_forwarder");
  CHECK(running.state == "running");
  CHECK(running.demands == std::map<std::string, std::int64_t>{{"Action pool.base/12", 1}, {"EL base/3/1", 1}});
  CHECK(running.reason.find("Action pool.base/12") != std::string::npos);
  REQUIRE(run_until(s.loop, [&] { return s.events.events.size() == 1; }));
  CHECK(s.events.events[0].first == "perception.agent.started");
  CHECK(s.events.events[0].second.name == "pose_forwarder");

  // hal's pose reaches the world model's robot (object 1) through perception and wm.observe.
  std::optional<wm::ObjectRecord> robot;
  bool asking = false;
  REQUIRE(run_until(s.loop, [&] {
    if (!asking) {
      asking = true;
      s.wm.call<wm::Get>(wm::Get{1}, [&](auto r) {
        asking = false;
        if (r.ok()) robot = r.value();
      });
    }
    return robot && std::abs(robot->place.x - 1.5) < 1e-6 && std::abs(robot->place.y + 0.5) < 1e-6;
  }, 15));
  CHECK(robot->place.g == doctest::Approx(0.3));

  // The camera is streamed only while the object search runs.
  REQUIRE(s.call(s.pc, perw::Demand{"object_search", "EL base/4/1"}).ok());
  REQUIRE(run_until(s.loop, [&] { return s.hal.camera_requests.size() == 1; }));
  CHECK(s.hal.camera_requests[0].on);
  CHECK(s.hal.camera_requests[0].who == "perception");
  REQUIRE(s.call(s.pc, perw::Release{"object_search", "EL base/4/1"}).ok());
  REQUIRE(run_until(s.loop, [&] { return s.hal.camera_requests.size() == 2; }));
  CHECK_FALSE(s.hal.camera_requests[1].on);
  CHECK(s.agent("object_search").state == "stopped");

  auto unknown = s.call(s.pc, perw::Demand{"no_such_agent", "EL base/4/1"});
  CHECK_FALSE(unknown.ok());
  auto not_held = s.call(s.pc, perw::Release{"pose_forwarder", "nobody"});
  CHECK_FALSE(not_held.ok());

  REQUIRE(s.call(s.pc, perw::Release{"pose_forwarder", "Action pool.base/12"}).ok());
  CHECK(s.agent("pose_forwarder").state == "running");  // the EL still demands it
  auto all = s.call(s.pc, perw::ReleaseAll{"EL base/3/1"});
  REQUIRE(all.ok());
  CHECK(all->released == 1);
  CHECK(s.agent("pose_forwarder").state == "stopped");
  REQUIRE(run_until(s.loop, [&] {
    return std::count_if(s.events.events.begin(), s.events.events.end(),
                         [](const auto& e) { return e.first == "perception.agent.stopped"; }) == 2;  // object_search, pose_forwarder
  }));
}

TEST_CASE("a listener's EL demands its agents from the perception service and releases them when it stops") {
  Stack s;
  Service listener("actionpool-listener", s.robot);
  runtime::Client el(s.loop, client_to(listener.endpoints().requests));
  lw::ElSpec spec;
  spec.kind = "human_too_close";
  spec.threshold = 1;
  spec.type = actionpool::proto::TriggerType::Below;
  const lw::ElKey key{"base", 3, 1};
  REQUIRE(s.call(el, lw::StartEl{key, 7, spec, ""}).ok());
  REQUIRE(run_until(s.loop, [&] {
    auto a = s.agent("laser_human_detector");
    auto b = s.agent("pose_forwarder");
    return a.state == "running" && a.demands.count("EL base/3/1") && b.state == "running";
  }));
  REQUIRE(s.call(el, lw::StopEl{key}).ok());
  REQUIRE(run_until(s.loop, [&] {
    return s.agent("laser_human_detector").state == "stopped" && s.agent("pose_forwarder").state == "stopped";
  }));
}

TEST_CASE("a human walks by: hal's laser scans -> perception -> worldmodel -> listener -> the pool's apply_response") {
  Stack s;
  // A pool stand-in that records the EL's decision.
  std::vector<actionpool::proto::wire::pool::ApplyResponse> decisions;
  runtime::NodeOptions po;
  po.name = "pool.base";
  po.requests = s.robot.at("pool.base").requests;
  po.heartbeat_interval = 0;
  auto pool = runtime::Node::create(s.loop, po);
  REQUIRE(pool.ok());
  pool.value()->handle<actionpool::proto::wire::pool::ApplyResponse>(
      [&](const actionpool::proto::wire::pool::ApplyResponse& r, runtime::RequestContext&) -> actionpool::proto::Result<wire::Empty> {
        decisions.push_back(r);
        return wire::Empty{};
      });
  s.hal.pose.pose = {0.5, 3.0, 0.0};
  s.hal.walker = synth::Walker{{2.0, 0.5}, {2.0, 5.5}, 1.0, 0.0};
  Service listener("actionpool-listener", s.robot);
  runtime::Client el(s.loop, client_to(listener.endpoints().requests));
  lw::ElSpec spec;
  spec.kind = "human_too_close";
  spec.threshold = 2.0;
  spec.type = actionpool::proto::TriggerType::Below;
  actionpool::proto::wire::pool::ResponseCommand pause;
  pause.command = "pauseTask";
  pause.task = 3;
  spec.responses = {pause};
  // The EL demands the laser human detector and the pose forwarder itself; nobody else does.
  REQUIRE(s.call(el, lw::StartEl{{"base", 3, 1}, 7, spec, ""}).ok());
  REQUIRE(run_until(s.loop, [&] { return !decisions.empty(); }, 40));
  CHECK(decisions[0].response.command == "pauseTask");
  CHECK(decisions[0].el == actionpool::proto::wire::pool::ElSource{3, 7, 1});
  auto humans = s.call(s.wm, wm::List{std::string("human"), std::nullopt, std::nullopt});
  REQUIRE(humans.ok());
  REQUIRE_FALSE(humans->objects.empty());
  CHECK(humans->objects[0].name.rfind("laser_humans/", 0) == 0);
  CHECK(std::abs(humans->objects[0].place.x - 2.0) < 0.3);
  MESSAGE("decision after " << s.hal.scans << " scans");
}

TEST_CASE("an agent whose step fails is reported on perception.agent.error, with the error, and keeps its demand") {
  Stack s;
  REQUIRE(run_until(s.loop, [&] { return s.sub.synced(); }));
  s.hal.broken_scans = true;
  s.hal.walker = synth::Walker{{2.0, 0.5}, {2.0, 5.5}, 1.0, 0.0};
  REQUIRE(s.call(s.pc, perw::Demand{"laser_human_detector", "Action pool.base/5"}).ok());
  REQUIRE(run_until(s.loop, [&] {
    return std::any_of(s.events.events.begin(), s.events.events.end(),
                       [](const auto& e) { return e.first == "perception.agent.error"; });
  }, 20));
  const auto failed = std::find_if(s.events.events.begin(), s.events.events.end(),
                                   [](const auto& e) { return e.first == "perception.agent.error"; });
  REQUIRE(failed->second.last_error.has_value());
  CHECK(failed->second.last_error->message.find("angle_increment") != std::string::npos);
  const auto a = s.agent("laser_human_detector");
  CHECK(a.state == "running");
  CHECK(a.demands.count("Action pool.base/5") == 1);
}

TEST_CASE("SIGTERM stops worldmodel, listener and perception cleanly and promptly") {
  Stack s;
  Service listener("actionpool-listener", s.robot);
  for (auto* svc : {&s.worldmodel, &s.perception, &listener}) svc->process().signal(SIGTERM);
  for (auto* svc : {&s.worldmodel, &s.perception, &listener}) {
    auto status = svc->process().wait(5);
    REQUIRE_MESSAGE(status.has_value(), svc->node() << " still runs 5 s after SIGTERM");
    CHECK(WIFEXITED(*status));
    CHECK(WEXITSTATUS(*status) == 0);
  }
}
