// Database calls are bounded (issue 7.8): a server that accepts the connection but never answers
// makes open() fail with Unavailable after the configured connect timeout instead of hanging.
#include <doctest/doctest.h>

#include <sys/socket.h>

#include <chrono>

#include "actionpool/worldmodel/stats_store.hpp"
#include "actionpool/worldmodel/world_model.hpp"
#include "refusing_port.hpp"

namespace wm = actionpool::worldmodel;

TEST_CASE("a server that never answers: open() fails after the connect timeout, not never") {
  // The kernel completes the handshake from the listen backlog; nobody ever reads or answers.
  struct Silent : actionpool::test::RefusingPort {
    Silent() { REQUIRE(::listen(fd(), 8) == 0); }
  } silent;
  const std::string url = "postgresql://postgres@127.0.0.1:" + std::to_string(silent.port()) + "/silent";
  wm::WorldModel::Options opt;
  opt.timeouts.connect = std::chrono::seconds(1);
  const auto t0 = std::chrono::steady_clock::now();
  auto m = wm::WorldModel::open(url, opt);
  const auto took = std::chrono::steady_clock::now() - t0;
  REQUIRE(!m.ok());
  CHECK(m.error().code == wm::ErrorCode::Unavailable);
  CHECK(took < std::chrono::seconds(60));  // bounded: without a timeout this call never returned
  auto s = wm::PgStatsStore::open(url, wm::DatabaseTimeouts{std::chrono::seconds(1), std::chrono::milliseconds(500)});
  REQUIRE(!s.ok());
  CHECK(s.error().code == wm::ErrorCode::Unavailable);
}
