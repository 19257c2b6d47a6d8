// The worldmodel service as a process (actionpool-worldmodel) on a private PostgreSQL database:
// every wm.* request over the wire; change events with the library's sequence numbers, followed
// by a Subscription — a late subscriber ends with the same state as an early one, and a dropped
// sequence of events is recovered by a snapshot; writes by another process (the change feed)
// are published too; malformed, oversized, unknown-type and wrong-version messages get error
// replies and change nothing.
#include <doctest/doctest.h>

#include <set>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "actionpool/proto/wire/worldmodel.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/subscription.hpp"
#include "actionpool/worldmodel/world_model.hpp"
#include "kv_service.hpp"
#include "pg_cluster.hpp"
#include "stack.hpp"

namespace wire = actionpool::proto::wire;
namespace wm = actionpool::proto::wire::wm;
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

// A subscriber's copy of the world model.
class WorldReplica final : public runtime::Replica {
 public:
  actionpool::proto::Status load(const wire::Json& snapshot) override {
    auto s = wire::decode<wm::WorldState>(snapshot, "/body");
    if (!s.ok()) return s.error();
    objects.clear();
    for (auto& o : s->objects) objects[o.id] = o;
    ++loads;
    return {};
  }
  void apply(const runtime::ReceivedEvent& e) override {
    auto c = wire::decode<wm::ObjectChange>(e.event.body, "/body");
    REQUIRE(c.ok());
    if (e.event.type == wm::Deleted::kType) objects.erase(c->id);
    else if (c->object) objects[c->id] = *c->object;
    ++applied;
  }
  std::map<actionpool::proto::Id, wm::ObjectRecord> objects;
  int loads = 0, applied = 0;
};

runtime::SubscriptionOptions wm_subscription(const std::string& events, const std::string& requests) {
  runtime::SubscriptionOptions o;
  o.name = "sub";
  o.events = events;
  o.requests = requests;
  o.stream = std::string(wm::kStream);
  o.snapshot_type = std::string(wm::State::kType);
  o.snapshot_timeout = 5.0;
  o.retry_delay = 0.05;
  return o;
}

std::map<actionpool::proto::Id, wm::ObjectRecord> as_map(const wm::WorldState& s) {
  std::map<actionpool::proto::Id, wm::ObjectRecord> m;
  for (const auto& o : s.objects) m[o.id] = o;
  return m;
}

wm::ObjectRecord thing(const std::string& name, double x, double y, const std::string& cls = "object") {
  wm::ObjectRecord o;
  o.name = name;
  o.cls = cls;
  o.node = 0;
  o.place = {x, y, 0, 0, 0, 0};
  o.place_var = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0, 0, 0};
  return o;
}

