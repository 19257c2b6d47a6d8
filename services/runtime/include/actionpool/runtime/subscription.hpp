#pragma once
// A subscription to one event stream of a node that survives late joining and lost events (the
// zguide's Clone pattern, SPEC §4). It subscribes first, then asks the node for its `*.state`
// snapshot; the snapshot names the stream position it reflects, events up to it are dropped and
// the buffered ones after it applied in order. Later, a sequence gap, a heartbeat that names a
// later sequence than the last applied one (a lost tail), or a new incarnation of the publisher
// (it restarted) each take a new snapshot. What the state is stays the service's: it plugs in
// as a Replica. Without a snapshot type the stream is latest-value (sensors): gaps are counted,
// not repaired. Loop thread only.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/wire/envelope.hpp"
#include "actionpool/runtime/frames.hpp"
#include "actionpool/runtime/loop.hpp"
#include "actionpool/runtime/socket_options.hpp"

namespace actionpool::runtime {

struct ReceivedEvent {
  std::string topic;
  proto::wire::Event event;
  Frames frames;
};

// The subscriber's copy of the publisher's state.
class Replica {
 public:
  virtual ~Replica() = default;
  // Replace everything with a `*.state` reply body. An error leaves the subscription unsynced;
  // it asks again later.
  virtual proto::Status load(const proto::wire::Json& snapshot) = 0;
  // One event of the stream, in sequence order, after the snapshot or event before it.
  virtual void apply(const ReceivedEvent& event) = 0;
};

struct SubscriptionOptions {
  std::string name = "subscriber";  // in its snapshot requests' ids
  std::string events;               // the publisher's PUB endpoint
  std::string requests;             // its ROUTER endpoint, for snapshots
  std::string stream;               // e.g. "pool.base", "wm.object"
  std::string snapshot_type;        // e.g. "pool.state"; "" = latest-value stream
  double snapshot_timeout = 1.0;    // wall seconds per attempt
  int snapshot_retries = 2;
  double retry_delay = 0.2;         // wall seconds before asking again after a failed snapshot
  std::size_t max_buffered = 100000;  // events held while a snapshot is on its way
  SocketOptions sockets;
};

struct SubscriptionStats {
  std::uint64_t received = 0;    // events of the stream
  std::uint64_t applied = 0;
  std::uint64_t duplicates = 0;  // at or below the position (e.g. already in the snapshot)
  std::uint64_t gaps = 0;        // sequence gaps and lost tails seen
  std::uint64_t snapshots = 0;   // loaded
  std::uint64_t restarts = 0;    // publisher incarnations changed
  std::uint64_t failed_snapshots = 0;
};

class Subscription {
 public:
  // A malformed endpoint is a configuration error: std::invalid_argument naming it.
  Subscription(Loop& loop, SubscriptionOptions options, Replica& replica);
  ~Subscription();
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  bool synced() const;                  // a snapshot is loaded and no gap is pending
  std::uint64_t position() const;       // the last sequence number applied
  const std::string& incarnation() const;
  const SubscriptionStats& stats() const;
  // Called on the loop each time the replica becomes synced (after every snapshot load).
  void on_synced(std::function<void()> callback);

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace actionpool::runtime
