#pragma once
// The runtime's test peer (runtime_test_peer: a KvService on a Node) started in another process,
// with the endpoints it bound.
#include <doctest/doctest.h>

#include <memory>
#include <string>
#include <vector>

#include "actionpool/proto/wire/codec.hpp"
#include "child_process.hpp"

namespace actionpool::test {

struct Peer {
  std::unique_ptr<ChildProcess> process;
  std::string requests, events;
  explicit Peer(const std::vector<std::string>& args = {}) {
    process = std::make_unique<ChildProcess>(RUNTIME_TEST_PEER, args);
    auto line = process->read_line(10);
    REQUIRE_MESSAGE(line.has_value(), "the peer printed no endpoints");
    auto j = proto::wire::Json::parse(*line);
    requests = j["requests"];
    events = j["events"];
  }
};

}  // namespace actionpool::test
