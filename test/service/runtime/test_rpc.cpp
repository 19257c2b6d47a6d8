// Requests over real sockets: typed request/reply, the node's boundary (every kind of bad input
// gets an error reply and changes nothing, checked against the peer's state in another
// process), replies kept for retries, the Lazy Pirate client against a dead peer and a late one,
// binary frames, structured logs.
#include <doctest/doctest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/node.hpp"
#include "child_process.hpp"
#include "peer.hpp"
#include "kv_service.hpp"

namespace wire = actionpool::proto::wire;
namespace runtime = actionpool::runtime;
namespace kv = actionpool::test::kv;
using actionpool::proto::ErrorCode;
using actionpool::test::ChildProcess;
using actionpool::test::Peer;
using actionpool::test::KvService;
using actionpool::test::run_until;

namespace {


// A bare DEALER, to send what no well-behaved client would.
class RawDealer {
 public:
  explicit RawDealer(const std::string& endpoint) : socket_(ctx_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }
  void send(const std::vector<std::string>& parts) {
    zmq::multipart_t m;
    for (const auto& p : parts) m.addstr(p);
    m.send(socket_);
  }
  // The reply's JSON, or nullopt when none came within `timeout` seconds.
  std::optional<wire::Json> receive(double timeout = 5.0) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(static_cast<long>(timeout * 1000))) <= 0) return std::nullopt;
    zmq::multipart_t m(socket_);
    return wire::Json::parse(m.popstr());
  }
  wire::Json call(const std::string& text) {
    send({text});
    auto r = receive();
    REQUIRE_MESSAGE(r.has_value(), "no reply to " << text.substr(0, 200));
    return *r;
  }

 private:
  zmq::context_t ctx_;
  zmq::socket_t socket_;
};

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

runtime::NodeOptions local_node(const std::string& name) {
  runtime::NodeOptions o;
  o.name = name;
  o.requests = "tcp://127.0.0.1:*";
  o.events = "tcp://127.0.0.1:*";
  o.heartbeat_interval = 0.1;
  return o;
}

}  // namespace

TEST_CASE("typed request and reply between a node and a client, over tcp and inproc") {
  runtime::Loop loop;
  for (const std::string endpoint : {"tcp://127.0.0.1:*", "inproc://rpc-test"}) {
    CAPTURE(endpoint);
    auto o = local_node("kv");
    o.requests = endpoint;
    auto node = runtime::Node::create(loop, o);
    REQUIRE(node.ok());
    const std::string bound = node.value()->request_endpoint();
    if (endpoint.rfind("tcp", 0) == 0) CHECK(bound.find(":*") == std::string::npos);  // the real port
    KvService service(*node.value());
    runtime::Client client(loop, {.name = "t", .endpoint = bound, .timeout = 2.0, .retries = 0, .sockets = {}});

    std::optional<actionpool::proto::Result<wire::Empty>> set;
    client.call(kv::Set{"a", 7}, [&](actionpool::proto::Result<wire::Empty> r) { set = std::move(r); });
    REQUIRE(run_until(loop, [&] { return set.has_value(); }));
    CHECK(set->ok());
    CHECK(service.values().at("a") == 7);

    std::optional<actionpool::proto::Result<kv::ValueReply>> got, missing;
    client.call(kv::Get{"a"}, [&](auto r) { got = std::move(r); });
    client.call(kv::Get{"zz"}, [&](auto r) { missing = std::move(r); });  // two in flight at once
    REQUIRE(run_until(loop, [&] { return got && missing; }));
    REQUIRE(got->ok());
    CHECK(got->value().value == 7);
    REQUIRE_FALSE(missing->ok());
    CHECK(missing->error().code == ErrorCode::NotFound);  // the handler's error reaches the caller
    CHECK(missing->error().message == "no key 'zz'");

    std::optional<actionpool::proto::Result<wire::NodeInfo>> ping;
    client.call(wire::Ping{}, [&](auto r) { ping = std::move(r); });
    REQUIRE(run_until(loop, [&] { return ping.has_value(); }));
    REQUIRE(ping->ok());
    CHECK(ping->value().node == "kv");
    CHECK(ping->value().incarnation == node.value()->incarnation());
    CHECK(ping->value().streams.at("test.kv") == 1);
    CHECK(std::find(ping->value().serves.begin(), ping->value().serves.end(), "test.set") != ping->value().serves.end());
  }
}