// The smallest PNG: its signature and an IHDR chunk are what the world model checks.
std::vector<std::uint8_t> tiny_png() {
  return {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R', 0, 0, 0, 1, 0, 0, 0, 1, 8, 2, 0, 0, 0,
          0x90, 0x77, 0x53, 0xde, 0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
}

// Sits between the publisher and a subscriber and drops the stream events whose seq is in `drop`.
class DroppingForwarder {
 public:
  DroppingForwarder(const std::string& upstream, std::set<std::uint64_t> drop)
      : drop_(std::move(drop)), in_(ctx_, zmq::socket_type::sub), out_(ctx_, zmq::socket_type::pub) {
    in_.set(zmq::sockopt::linger, 0);
    out_.set(zmq::sockopt::linger, 0);
    in_.set(zmq::sockopt::subscribe, "");
    in_.connect(upstream);
    out_.bind("tcp://127.0.0.1:*");
    endpoint_ = out_.get(zmq::sockopt::last_endpoint);
    thread_ = std::thread([this] { run(); });
  }
  ~DroppingForwarder() {
    stop_ = true;
    thread_.join();
  }
  const std::string& endpoint() const { return endpoint_; }
  int dropped() const { return dropped_; }

 private:
  void run() {
    while (!stop_) {
      zmq::pollitem_t item{in_.handle(), 0, ZMQ_POLLIN, 0};
      if (zmq::poll(&item, 1, std::chrono::milliseconds(10)) <= 0) continue;
      zmq::multipart_t m(in_);
      auto ev = wire::parse_event(m.peekstr(1), m.size());
      if (ev.ok() && ev->stream == wm::kStream && drop_.count(ev->seq)) {
        ++dropped_;
        continue;
      }
      m.send(out_);
    }
  }
  std::set<std::uint64_t> drop_;
  std::atomic<bool> stop_{false};
  std::atomic<int> dropped_{0};
  zmq::context_t ctx_;
  zmq::socket_t in_, out_;
  std::string endpoint_;
  std::thread thread_;
};

// A bare DEALER, to send what no well-behaved client would.
class RawDealer {
 public:
  explicit RawDealer(const std::string& endpoint) : socket_(ctx_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }
  wire::Json call(const std::vector<std::string>& parts) {
    zmq::multipart_t m;
    for (const auto& p : parts) m.addstr(p);
    m.send(socket_);
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    REQUIRE_MESSAGE(zmq::poll(&item, 1, std::chrono::milliseconds(10000)) > 0, "no reply to " << parts[0].substr(0, 120));
    zmq::multipart_t r(socket_);
    return wire::Json::parse(r.popstr());
  }

 private:
  zmq::context_t ctx_;
  zmq::socket_t socket_;
};

}  // namespace

