#pragma once
// The world-model service (node "worldmodel", SPEC §1.9, §4): every wm.* request of
// proto/wire/worldmodel.hpp served on the world-model library, and the change events
// wm.object.created / updated / deleted published on stream "wm.object" with the library's own
// gap-free change sequence as their seq (so `wm.state`'s position and the stream agree and a
// Subscription can follow it). Changes are published in sequence order whoever wrote them: after
// each write this service makes (before its reply, so an acknowledged write's event is already
// out), and when the database's change feed (LISTEN/NOTIFY, its own connection and thread)
// reports a write by anyone else. An event carries the object as stored when it is published
// (its version at least the change's). Loop thread only, except the feed's thread.
#include <memory>
#include <string>

#include "actionpool/proto/result.hpp"
#include "actionpool/runtime/node.hpp"

namespace actionpool::worldmodel {

struct ServiceOptions {
  std::string database_url;
  bool change_feed = true;    // follow writes by other processes (LISTEN/NOTIFY)
  bool migrate = true;
};

class WorldModelService {
 public:
  // Opens the database (and the change feed), registers the handlers on `node` and continues the
  // stream "wm.object" from the library's last change. `node` must outlive the service.
  static proto::Result<std::unique_ptr<WorldModelService>> create(runtime::Node& node, ServiceOptions options);
  ~WorldModelService();
  WorldModelService(const WorldModelService&) = delete;
  WorldModelService& operator=(const WorldModelService&) = delete;

  // Publishes every change not yet published (the feed and each write call it).
  void publish_changes();
  std::uint64_t published() const;  // the last change sequence published

 private:
  struct Impl;
  explicit WorldModelService(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;  // shared with the feed's wake-ups queued on the loop
};

}  // namespace actionpool::worldmodel
