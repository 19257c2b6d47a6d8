#pragma once
// How an Action pool starts and stops Event Listeners (thesis §5.3, SPEC §1.5). The pool issues one
// ElCommand per ADD / RM interaction of an Action's ELstart (after reservation, before the aPlan)
// and ELfinal (after the aPlan), with the ids filled in: empty ids get the Action's ids, task 0
// means an independent EL. The listener service implements this port; ELs answer back through
// ActionPool::apply_response.
#include <functional>
#include <optional>
#include <string>

#include "actionpool/proto/model.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::engine {

using proto::Id;

struct ElCommand {
  enum class Kind { Start, Stop } kind = Kind::Start;
  std::string pool;   // pool that issued it (where responses without a pool go)
  Id task = 0;        // 0 = independent EL
  Id action = 0;
  int el = 0;         // EL_ID within its Task
  std::optional<proto::ElDef> def;  // Start: the definition (inline ELheader or loaded file)
  std::string filename;             // as written in the interaction
};

// Called exactly once, on the pool's EventLoop, when the listener has applied the command.
using ElDone = std::function<void(proto::Status)>;

class ElPort {
 public:
  virtual ~ElPort() = default;
  virtual void apply(const ElCommand& command, ElDone done) = 0;
};

// Where a response comes from: the EL that triggered, with its Task and Action.
struct ElContext {
  Id task = 0;
  Id action = 0;
  int el = 0;
};

}  // namespace actionpool::engine
