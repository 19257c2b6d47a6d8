// The listener service as a process (actionpool-listener) beside actionpool-worldmodel: an EL
// started by a pool fires on a world-model change and its RESPONSE reaches the pool as
// pool.apply_response (the pool here is a recording Node in the test, standing in for S1's pool
// service), re-arms by the documented rule, demands and releases its perception agents; rates
// bound evaluations; time-driven kinds; ELs from the library; thresholds; bad input changes nothing.
#include <doctest/doctest.h>

#include <csignal>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/perception.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/node.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "kv_service.hpp"
#include "pg_cluster.hpp"
#include "stack.hpp"

namespace wire = actionpool::proto::wire;
namespace wm = actionpool::proto::wire::wm;
namespace lw = actionpool::proto::wire::listener;
namespace pw = actionpool::proto::wire::pool;
namespace perw = actionpool::proto::wire::perception;
namespace runtime = actionpool::runtime;
using actionpool::proto::ErrorCode;
using actionpool::proto::TriggerType;
using actionpool::test::PgTestDatabase;
using actionpool::test::run_until;
using actionpool::test::Service;
using actionpool::test::TestRobot;

namespace actionpool {
constexpr double listener_far = 1000.0;  // listener::kFar: the distance to nobody
}

namespace {

runtime::ClientOptions client_to(const std::string& endpoint) {
  runtime::ClientOptions o;
  o.name = "test";
  o.endpoint = endpoint;
  o.timeout = 10.0;
  o.retries = 0;
  return o;
}

runtime::NodeOptions stand_in(const std::string& name, const std::string& requests) {
  runtime::NodeOptions o;
  o.name = name;
  o.requests = requests;
  o.heartbeat_interval = 0;
  return o;
}

// Records what the listener sends to pool "base" and to perception.
struct Peers {
  std::unique_ptr<runtime::Node> pool, perception;
  std::vector<pw::ApplyResponse> responses;
  std::vector<pw::ElError> el_errors;
  std::vector<perw::Demand> demands;
  std::vector<std::string> released;
  Peers(runtime::Loop& loop, const TestRobot& robot) {
    auto p = runtime::Node::create(loop, stand_in("pool.base", robot.at("pool.base").requests));
    REQUIRE(p.ok());
    pool = std::move(p.value());
    pool->handle<pw::ApplyResponse>([this](const pw::ApplyResponse& r, runtime::RequestContext&) -> actionpool::proto::Result<wire::Empty> {
      responses.push_back(r);
      return wire::Empty{};
    });
    pool->handle<pw::ElError>([this](const pw::ElError& r, runtime::RequestContext&) -> actionpool::proto::Result<wire::Empty> {
      el_errors.push_back(r);
      return wire::Empty{};
    });
    auto q = runtime::Node::create(loop, stand_in("perception", robot.at("perception").requests));
    REQUIRE(q.ok());
    perception = std::move(q.value());
    perception->handle<perw::Demand>([this](const perw::Demand& d, runtime::RequestContext&) -> actionpool::proto::Result<wire::Empty> {
      demands.push_back(d);
      return wire::Empty{};
    });
    perception->handle<perw::ReleaseAll>([this](const perw::ReleaseAll& d, runtime::RequestContext&)
                                             -> actionpool::proto::Result<perw::ReleaseAll::Reply> {
      released.push_back(d.who);
      return perw::ReleaseAll::Reply{2};
    });
  }
};

// The el stream as a subscriber sees it.
class ElEvents final : public runtime::Replica {
 public:
  actionpool::proto::Status load(const wire::Json& snapshot) override {
    auto s = wire::decode<lw::ListenerState>(snapshot, "/body");
    if (!s.ok()) return s.error();
    els = s->els;
    return {};
  }
  void apply(const runtime::ReceivedEvent& e) override {
    types.push_back(e.event.type);
    if (e.event.type == lw::ElValue::kType) values.push_back(wire::decode<lw::ElValue>(e.event.body).value());
    if (e.event.type == lw::Triggered::kType) triggered.push_back(wire::decode<lw::Triggered>(e.event.body).value());
  }
  std::size_t count(const std::string& type) const { return static_cast<std::size_t>(std::count(types.begin(), types.end(), type)); }
  std::vector<lw::ElInfo> els;
  std::vector<std::string> types;
  std::vector<lw::ElValue> values;
  std::vector<lw::Triggered> triggered;
};

runtime::SubscriptionOptions el_subscription(const Service& listener) {
  runtime::SubscriptionOptions o;
  o.name = "sub";
  o.events = listener.endpoints().events;
  o.requests = listener.endpoints().requests;
  o.stream = std::string(lw::kStream);
  o.snapshot_type = std::string(lw::State::kType);
  o.snapshot_timeout = 5.0;
  o.retry_delay = 0.05;
  return o;
}

pw::ResponseCommand add_sleep() {
  pw::ResponseCommand r;
  r.command = "addAction";
  r.filename = "Sleep.xml";
  r.pool = "PS";
  r.action = 999;
  return r;
}

lw::ElSpec spec(const std::string& kind, double threshold, TriggerType type, std::optional<actionpool::proto::Id> object = {}) {
  lw::ElSpec s;
  s.kind = kind;
  s.threshold = threshold;
  s.type = type;
  s.object = object;
  s.responses = {add_sleep()};
  return s;
}

wm::ObjectRecord at(actionpool::proto::Id id, const std::string& name, const std::string& cls, double x, double y) {
  wm::ObjectRecord o;
  o.id = id;
  o.name = name;
  o.cls = cls;
  o.node = 0;
  o.place = {x, y, 0, 0, 0, 0};
  o.existence = 0.9;
  return o;
}

// The stack of one test: the world model, the listener, the stand-in peers, a loop to drive them.
struct Stack {
  PgTestDatabase db{"lsn"};
  TestRobot robot;
  runtime::Loop loop;
  Peers peers{loop, robot};
  Service worldmodel{"actionpool-worldmodel", robot, {{"DATABASE_URL", db.url()}}};
  Service listener{"actionpool-listener", robot, {}, {"--seed", "7"}};
  runtime::Client wm{loop, client_to(worldmodel.endpoints().requests)};
  runtime::Client el{loop, client_to(listener.endpoints().requests)};
  ElEvents events;
  runtime::Subscription sub{loop, el_subscription(listener), events};

