#include "actionpool/engine/pool_network.hpp"

namespace actionpool::engine {

void PoolNetwork::attach(ActionPool& pool) { pools_[pool.name()] = &pool; }
void PoolNetwork::detach(const std::string& pool) { pools_.erase(pool); }
void PoolNetwork::set_down(const std::string& pool, bool down) {
  if (!down) {
    down_.erase(pool);
    return;
  }
  down_.insert(pool);
  // What it was doing for other pools will never be reported: fail it there now.
  for (auto it = outstanding_.begin(); it != outstanding_.end();) {
    if (it->first.first != pool) {
      ++it;
      continue;
    }
    RemoteNotice n;
    n.kind = RemoteNotice::Kind::Failed;
    n.from_pool = pool;
    n.to_pool = it->second.pool;
    n.origin_action = it->second.action;
    n.remote_action = it->first.second;
    n.error = proto::make_error(proto::ErrorCode::Unavailable, "pool '" + pool + "' went down", "pool " + pool);
    it = outstanding_.erase(it);
    notify(n);
  }
}
bool PoolNetwork::is_up(const std::string& pool) const { return pools_.count(pool) && !down_.count(pool); }
ActionPool* PoolNetwork::pool(const std::string& name) const {
  auto it = pools_.find(name);
  return it == pools_.end() ? nullptr : it->second;
}

void PoolNetwork::pause_robot() {
  for (auto& [name, p] : pools_)
    if (!down_.count(name)) p->pause();
}
void PoolNetwork::resume_robot() {
  for (auto& [name, p] : pools_)
    if (!down_.count(name)) p->resume();
}

void PoolNetwork::send(const RemoteRequest& request, std::function<void(proto::Result<Id>)> accepted) {
  ActionPool* from = pool(request.from_pool);
  ActionPool* to = pool(request.to_pool);
  if (!from) return;  // the sender is not attached: nobody to answer
  if (!to || !is_up(request.to_pool)) {
    const std::string why = to ? "is down" : "does not exist";
    const proto::ErrorCode code = to ? proto::ErrorCode::Unavailable : proto::ErrorCode::NotFound;
    from->loop().post([accepted, why, code, request] {
      accepted(proto::make_error(code, "remote Action '" + request.action.name + "': pool '" + request.to_pool + "' " + why,
                                 "pool " + request.from_pool));
    });
    return;
  }
  to->loop().post([this, request, accepted] {
    ActionPool* target = pool(request.to_pool);
    ActionPool* origin = pool(request.from_pool);
    proto::Result<Id> r = target && is_up(request.to_pool)
                              ? target->accept_remote(request)
                              : proto::Result<Id>(proto::make_error(proto::ErrorCode::Unavailable,
                                                                    "pool '" + request.to_pool + "' is down",
                                                                    "pool " + request.from_pool));
    if (r.ok() && request.kind != proto::RemoteKind::Unmonitored)
      outstanding_[{request.to_pool, r.value()}] = Origin{request.from_pool, request.origin_action};
    if (origin) origin->loop().post([accepted, r] { accepted(r); });
  });
}

void PoolNetwork::remove(const std::string& name, Id remote_action) {
  outstanding_.erase({name, remote_action});
  ActionPool* p = pool(name);
  if (!p || !is_up(name)) return;
  p->loop().post([this, name, remote_action] {
    if (ActionPool* q = pool(name); q && is_up(name)) q->remote_remove(remote_action);
  });
}

void PoolNetwork::notify(const RemoteNotice& notice) {
  if (notice.kind == RemoteNotice::Kind::Completed || notice.kind == RemoteNotice::Kind::Failed ||
      notice.kind == RemoteNotice::Kind::Removed)
    outstanding_.erase({notice.from_pool, notice.remote_action});
  ActionPool* p = pool(notice.to_pool);
  if (!p || !is_up(notice.to_pool)) return;
  p->loop().post([this, notice] {
    if (ActionPool* q = pool(notice.to_pool); q && is_up(notice.to_pool)) q->remote_notice(notice);
  });
}

}  // namespace actionpool::engine
