#pragma once
// Two flow uTasks that reach other pools from an aPlan (SPEC §6), run in the pool process:
//   AddRemoteAction  pool (String), filename (String: an Action file of the library)[, priority
//                    (Double)] -> actionID, taskID (Integer): adds the Action to that pool as a
//                    single Action (its own placeholder Task there) and returns at once.
//   WaitRemote       pool (String), taskID (Integer)[, pollInterval (Double, robot s, 0.5)] ->
//                    status (String): waits until that Task has ended; completed is success,
//                    failed or removed fail this uTask with the reason, a pool that does not
//                    answer fails it with `timeout` / `unavailable` — never a hang.
// Unlike a remote entry in a Task (the engine's monitored / mutual Actions), the aPlan decides
// here when to send and whether to wait.
#include "actionpool/hal/utask.hpp"

namespace actionpool::pool::detail {

class PoolDirectory;
void register_remote_pool_utasks(hal::UTaskRegistry& registry, PoolDirectory& pools);

}  // namespace actionpool::pool::detail