  template <class T>
  auto call(runtime::Client& c, const T& req) {
    std::optional<actionpool::proto::Result<runtime::ReplyOf<typename T::Reply>>> out;
    c.call<T>(req, [&](auto r) { out = std::move(r); });
    REQUIRE(run_until(loop, [&] { return out.has_value(); }, 15));
    return std::move(*out);
  }
  wm::ObjectRecord put(const wm::ObjectRecord& o) {
    if (o.id == 0) {
      auto r = call(wm, wm::Create{o});
      REQUIRE(r.ok());
      return r.value();
    }
    auto r = call(wm, wm::Update{o, std::nullopt});
    REQUIRE(r.ok());
    return r.value();
  }
  std::vector<lw::ElInfo> list() {
    auto r = call(el, lw::ListEls{});
    REQUIRE(r.ok());
    return r->els;
  }
  lw::ElInfo info(const lw::ElKey& key) {
    for (auto& e : list())
      if (e.key == key) return e;
    FAIL("no EL " << key.pool << "/" << key.task << "/" << key.el);
    return {};
  }
  // Waits until the listener's replica has seen world change `version` of object `id` (its
  // el.value for that EL has been evaluated after it).
  bool settle(const lw::ElKey& key, double value) {
    return run_until(loop, [&] {
      for (auto it = events.values.rbegin(); it != events.values.rend(); ++it)
        if (it->key == key) return std::abs(it->value - value) < 1e-9;
      return false;
    }, 10);
  }
};

}  // namespace