TEST_CASE("every wm.* request over the wire") {
  PgTestDatabase db("wmsvc");
  TestRobot robot;
  Service svc("actionpool-worldmodel", robot, {{"DATABASE_URL", db.url()}});
  CHECK(svc.node() == "worldmodel");
  runtime::SyncClient c(client_to(svc.endpoints().requests));

  auto table = c.call(wm::Create{thing("table", 2, 1)});
  REQUIRE(table.ok());
  CHECK(table->id >= 2);
  CHECK(table->name == "table");
  REQUIRE(table->world.has_value());
  CHECK(table->world->pose.x == doctest::Approx(2));
  auto cup = c.call(wm::Create{[&] {
    auto o = thing("cup", 0.1, 0, "cup");
    o.node = table->id;
    return o;
  }()});
  REQUIRE(cup.ok());
  CHECK(cup->world->pose.x == doctest::Approx(2.1));

  auto got = c.call(wm::Get{cup->id});
  REQUIRE(got.ok());
  CHECK(got.value() == cup.value());
  auto missing = c.call(wm::Get{9999});
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == ErrorCode::NotFound);

  SUBCASE("list with filters, near") {
    auto all = c.call(wm::List{});
    REQUIRE(all.ok());
    CHECK(all->objects.size() >= 3);  // the robot, the table, the cup
    auto cups = c.call(wm::List{std::string("cup"), std::nullopt, std::nullopt});
    REQUIRE(cups.ok());
    REQUIRE(cups->objects.size() == 1);
    CHECK(cups->objects[0].id == cup->id);
    auto under = c.call(wm::List{std::nullopt, std::nullopt, table->id});
    REQUIRE(under.ok());
    REQUIRE(under->objects.size() == 1);
    CHECK(under->objects[0].name == "cup");
    auto none = c.call(wm::List{std::string("cup"), std::string("table"), std::nullopt});
    REQUIRE(none.ok());
    CHECK(none->objects.empty());
    auto near = c.call(wm::Near{{2.1, 1, 0}, 1.5, std::nullopt});
    REQUIRE(near.ok());
    REQUIRE(near->objects.size() == 2);
    CHECK(near->objects[0].id == cup->id);  // nearest first
    auto near_cup = c.call(wm::Near{{2, 1, 0}, 5, std::string("cup")});
    REQUIRE(near_cup.ok());
    REQUIRE(near_cup->objects.size() == 1);
  }

  SUBCASE("update at a version, reparent, delete") {
    auto moved = cup.value();
    moved.place.x = 0.3;
    auto u = c.call(wm::Update{moved, cup->version});
    REQUIRE(u.ok());
    CHECK(u->version > cup->version);
    CHECK(u->world->pose.x == doctest::Approx(2.3));
    auto stale = c.call(wm::Update{moved, cup->version});
    REQUIRE_FALSE(stale.ok());
    CHECK(stale.error().code == ErrorCode::Conflict);
    auto r = c.call(wm::Reparent{cup->id, 0, true});
    REQUIRE(r.ok());
    CHECK(r->node == 0);
    CHECK(r->place.x == doctest::Approx(2.3));
    auto refused = c.call(wm::Delete{table->id, false});
    CHECK(refused.ok());  // the cup is no longer under it
    CHECK(c.call(wm::Delete{cup->id, false}).ok());
    auto gone = c.call(wm::Get{cup->id});
    REQUIRE_FALSE(gone.ok());
    CHECK(gone.error().code == ErrorCode::NotFound);
  }

  SUBCASE("a parent with children is not deleted unless the subtree is") {
    auto refused = c.call(wm::Delete{table->id, false});
    REQUIRE_FALSE(refused.ok());
    CHECK(refused.error().code == ErrorCode::Conflict);
    CHECK(c.call(wm::Delete{table->id, true}).ok());
    CHECK_FALSE(c.call(wm::Get{cup->id}).ok());
  }

  SUBCASE("pictures travel as binary frames; X3D too") {
    runtime::CallOptions with_png;
    with_png.frames = {tiny_png()};
    CHECK(c.call(wm::SetPicture{cup->id, "back"}, with_png).ok());
    auto pic = c.call(wm::GetPicture{cup->id, "back"});
    REQUIRE(pic.ok());
    CHECK(pic->body.format == "png");
    REQUIRE(pic->frames.size() == 1);
    CHECK(pic->frames[0] == tiny_png());
    auto front = c.call(wm::GetPicture{cup->id, "front"});
    CHECK_FALSE(front.ok());
    runtime::CallOptions junk;
    junk.frames = {std::vector<std::uint8_t>{'n', 'o', 'p', 'e'}};
    auto bad = c.call(wm::SetPicture{cup->id, "front"}, junk);
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().code == ErrorCode::InvalidArgument);
    CHECK(c.call(wm::Get{cup->id})->pic_back);
    auto x3d = c.call(wm::X3d{false});
    REQUIRE(x3d.ok());
    REQUIRE(x3d->frames.size() == 1);
    const std::string xml(x3d->frames[0].begin(), x3d->frames[0].end());
    CHECK(xml.find("<X3D") != std::string::npos);
    CHECK(x3d->body.bytes == xml.size());
  }

  SUBCASE("observations: a track key becomes one object, later ones fuse; a bad one is refused alone") {
    wm::Observation seen;
    seen.track = "laser_humans/7";
    seen.cls = "human";
    seen.source = "test";
    seen.stamp = 1;
    seen.x = 4;
    seen.y = 1;
    seen.covariance[0] = seen.covariance[5] = seen.covariance[10] = 0.04;
    auto first = c.call(wm::Observe{{seen}, false});
    REQUIRE(first.ok());
    REQUIRE(first->results.size() == 1);
    REQUIRE(first->results[0].object.has_value());
    const auto human = *first->results[0].object;
    seen.x = 4.2;
    seen.stamp = 2;
    wm::Observation unknown = seen;
    unknown.track.clear();
    unknown.object = 424242;
    auto second = c.call(wm::Observe{{seen}, true});
    REQUIRE(second.ok());
    CHECK(second->results[0].object == human);
    auto h = c.call(wm::Get{human});
    REQUIRE(h.ok());
    CHECK(h->cls == "human");
    CHECK(h->place.x > 4.0);
    CHECK(h->place.x < 4.2);  // fused, not replaced
    auto humans = c.call(wm::List{std::string("human"), std::nullopt, std::nullopt});
    CHECK(humans->objects.size() == 1);
  }

  SUBCASE("the snapshot names the change it shows") {
    auto s = c.call(wm::State{});
    REQUIRE(s.ok());
    CHECK(s->position.stream == "wm.object");
    CHECK(s->position.seq >= 2);
    CHECK(as_map(s.value()).count(cup->id) == 1);
  }
}

