// CURVE keys configured in SocketOptions reach every socket (src/sockets.cpp apply_security):
// an encrypted conversation works with the server's key, and a client without it gets nothing
// (a timeout, not a hang). Admitting only listed client keys (ZAP) is issue 9's.
#include <doctest/doctest.h>

#include <zmq.h>

#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/node.hpp"
#include "kv_service.hpp"

namespace runtime = actionpool::runtime;
namespace kv = actionpool::test::kv;
using actionpool::test::KvService;
using actionpool::test::run_until;

namespace {
runtime::CurveKeys keypair() {
  char pub[41], sec[41];
  REQUIRE(zmq_curve_keypair(pub, sec) == 0);
  return {pub, sec, {}};
}
}  // namespace

TEST_CASE("with CURVE keys configured, a client that knows the server's key talks; one that does not, does not") {
  if (!zmq_has("curve")) {
    MESSAGE("libzmq without CURVE: skipped");
    return;
  }
  runtime::Loop loop;
  runtime::NodeOptions o;
  o.name = "secure";
  o.requests = "tcp://127.0.0.1:*";
  o.heartbeat_interval = 0;
  o.sockets.curve = keypair();
  auto node = runtime::Node::create(loop, o);
  REQUIRE(node.ok());
  KvService service(*node.value());

  runtime::ClientOptions good;
  good.name = "good";
  good.endpoint = node.value()->request_endpoint();
  good.timeout = 2.0;
  good.retries = 0;
  good.sockets.curve = keypair();
  good.sockets.curve->server_key = o.sockets.curve->public_key;
  runtime::Client client(loop, good);
  std::optional<actionpool::proto::Result<actionpool::proto::wire::Empty>> ok;
  client.call(kv::Set{"a", 1}, [&](auto r) { ok = std::move(r); });
  REQUIRE(run_until(loop, [&] { return ok.has_value(); }));
  CHECK(ok->ok());

  runtime::ClientOptions plain = good;
  plain.name = "plain";
  plain.timeout = 0.3;
  plain.sockets.curve.reset();
  runtime::Client stranger(loop, plain);
  std::optional<actionpool::proto::Result<actionpool::proto::wire::Empty>> refused;
  stranger.call(kv::Set{"a", 2}, [&](auto r) { refused = std::move(r); });
  REQUIRE(run_until(loop, [&] { return refused.has_value(); }));
  REQUIRE_FALSE(refused->ok());
  CHECK(refused->error().code == actionpool::proto::ErrorCode::Timeout);
  CHECK(service.values().at("a") == 1);
}