TEST_CASE("bad input gets an error reply naming what is wrong, and changes nothing (peer in another process)") {
  Peer peer;
  runtime::SyncClient client({.name = "t", .endpoint = peer.requests, .timeout = 5.0, .retries = 0, .sockets = {}});
  REQUIRE(client.call(kv::Set{"a", 1}).ok());
  auto state = [&] {
    auto s = client.call(kv::State{});
    REQUIRE(s.ok());
    auto c = client.call(kv::Count{});
    REQUIRE(c.ok());
    return std::make_tuple(s->values, s->position.seq, c->sets);
  };
  const auto before = state();

  RawDealer raw(peer.requests);
  auto expect = [&](const std::string& text, ErrorCode code, const std::string& message) {
    const auto r = raw.call(text);
    CHECK(r["ok"] == false);
    CHECK(r["error"]["code"] == std::string(actionpool::proto::to_string(code)));
    CHECK(r["error"]["message"].get<std::string>() == message);
    return r;
  };
  const auto m = expect(R"({"v":1,"id":"bad-1","type":"test.set","body":{"key":"a","value":5)", ErrorCode::InvalidArgument,
                        "malformed JSON: parse error at line 1, column 66: syntax error while parsing object - unexpected end of input; expected '}'");
  CHECK(m["id"] == "bad-1");  // the error reaches its caller: the id is read even from broken JSON
  expect(R"({"v":1,"id":"bad-2","type":"test.set","body":{"key":"a","value":"five"}})", ErrorCode::InvalidArgument,
         "/body/value: expected an integer, got a string");
  expect(R"({"v":1,"id":"bad-3","type":"test.set","body":{"key":"a","value":2000000}})", ErrorCode::InvalidArgument,
         "/body/value: must be <= 1000000, got 2000000");
  expect(R"({"v":1,"id":"bad-4","type":"test.set","body":{"key":"","value":5}})", ErrorCode::InvalidArgument,
         "/body/key: must not be empty");
  expect(R"({"v":1,"id":"bad-5","type":"test.sett","body":{"key":"a","value":5}})", ErrorCode::UnknownType,
         "unknown message type 'test.sett'");
  expect(R"({"v":1,"id":"bad-6","type":"pool.add_task","body":{"name":"x"}})", ErrorCode::UnknownType,
         "'pool.add_task' is not served by peer");
  expect(R"({"v":2,"id":"bad-7","type":"test.set","body":{"key":"a","value":5}})", ErrorCode::UnsupportedVersion,
         "/v: unsupported wire version 2 (this node speaks version 1)");
  expect(R"({"v":1,"id":"bad-8","type":"test.boom","body":{}})", ErrorCode::Internal,
         "internal error handling test.boom: boom");
  // 16 MiB in one message: refused with too_large, and still answered.
  const std::string huge = R"({"v":1,"id":"bad-9","type":"test.set","body":{"key":"a","value":5,"pad":")" +
                           std::string(std::size_t{16} << 20, 'x') + R"("}})";
  expect(huge, ErrorCode::TooLarge, "message of " + std::to_string(huge.size()) + " bytes exceeds the limit of 8388608 bytes");
  // 16 MiB as binary frames beside a small JSON.
  raw.send({R"({"v":1,"id":"bad-10","type":"test.blob","body":{}})", std::string(std::size_t{16} << 20, 'b')});
  auto big = raw.receive();
  REQUIRE(big.has_value());
  CHECK((*big)["error"]["code"] == "too_large");
  // A frame where none belongs.
  raw.send({R"({"v":1,"id":"bad-11","type":"test.set","body":{"key":"a","value":5}})", "stray"});
  auto stray = raw.receive();
  REQUIRE(stray.has_value());
  CHECK((*stray)["error"]["message"] == "/: test.set takes 0 binary frame(s) after the JSON, got 1");
  // Without a readable id nothing can be answered: no reply, and the node is unharmed.
  raw.send({"garbage"});
  CHECK_FALSE(raw.receive(0.3).has_value());

  CHECK(state() == before);  // values, stream position and handler executions all unchanged
  auto ping = client.call(wire::Ping{});
  REQUIRE(ping.ok());
  CHECK(ping->node == "peer");
}

TEST_CASE("a retried request id is applied once: the node replays its reply") {
  Peer peer;
  RawDealer first(peer.requests), second(peer.requests);
  const std::string set = R"({"v":1,"id":"retry-1","type":"test.set","from":"t","body":{"key":"r","value":3}})";
  CHECK(first.call(set)["ok"] == true);
  CHECK(second.call(set)["ok"] == true);  // the retry, from a new connection as the Lazy Pirate makes it
  const auto count = first.call(R"({"v":1,"id":"count-1","type":"test.count","body":{}})");
  CHECK(count["body"]["sets"] == 1);

  // A retry that arrives while the first attempt is still being worked on joins it.
  const std::string slow = R"({"v":1,"id":"retry-2","type":"test.slow","body":{"ms":300}})";
  first.send({slow});
  second.send({slow});
  auto a = first.receive(), b = second.receive();
  REQUIRE(a.has_value());
  REQUIRE(b.has_value());
  CHECK((*a)["body"]["executions"] == 1);
  CHECK((*b)["body"]["executions"] == 1);
}