TEST_CASE("an EL fires on a world-model change, its response reaches the pool, and it re-arms on the far side") {
  Stack s;
  REQUIRE(run_until(s.loop, [&] { return s.sub.synced(); }));
  const lw::ElKey key{"base", 3, 1};
  auto started = s.call(s.el, lw::StartEl{key, 7, spec("human_too_close", 1.0, TriggerType::Below), "human_too_close.xml"});
  REQUIRE(started.ok());
  CHECK(s.settle(key, actionpool::listener_far));
  // It demanded its perception agents for itself.
  REQUIRE(run_until(s.loop, [&] { return s.peers.demands.size() == 2; }));
  CHECK(s.peers.demands[0].agent == "laser_human_detector");
  CHECK(s.peers.demands[1].agent == "pose_forwarder");
  CHECK(s.peers.demands[0].who == "EL base/3/1");

  auto human = s.put(at(0, "walker", "human", 3, 0));
  CHECK(s.settle(key, 3.0));
  CHECK(s.peers.responses.empty());

  human.place.x = 0.5;
  s.put(human);
  REQUIRE(run_until(s.loop, [&] { return s.peers.responses.size() == 1; }));
  const auto& r = s.peers.responses[0];
  CHECK(r.response == add_sleep());
  CHECK(r.el == pw::ElSource{3, 7, 1});
  REQUIRE(run_until(s.loop, [&] { return s.events.triggered.size() == 1; }));
  CHECK(s.events.triggered[0].value == doctest::Approx(0.5));
  CHECK(s.events.triggered[0].threshold == 1.0);
  CHECK_FALSE(s.info(key).armed);

  human.place.x = 0.6;  // still too close: disarmed, no second trigger
  s.put(human);
  CHECK(s.settle(key, 0.6));
  human.place.x = 3;  // the far side: re-armed
  s.put(human);
  CHECK(s.settle(key, 3.0));
  CHECK(s.info(key).armed);
  human.place.x = 0.4;
  s.put(human);
  REQUIRE(run_until(s.loop, [&] { return s.peers.responses.size() == 2; }));
  CHECK(s.events.triggered.size() == 2);
  const auto info = s.info(key);
  CHECK(info.triggers == 2);
  CHECK(info.demands.size() == 2);
  CHECK(info.action == 7);

  REQUIRE(s.call(s.el, lw::StopEl{key}).ok());
  REQUIRE(run_until(s.loop, [&] { return s.peers.released.size() == 1; }));
  CHECK(s.peers.released[0] == "EL base/3/1");
  CHECK(s.list().empty());
  REQUIRE(run_until(s.loop, [&] { return s.events.count("el.stopped") == 1; }));
  CHECK(s.events.count("el.started") == 1);
  human.place.x = 3;
  s.put(human);
  human.place.x = 0.3;
  s.put(human);
  // Another EL that has seen the last write proves the listener took it in: the stopped one fired nothing.
  const lw::ElKey witness{"base", 3, 2};
  REQUIRE(s.call(s.el, lw::StartEl{witness, 8, spec("wm_attribute_x", 100, TriggerType::Above, human.id), ""}).ok());
  CHECK(s.settle(witness, 0.3));
  CHECK(s.peers.responses.size() == 2);
}

