// CURVE keys configured in SocketOptions reach every socket (src/sockets.cpp apply_security):
// an encrypted conversation works with the server's key, and a client without it gets nothing
// (a timeout, not a hang); with a CurveAuthenticator only the listed client keys get in.
#include <doctest/doctest.h>

#include <zmq.h>

#include <mutex>

#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/curve_auth.hpp"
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

TEST_CASE("with an authenticator, only the robot's listed client keys are admitted; a stranger is refused and logged") {
  if (!zmq_has("curve")) {
    MESSAGE("libzmq without CURVE: skipped");
    return;
  }
  runtime::CurveKeys server = keypair(), listed = keypair(), stranger_keys = keypair();
  std::vector<std::string> lines;
  std::mutex lines_mutex;
  runtime::Log log("auth-test");
  log.set_sink([&](std::string_view l) {
    std::lock_guard<std::mutex> lock(lines_mutex);
    lines.emplace_back(l);
  });
  CHECK_FALSE(runtime::CurveAuthenticator::start({"not a key"}, log).ok());
  auto auth = runtime::CurveAuthenticator::start({listed.public_key}, log);
  REQUIRE(auth.ok());
  auto second = runtime::CurveAuthenticator::start({listed.public_key}, log);
  REQUIRE_FALSE(second.ok());
  CHECK(second.error().code == actionpool::proto::ErrorCode::Conflict);

  runtime::Loop loop;
  runtime::NodeOptions o;
  o.name = "secure";
  o.requests = "tcp://127.0.0.1:*";
  o.heartbeat_interval = 0;
  o.sockets.curve = server;
  auto node = runtime::Node::create(loop, o);
  REQUIRE(node.ok());
  KvService service(*node.value());

  auto client_options = [&](const char* name, runtime::CurveKeys keys, double timeout) {
    runtime::ClientOptions c;
    c.name = name;
    c.endpoint = node.value()->request_endpoint();
    c.timeout = timeout;
    c.retries = 0;
    keys.server_key = server.public_key;
    c.sockets.curve = keys;
    return c;
  };
  runtime::Client good(loop, client_options("good", listed, 2.0));
  std::optional<actionpool::proto::Result<actionpool::proto::wire::Empty>> ok;
  good.call(kv::Set{"a", 1}, [&](auto r) { ok = std::move(r); });
  REQUIRE(run_until(loop, [&] { return ok.has_value(); }));
  CHECK(ok->ok());
  CHECK(auth.value()->admitted() >= 1);

  // Knows the server's public key, so CURVE alone would let it in: the key list keeps it out.
  runtime::Client stranger(loop, client_options("stranger", stranger_keys, 0.5));
  std::optional<actionpool::proto::Result<actionpool::proto::wire::Empty>> refused;
  stranger.call(kv::Set{"a", 2}, [&](auto r) { refused = std::move(r); });
  REQUIRE(run_until(loop, [&] { return refused.has_value(); }));
  REQUIRE_FALSE(refused->ok());
  CHECK(refused->error().code == actionpool::proto::ErrorCode::Timeout);
  CHECK(service.values().at("a") == 1);
  CHECK(auth.value()->refused() >= 1);
  {
    std::lock_guard<std::mutex> lock(lines_mutex);
    bool logged = false;
    for (const auto& l : lines)
      if (l.find("curve.refused") != std::string::npos && l.find(stranger_keys.public_key) != std::string::npos) logged = true;
    CHECK(logged);
    for (const auto& l : lines) CHECK(l.find(stranger_keys.secret_key) == std::string::npos);  // no secret in a log
  }

  // The list can change while it runs: the stranger, once listed, gets in on its next handshake.
  REQUIRE(auth.value()->allow({listed.public_key, stranger_keys.public_key}).ok());
  runtime::Client now_listed(loop, client_options("now-listed", stranger_keys, 2.0));
  std::optional<actionpool::proto::Result<actionpool::proto::wire::Empty>> later;
  now_listed.call(kv::Set{"a", 3}, [&](auto r) { later = std::move(r); });
  REQUIRE(run_until(loop, [&] { return later.has_value(); }));
  CHECK(later->ok());
  CHECK(service.values().at("a") == 3);
}
