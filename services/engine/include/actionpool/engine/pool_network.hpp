#pragma once
// The Action pools of one robot connected in one process (tests and the embedded demo): a
// RemotePort that delivers requests and notices on the receiving pool's loop, and the robot-wide
// pause (all pools). A pool marked down answers every send with an error, as a timed-out ZeroMQ
// peer would — the sending Action fails, nothing hangs; monitored and mutual Actions it had
// accepted are reported failed to their origins when it goes down.
#include <map>
#include <set>
#include <string>
#include <utility>

#include "actionpool/engine/action_pool.hpp"
#include "actionpool/engine/remote_port.hpp"

namespace actionpool::engine {

class PoolNetwork final : public RemotePort {
 public:
  void attach(ActionPool& pool);
  void detach(const std::string& pool);
  void set_down(const std::string& pool, bool down);
  bool is_up(const std::string& pool) const;
  ActionPool* pool(const std::string& name) const;

  void pause_robot();   // pause every pool (SPEC §1.6)
  void resume_robot();

  void send(const RemoteRequest& request, std::function<void(proto::Result<Id>)> accepted) override;
  void remove(const std::string& pool, Id remote_action) override;
  void notify(const RemoteNotice& notice) override;

 private:
  struct Origin {
    std::string pool;
    Id action = 0;
  };
  std::map<std::string, ActionPool*> pools_;
  std::set<std::string> down_;
  // Accepted monitored/mutual Actions still outstanding: (executing pool, its Action id) → origin.
  std::map<std::pair<std::string, Id>, Origin> outstanding_;
};

}  // namespace actionpool::engine