TEST_CASE("a generic world-model condition: an attribute and a distance between two objects; its rate bounds evaluations") {
  Stack s;
  REQUIRE(run_until(s.loop, [&] { return s.sub.synced(); }));
  auto box = s.put(at(0, "box", "object", 5, 0));
  auto ball = s.put(at(0, "ball", "object", 5, 2));
  const lw::ElKey dist{"base", 4, 1}, attr{"PS", 0, 2};
  REQUIRE(s.call(s.el, lw::StartEl{dist, 9, spec("wm_distance_" + std::to_string(ball.id), 1.0, TriggerType::Below, box.id), ""}).ok());
  auto rated = spec("wm_attribute_x", 10.0, TriggerType::Above, box.id);
  rated.rate_hz = 5;
  REQUIRE(s.call(s.el, lw::StartEl{attr, 0, rated, ""}).ok());
  CHECK(s.settle(dist, 2.0));
  CHECK(s.settle(attr, 5.0));

  ball.place.y = 0.5;
  s.put(ball);
  REQUIRE(run_until(s.loop, [&] { return s.peers.responses.size() == 1; }));
  CHECK(s.peers.responses[0].el == pw::ElSource{4, 9, 1});

  // 20 changes of the box within well under a second: at most rate × elapsed + 2 evaluations,
  // and the last change is evaluated (at the end of the rate's gap, not dropped).
  const double t0 = runtime::Clock::wall_now();
  const auto before = s.info(attr).evaluations;
  for (int i = 1; i <= 20; ++i) {
    box.place.x = 5 + 0.1 * i;
    s.put(box);
  }
  CHECK(s.settle(attr, 7.0));
  const double elapsed = runtime::Clock::wall_now() - t0;
  const auto evaluations = s.info(attr).evaluations - before;
  CHECK(evaluations >= 1);
  CHECK(static_cast<double>(evaluations) <= 5 * elapsed + 2);
  MESSAGE("20 changes in " << elapsed << " s: " << evaluations << " evaluations at rate_hz 5");

  // A missing object is an EL error, reported once and to the pool.
  REQUIRE(s.call(s.wm, wm::Delete{ball.id, false}).ok());
  REQUIRE(run_until(s.loop, [&] { return s.peers.el_errors.size() == 1; }));
  CHECK(s.peers.el_errors[0].el == pw::ElSource{4, 9, 1});
  CHECK(s.peers.el_errors[0].error.code == ErrorCode::NotFound);
  CHECK(s.peers.el_errors[0].error.severity == actionpool::proto::Severity::Recoverable);
  CHECK(s.info(dist).error.has_value());
}

TEST_CASE("time-driven kinds (timer, the random test_EL), ELs from the library, thresholds, removal") {
  Stack s;
  REQUIRE(run_until(s.loop, [&] { return s.sub.synced(); }));
  const lw::ElKey timer{"base", 5, 1}, random{"base", 5, 2};
  REQUIRE(s.call(s.el, lw::StartEl{timer, 11, spec("timer", 0.3, TriggerType::Above), ""}).ok());
  auto fast = spec("test_EL", 0.9, TriggerType::Above);
  fast.rate_hz = 100;
  REQUIRE(s.call(s.el, lw::StartEl{random, 12, fast, ""}).ok());
  const double t0 = runtime::Clock::wall_now();
  REQUIRE(run_until(s.loop, [&] {
    return std::any_of(s.peers.responses.begin(), s.peers.responses.end(), [](const auto& r) { return r.el.action == 11; });
  }));
  CHECK(runtime::Clock::wall_now() - t0 >= 0.25);
  REQUIRE(run_until(s.loop, [&] {
    return std::any_of(s.peers.responses.begin(), s.peers.responses.end(), [](const auto& r) { return r.el.action == 12; });
  }));
  CHECK(s.info(timer).triggers == 1);  // a timer fires once: its value never falls back
  REQUIRE(s.call(s.el, lw::RemoveEl{random}).ok());
  REQUIRE(s.call(s.el, lw::RemoveEl{timer}).ok());

  // The thesis' ELtest.xml, added by a user as an independent EL.
  lw::AddEl add;
  add.pool = "PS";
  add.filename = "ELtest.xml";
  auto key = s.call(s.el, add);
  REQUIRE(key.ok());
  CHECK(key->task == 0);
  CHECK(key->el == 1);
  const auto info = s.info(key.value());
  CHECK(info.spec.kind == "test_EL");
  CHECK(info.spec.threshold == doctest::Approx(0.9));
  REQUIRE(info.spec.responses.size() == 2);
  CHECK(info.spec.responses[1].command == "removeEL");
  auto again = s.call(s.el, add);  // the next free EL_ID
  REQUIRE(again.ok());
  CHECK(again->el == 2);
  REQUIRE(s.call(s.el, lw::RemoveEl{key.value()}).ok());
  REQUIRE(s.call(s.el, lw::RemoveEl{again.value()}).ok());

  // Changing a threshold alone never fires; the next crossing does.
  auto box = s.put(at(0, "box", "object", 2, 0));
  const lw::ElKey th{"base", 6, 1};
  REQUIRE(s.call(s.el, lw::StartEl{th, 13, spec("wm_attribute_x", 5.0, TriggerType::Above, box.id), ""}).ok());
  CHECK(s.settle(th, 2.0));
  REQUIRE(s.call(s.el, lw::SetThreshold{th, 1.0}).ok());
  CHECK_FALSE(s.info(th).armed);
  box.place.x = 0.5;
  s.put(box);
  CHECK(s.settle(th, 0.5));
  CHECK(s.info(th).armed);
  const auto n = s.peers.responses.size();
  box.place.x = 3;
  s.put(box);
  REQUIRE(run_until(s.loop, [&] { return s.peers.responses.size() == n + 1; }));
  CHECK(s.peers.responses.back().el.action == 13);
  CHECK(s.info(th).spec.threshold == 1.0);
}

