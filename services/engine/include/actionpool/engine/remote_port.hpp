#pragma once
// Remote Actions between the Action pools of one robot (thesis §5.6.1, SPEC §1.4). The originating
// pool sends a RemoteRequest through this port; the executing pool reports back with RemoteNotice.
// The in-process implementation is PoolNetwork; the pool service implements it over ZeroMQ.
#include <functional>
#include <optional>
#include <string>

#include "actionpool/proto/model.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/value.hpp"

namespace actionpool::engine {

using proto::Id;

struct RemoteRequest {
  std::string from_pool;
  std::string to_pool;
  proto::RemoteKind kind = proto::RemoteKind::Monitored;
  Id origin_task = 0;
  Id origin_action = 0;
  proto::Action action;          // the definition to run there
  double priority = 0;
  proto::ValueMap parameters;    // merged Task/entry parameters
};

// From the executing pool to the origin (only for monitored and mutual Actions).
struct RemoteNotice {
  enum class Kind { Started, Interrupted, Completed, Failed, Removed } kind = Kind::Completed;
  std::string from_pool;   // executing pool
  std::string to_pool;     // origin pool
  Id origin_action = 0;
  Id remote_action = 0;
  std::optional<proto::Error> error;
};

class RemotePort {
 public:
  virtual ~RemotePort() = default;
  // accepted is called once on the sender's loop: the Action id in the remote pool, or an error
  // (unknown pool, pool down, rejected) — never a hang.
  virtual void send(const RemoteRequest& request, std::function<void(proto::Result<Id>)> accepted) = 0;
  // Remove a previously sent Action from its pool (monitored placeholder or mutual original gone).
  virtual void remove(const std::string& pool, Id remote_action) = 0;
  virtual void notify(const RemoteNotice& notice) = 0;
};

}  // namespace actionpool::engine