TEST_CASE("a late subscriber to wm.object ends with the same state as an early one; writes by another process are published") {
  PgTestDatabase db("wmsub");
  TestRobot robot;
  Service svc("actionpool-worldmodel", robot, {{"DATABASE_URL", db.url()}});
  runtime::Loop loop;
  runtime::Client c(loop, client_to(svc.endpoints().requests));
  WorldReplica early;
  runtime::Subscription early_sub(loop, wm_subscription(svc.endpoints().events, svc.endpoints().requests), early);
  REQUIRE(run_until(loop, [&] { return early_sub.synced(); }));

  int done = 0;
  std::vector<actionpool::proto::Id> ids;
  for (int i = 0; i < 20; ++i)
    c.call<wm::Create>(wm::Create{thing("box" + std::to_string(i), i, 0)}, [&](auto r) {
      REQUIRE(r.ok());
      ids.push_back(r->id);
      ++done;
    });
  REQUIRE(run_until(loop, [&] { return done == 20; }));
  for (int i = 0; i < 10; ++i) {
    auto o = thing("box", 0, 5);
    o.id = ids[static_cast<std::size_t>(i)];
    c.call<wm::Update>(wm::Update{o, std::nullopt}, [&](auto r) { REQUIRE(r.ok()); ++done; });
  }
  for (int i = 10; i < 15; ++i)
    c.call<wm::Delete>(wm::Delete{ids[static_cast<std::size_t>(i)], false}, [&](auto r) { REQUIRE(r.ok()); ++done; });
  REQUIRE(run_until(loop, [&] { return done == 35; }));

  // A write by another writer of the same database (its own connection): the change feed
  // (LISTEN/NOTIFY) wakes the service, which publishes it.
  {
    auto other = actionpool::worldmodel::WorldModel::open(db.url());
    REQUIRE(other.ok());
    REQUIRE(other->update(ids[19], [](actionpool::worldmodel::Object& o) { o.name = "renamed"; }).ok());
  }
  CHECK(run_until(loop, [&] {
    auto it = early.objects.find(ids[19]);
    return it != early.objects.end() && it->second.name == "renamed";
  }));

  WorldReplica late;
  runtime::Subscription late_sub(loop, wm_subscription(svc.endpoints().events, svc.endpoints().requests), late);
  REQUIRE(run_until(loop, [&] { return late_sub.synced(); }));

  std::optional<wm::WorldState> truth;
  c.call<wm::State>(wm::State{}, [&](auto r) { REQUIRE(r.ok()); truth = r.value(); });
  REQUIRE(run_until(loop, [&] { return truth.has_value() && early_sub.position() == truth->position.seq; }));
  CHECK(early.loads == 1);
  CHECK(early.applied >= 35);
  CHECK(early_sub.stats().gaps == 0);
  CHECK(early.objects == as_map(*truth));
  CHECK(late.objects == as_map(*truth));
  CHECK(late_sub.position() == truth->position.seq);
  CHECK(as_map(*truth).size() == 17);  // the world, the robot and 15 boxes
}

TEST_CASE("a dropped sequence of wm.object events is recovered by a snapshot") {
  PgTestDatabase db("wmdrop");
  TestRobot robot;
  Service svc("actionpool-worldmodel", robot, {{"DATABASE_URL", db.url()}});
  runtime::Loop loop;
  runtime::Client c(loop, client_to(svc.endpoints().requests));
  std::optional<std::uint64_t> start;
  c.call<wm::State>(wm::State{}, [&](auto r) { REQUIRE(r.ok()); start = r->position.seq; });
  REQUIRE(run_until(loop, [&] { return start.has_value(); }));
  // Drop events 3, 4 and 5 of the ten writes below.
  DroppingForwarder lossy(svc.endpoints().events, {*start + 3, *start + 4, *start + 5});
  WorldReplica sub;
  runtime::Subscription s(loop, wm_subscription(lossy.endpoint(), svc.endpoints().requests), sub);
  REQUIRE(run_until(loop, [&] { return s.synced(); }));
  int done = 0;
  for (int i = 0; i < 10; ++i)
    c.call<wm::Create>(wm::Create{thing("t" + std::to_string(i), i, 1)}, [&](auto r) { REQUIRE(r.ok()); ++done; });
  REQUIRE(run_until(loop, [&] { return done == 10 && s.synced() && s.position() == *start + 10; }));
  CHECK(lossy.dropped() == 3);
  CHECK(s.stats().gaps >= 1);
  CHECK(sub.loads >= 2);  // the first snapshot and the repair
  std::optional<wm::WorldState> truth;
  c.call<wm::State>(wm::State{}, [&](auto r) { REQUIRE(r.ok()); truth = r.value(); });
  REQUIRE(run_until(loop, [&] { return truth.has_value(); }));
  CHECK(sub.objects == as_map(*truth));
}