TEST_CASE("malformed, oversized, unknown-type, wrong-version and refused messages to the listener change nothing") {
  Stack s;
  REQUIRE(run_until(s.loop, [&] { return s.sub.synced(); }));
  const lw::ElKey key{"base", 3, 1};
  REQUIRE(s.call(s.el, lw::StartEl{key, 7, spec("human_too_close", 1.0, TriggerType::Below), ""}).ok());
  REQUIRE(s.settle(key, actionpool::listener_far));
  REQUIRE(run_until(s.loop, [&] { return s.info(key).demands.size() == 2; }));
  auto state = [&] {
    auto r = s.call(s.el, lw::State{});
    REQUIRE(r.ok());
    auto els = r->els;
    for (auto& e : els) e.evaluations = 0, e.value.reset();  // evaluations go on; what they are does not matter here
    return std::make_pair(els, r->position.seq);
  };
  const auto before = state();

  auto refused = [&](const auto& req, ErrorCode code) {
    auto r = s.call(s.el, req);
    REQUIRE_FALSE(r.ok());
    CHECK_MESSAGE(r.error().code == code, r.error().message);
  };
  refused(lw::StartEl{{"base", 3, 2}, 7, spec("no_such_kind", 1, TriggerType::Above), ""}, ErrorCode::NotFound);
  refused(lw::StartEl{{"nowhere", 3, 2}, 7, spec("timer", 1, TriggerType::Above), ""}, ErrorCode::NotFound);
  refused(lw::StopEl{{"base", 3, 9}}, ErrorCode::NotFound);
  refused(lw::SetThreshold{{"base", 3, 9}, 2}, ErrorCode::NotFound);
  lw::AddEl missing;
  missing.pool = "base";
  missing.filename = "no_such_el.xml";
  refused(missing, ErrorCode::NotFound);
  lw::AddEl sneaky = missing;
  sneaky.filename = "../els/ELtest.xml";
  refused(sneaky, ErrorCode::InvalidArgument);
  lw::AddEl taken;
  taken.pool = "base";
  taken.task = 3;
  taken.el = 1;
  taken.spec = spec("timer", 1, TriggerType::Above);
  refused(taken, ErrorCode::Conflict);

  zmq::context_t ctx;
  zmq::socket_t raw(ctx, zmq::socket_type::dealer);
  raw.set(zmq::sockopt::linger, 0);
  raw.connect(s.listener.endpoints().requests);
  auto expect = [&](const std::vector<std::string>& parts, ErrorCode code) {
    zmq::multipart_t m;
    for (const auto& p : parts) m.addstr(p);
    m.send(raw);
    zmq::pollitem_t item{raw.handle(), 0, ZMQ_POLLIN, 0};
    REQUIRE(zmq::poll(&item, 1, std::chrono::milliseconds(10000)) > 0);
    zmq::multipart_t reply(raw);
    auto j = wire::Json::parse(reply.popstr());
    CHECK(j["ok"] == false);
    CHECK_MESSAGE(j["error"]["code"] == std::string(actionpool::proto::to_string(code)), j.dump());
  };
  expect({R"({"v":1,"id":"b1","type":"listener.start_el","body":{"key":{"pool":"base","task":3,)"}, ErrorCode::InvalidArgument);
  expect({R"({"v":1,"id":"b2","type":"listener.set_threshold","body":{"key":{"pool":"base","task":3,"el":1},"threshold":"low"}})"},
         ErrorCode::InvalidArgument);
  expect({R"({"v":1,"id":"b3","type":"listener.stop_el","body":{"key":{"pool":"base","task":-3,"el":1}}})"}, ErrorCode::InvalidArgument);
  expect({R"({"v":1,"id":"b4","type":"listener.add_el","body":{"pool":"base"}})"}, ErrorCode::InvalidArgument);
  expect({R"({"v":1,"id":"b5","type":"listener.explode","body":{}})"}, ErrorCode::UnknownType);
  expect({R"({"v":1,"id":"b6","type":"wm.get","body":{"id":1}})"}, ErrorCode::UnknownType);
  expect({R"({"v":3,"id":"b7","type":"listener.stop_el","body":{"key":{"pool":"base","task":3,"el":1}}})"},
         ErrorCode::UnsupportedVersion);
  expect({R"({"v":1,"id":"b8","type":"listener.stop_el","body":{"key":{"pool":"base","task":3,"el":1}},"pad":")" +
          std::string(std::size_t{16} << 20, ' ') + R"("})"},
         ErrorCode::TooLarge);
  expect({R"({"v":1,"id":"b9","type":"listener.stop_el","body":{"key":{"pool":"base","task":3,"el":1}}})", "frame"},
         ErrorCode::InvalidArgument);
  CHECK(state() == before);
  CHECK(s.list().size() == 1);
}