TEST_CASE("a dead peer gives a timeout error within the bound, never a hang") {
  const std::string nowhere = "tcp://127.0.0.1:" + std::to_string(free_port());
  runtime::SyncClient client({.name = "t", .endpoint = nowhere, .timeout = 0.2, .retries = 2, .sockets = {}});
  const double t0 = runtime::Clock::wall_now();
  auto r = client.call(kv::Get{"a"});
  const double took = runtime::Clock::wall_now() - t0;
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::Timeout);
  CHECK(r.error().message.find("no reply from " + nowhere + " to test.get") == 0);
  CHECK(r.error().message.find("after 3 attempt(s) of 200 ms") != std::string::npos);
  CHECK(took >= 0.55);
  CHECK(took < 2.0);

  // A peer killed with SIGKILL mid-conversation: the same.
  Peer peer;
  runtime::SyncClient to_peer({.name = "t", .endpoint = peer.requests, .timeout = 0.2, .retries = 1, .sockets = {}});
  REQUIRE(to_peer.call(kv::Set{"a", 1}).ok());
  peer.process->signal(SIGKILL);
  REQUIRE(peer.process->wait(5).has_value());
  auto dead = to_peer.call(kv::Get{"a"});
  REQUIRE_FALSE(dead.ok());
  CHECK(dead.error().code == ErrorCode::Timeout);
}

TEST_CASE("the Lazy Pirate client reaches a server that comes up late, with the same request id") {
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(free_port());
  runtime::SyncClient client({.name = "t", .endpoint = endpoint, .timeout = 0.3, .retries = 20, .sockets = {}});
  runtime::CallOptions with_id;
  with_id.id = "late-1";
  auto future = std::async(std::launch::async, [&] { return client.call(kv::Set{"late", 9}, with_id); });
  auto reconnects = [&] { return runtime::call_on_loop(client.loop(), [&] { return client.client().reconnects(); }).get(); };
  // Nobody there: the client times out, reconnects and resends; then the server starts.
  while (reconnects() < 2 && future.wait_for(std::chrono::milliseconds(10)) == std::future_status::timeout) {
  }
  REQUIRE(future.wait_for(std::chrono::seconds(0)) == std::future_status::timeout);
  Peer peer({"--requests", endpoint});
  REQUIRE(future.wait_for(std::chrono::seconds(10)) == std::future_status::ready);
  auto r = future.get();
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  runtime::SyncClient check({.name = "c", .endpoint = endpoint, .timeout = 5.0, .retries = 0, .sockets = {}});
  auto count = check.call(kv::Count{});
  REQUIRE(count.ok());
  CHECK(count->sets == 1);  // every resend carried id late-1: applied once
  CHECK(reconnects() >= 2);
  auto got = check.call(kv::Get{"late"});
  REQUIRE(got.ok());
  CHECK(got->value == 9);
}

TEST_CASE("binary frames travel beside the JSON, byte for byte") {
  Peer peer;
  runtime::SyncClient client({.name = "t", .endpoint = peer.requests, .timeout = 5.0, .retries = 0, .sockets = {}});
  runtime::Frame blob(std::size_t{1} << 20);
  for (std::size_t i = 0; i < blob.size(); ++i) blob[i] = static_cast<std::uint8_t>(i * 7 + 3);
  runtime::CallOptions with_blob;
  with_blob.frames = {blob};
  auto r = client.call(kv::Blob{}, with_blob);
  REQUIRE(r.ok());
  CHECK(r->body.bytes == blob.size());
  REQUIRE(r->frames.size() == 1);
  CHECK(r->frames[0] == blob);
  auto none = client.call(kv::Blob{});
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message == "/: test.blob takes 1 binary frame(s) after the JSON, got 0");
}

TEST_CASE("structured logs: one JSON line per event with the service name and the request id") {
  runtime::Loop loop;
  std::vector<std::string> lines;  // outlives the node, which logs its stop
  auto node = runtime::Node::create(loop, local_node("pool.base"));
  REQUIRE(node.ok());
  node.value()->log().set_sink([&](std::string_view l) { lines.emplace_back(l); });
  KvService service(*node.value());
  runtime::Client client(loop, {.name = "t", .endpoint = node.value()->request_endpoint(), .timeout = 2, .retries = 0, .sockets = {}});
  std::optional<actionpool::proto::Result<kv::ValueReply>> r;
  const std::string id = client.call(kv::Get{"nothing"}, [&](auto x) { r = std::move(x); });
  REQUIRE(run_until(loop, [&] { return r.has_value(); }));
  bool found = false;
  for (const auto& l : lines) {
    auto j = wire::Json::parse(l);  // every line is one JSON object
    CHECK(j["service"] == "pool.base");
    CHECK(j.contains("ts"));
    CHECK(j.contains("level"));
    if (j["event"] == "request.failed") {
      found = true;
      CHECK(j["id"] == id);
      CHECK(j["type"] == "test.get");
      CHECK(j["code"] == "not_found");
    }
  }
  CHECK(found);
}