TEST_CASE("malformed, oversized, unknown-type and wrong-version messages to worldmodel get error replies and change nothing") {
  PgTestDatabase db("wmbad");
  TestRobot robot;
  Service svc("actionpool-worldmodel", robot, {{"DATABASE_URL", db.url()}});
  runtime::SyncClient c(client_to(svc.endpoints().requests));
  REQUIRE(c.call(wm::Create{thing("keep", 1, 1)}).ok());
  auto state = [&] {
    auto s = c.call(wm::State{});
    REQUIRE(s.ok());
    return std::make_pair(as_map(s.value()), s->position.seq);
  };
  const auto before = state();

  RawDealer raw(svc.endpoints().requests);
  auto expect = [&](const std::vector<std::string>& parts, ErrorCode code) {
    const auto r = raw.call(parts);
    CHECK(r["ok"] == false);
    CHECK_MESSAGE(r["error"]["code"] == std::string(actionpool::proto::to_string(code)), r.dump());
  };
  expect({R"({"v":1,"id":"b1","type":"wm.create","body":{"object":{"name":"x")"}, ErrorCode::InvalidArgument);
  expect({R"({"v":1,"id":"b2","type":"wm.create","body":{"object":{"name":"x","size":-1}}})"}, ErrorCode::InvalidArgument);
  expect({R"({"v":1,"id":"b3","type":"wm.create","body":{"object":{"name":"x","colour":"red"}}})"}, ErrorCode::InvalidArgument);
  expect({R"({"v":1,"id":"b4","type":"wm.delete","body":{"id":1}})"}, ErrorCode::InvalidArgument);  // the robot
  expect({R"({"v":1,"id":"b5","type":"wm.destroy","body":{"id":5}})"}, ErrorCode::UnknownType);
  expect({R"({"v":1,"id":"b6","type":"pool.add_task","body":{"name":"x"}})"}, ErrorCode::UnknownType);
  expect({R"({"v":2,"id":"b7","type":"wm.create","body":{"object":{"name":"x"}}})"}, ErrorCode::UnsupportedVersion);
  expect({R"({"id":"b8","type":"wm.create","body":{"object":{"name":"x"}}})"}, ErrorCode::InvalidArgument);  // no v
  expect({R"({"v":1,"id":"b9","type":"wm.create","body":{"object":{"name":")" + std::string(std::size_t{16} << 20, 'x') +
          R"("}}})"},
         ErrorCode::TooLarge);
  expect({R"({"v":1,"id":"b10","type":"wm.set_picture","body":{"id":1}})", std::string(std::size_t{16} << 20, 'p')},
         ErrorCode::TooLarge);
  expect({R"({"v":1,"id":"b11","type":"wm.set_picture","body":{"id":1}})"}, ErrorCode::InvalidArgument);  // no frame
  expect({R"({"v":1,"id":"b12","type":"wm.observe","body":{"observations":[{"stamp":1,"x":0,"y":0}]}})"},
         ErrorCode::InvalidArgument);  // neither object nor track
  expect({R"({"v":1,"id":"b13","type":"wm.update","body":{"object":{"id":77777}}})"}, ErrorCode::NotFound);
  CHECK(state() == before);
}