TEST_CASE("the world model killed and restarted: the listener re-syncs its replica and its ELs fire again") {
  Stack s;
  REQUIRE(run_until(s.loop, [&] { return s.sub.synced(); }));
  const lw::ElKey key{"base", 3, 1};
  REQUIRE(s.call(s.el, lw::StartEl{key, 7, spec("human_too_close", 1.0, TriggerType::Below), ""}).ok());
  auto human = s.put(at(0, "walker", "human", 3, 0));
  CHECK(s.settle(key, 3.0));

  s.worldmodel.process().signal(SIGKILL);
  REQUIRE(s.worldmodel.process().wait(10).has_value());
  // While it is down, a write times out (never hangs) ...
  runtime::ClientOptions quick = client_to(s.robot.at("worldmodel").requests);
  quick.timeout = 0.2;
  runtime::Client impatient(s.loop, quick);
  auto down = s.call(impatient, wm::Get{1});
  REQUIRE_FALSE(down.ok());
  CHECK(down.error().code == ErrorCode::Timeout);
  // ... and the listener keeps its last world, its EL still running.
  CHECK(s.list().size() == 1);

  Service again("actionpool-worldmodel", s.robot, {{"DATABASE_URL", s.db.url()}});
  human.place.x = 0.5;
  s.put(human);  // the same client reconnects to the same ipc endpoint
  REQUIRE(run_until(s.loop, [&] { return s.peers.responses.size() == 1; }, 20));
  CHECK(s.peers.responses[0].el == pw::ElSource{3, 7, 1});
}
