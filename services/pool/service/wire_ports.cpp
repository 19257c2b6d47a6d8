#include "wire_ports.hpp"

#include <algorithm>

#include "actionpool/runtime/clock.hpp"

#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/proto/xml.hpp"

namespace actionpool::pool::detail {

namespace wire = proto::wire;
namespace wpool = proto::wire::pool;
using proto::ErrorCode;
using proto::make_error;

namespace {
// "tcp://host:0" is a placeholder the launcher has not resolved: nothing listens there.
bool connectable(const std::string& endpoint) {
  if (endpoint.empty()) return false;
  return !(endpoint.rfind("tcp://", 0) == 0 && endpoint.size() > 2 && endpoint.compare(endpoint.size() - 2, 2, ":0") == 0);
}
}  // namespace

std::string bind_address(const std::string& endpoint) {
  if (connectable(endpoint) || endpoint.empty()) return endpoint;
  return endpoint.substr(0, endpoint.size() - 1) + "*";
}

engine::RemoteNotice::Kind notice_kind(std::string_view name) {
  using K = engine::RemoteNotice::Kind;
  if (name == "started") return K::Started;
  if (name == "interrupted") return K::Interrupted;
  if (name == "failed") return K::Failed;
  if (name == "removed") return K::Removed;
  return K::Completed;
}
std::string_view notice_name(engine::RemoteNotice::Kind kind) {
  using K = engine::RemoteNotice::Kind;
  switch (kind) {
    case K::Started: return "started";
    case K::Interrupted: return "interrupted";
    case K::Completed: return "completed";
    case K::Failed: return "failed";
    case K::Removed: return "removed";
  }
  return "completed";
}

// ---- the other pools -------------------------------------------------------------------------

PoolDirectory::PoolDirectory(runtime::Loop& loop, const proto::RobotConfig& config, std::string me, double timeout,
                             int retries, const runtime::Log& log)
    : loop_(loop), config_(config), me_(std::move(me)), log_(log), timeout_(timeout), retries_(retries) {
  liveness_ = std::make_unique<runtime::Liveness>(loop);
  for (const auto& r : config_.resources) {
    if (r.name == me_ || !connectable(r.events)) continue;
    liveness_->watch(r.events, wpool::node_of(r.name));
  }
  liveness_->on_change([this](const runtime::PeerStatus& p) {
    log_.info("peer", {{"node", p.node}, {"alive", p.alive}, {"stopped", p.stopped}, {"restarts", p.restarts}});
    check();
  });
  // The liveness table alone misses a pool killed before its first heartbeat reached us (a
  // heartbeat sent while our subscriber was still connecting is lost): an answer counts too.
  timer_ = loop_.call_after(0.2 * loop_.clock().time_scale(), [this] { check(); });
}

PoolDirectory::~PoolDirectory() { loop_.cancel(timer_); }

void PoolDirectory::answered(const std::string& pool) { answered_[pool] = runtime::Clock::wall_now(); }

void PoolDirectory::check() {
  loop_.cancel(timer_);
  const double now = runtime::Clock::wall_now();
  for (const auto& r : config_.resources) {
    if (r.name == me_) continue;
    auto st = liveness_->peer(wpool::node_of(r.name));
    // A restarted pool has forgotten what it ran for us, as a dead one has.
    if (st && !st->incarnation.empty()) {
      std::string& known = incarnations_[r.name];
      const bool restarted = !known.empty() && known != st->incarnation;
      known = st->incarnation;
      if (restarted && on_down_) on_down_(r.name);
    }
    double last = st ? st->last_seen : 0;
    if (auto it = answered_.find(r.name); it != answered_.end()) last = std::max(last, it->second);
    const double interval = st && st->interval > 0 ? st->interval : 1.0;
    const bool stopped = st && st->stopped && !st->alive;
    const bool silent = last > 0 && now - last > 3 * interval && !(st && st->alive);
    const bool is_down = stopped || silent;
    const bool was_down = down_.count(r.name) > 0;
    if (is_down == was_down) continue;
    if (is_down) down_.insert(r.name);
    else down_.erase(r.name);
    if (is_down && on_down_) on_down_(r.name);
  }
  timer_ = loop_.call_after(0.2 * loop_.clock().time_scale(), [this] { check(); });
}

std::optional<std::string> PoolDirectory::canonical(const std::string& pool) const {
  if (const auto* r = config_.resource(pool)) return r->name;
  return std::nullopt;
}

runtime::Client* PoolDirectory::client(const std::string& pool) {
  if (auto it = clients_.find(pool); it != clients_.end()) return it->second.get();
  const auto* r = config_.resource(pool);
  if (!r || !connectable(r->endpoint)) return nullptr;
  runtime::ClientOptions co;
  co.name = wpool::node_of(me_);
  co.endpoint = r->endpoint;
  co.timeout = timeout_;
  co.retries = retries_;
  auto c = std::make_unique<runtime::Client>(loop_, co);
  return clients_.emplace(pool, std::move(c)).first->second.get();
}

bool PoolDirectory::down(const std::string& pool) const { return down_.count(pool) > 0; }

// ---- remote Actions --------------------------------------------------------------------------

WireRemotePort::WireRemotePort(PoolDirectory& pools, const runtime::Log& log) : pools_(pools), log_(log) {
  pools_.on_down([this](const std::string& p) { pool_down(p); });
}

void WireRemotePort::send(const engine::RemoteRequest& request, std::function<void(proto::Result<proto::Id>)> accepted) {
  auto fail_soon = [this, accepted](proto::Error e) {
    if (pool_) pool_->loop().post([accepted, e] { accepted(e); });
  };
  const std::string what = "remote Action '" + request.action.name + "'";
  const std::string source = "pool " + pools_.me();
  auto to = pools_.canonical(request.to_pool);
  if (!to) return fail_soon(make_error(ErrorCode::NotFound, what + ": the robot has no pool '" + request.to_pool + "'", source));
  if (pools_.down(*to)) return fail_soon(make_error(ErrorCode::Unavailable, what + ": pool '" + *to + "' is down", source));
  runtime::Client* c = pools_.client(*to);
  if (!c) return fail_soon(make_error(ErrorCode::Unavailable, what + ": pool '" + *to + "' has no endpoint in the robot config", source));
  wpool::RemoteAdd msg;
  msg.from_pool = pools_.me();
  msg.kind = request.kind;
  msg.origin_task = request.origin_task;
  msg.origin_action = request.origin_action;
  msg.action_xml = proto::save_action(request.action);
  msg.priority = request.priority;
  msg.params = request.parameters;
  const std::string pool_name = *to;
  const auto kind = request.kind;
  const proto::Id origin = request.origin_action;
  c->call<wpool::RemoteAdd>(msg, [this, accepted, pool_name, kind, origin, what, source](proto::Result<wire::ActionRef> r) {
    if (!r.ok()) {
      proto::Error e = r.error();
      if (e.code == ErrorCode::Timeout || e.code == ErrorCode::Unavailable)
        e.message = what + ": pool '" + pool_name + "' did not answer (" + e.message + ")";
      else
        e.message = what + ": pool '" + pool_name + "' refused it: " + e.message;
      e.source = source;
      log_.warn("remote_send_failed", {{"pool", pool_name}, {"message", e.message}});
      return accepted(e);
    }
    pools_.answered(pool_name);
    if (kind != proto::RemoteKind::Unmonitored) outstanding_[{pool_name, r.value().action}] = origin;
    accepted(r.value().action);
  });
}

void WireRemotePort::remove(const std::string& pool, proto::Id remote_action) {
  auto to = pools_.canonical(pool);
  if (!to) return;
  outstanding_.erase({*to, remote_action});
  if (pools_.down(*to)) return;
  if (auto* c = pools_.client(*to))
    c->call<wpool::RemoteRemove>({{remote_action}}, [this, name = *to](proto::Result<wire::Empty> r) {
      if (!r.ok()) log_.warn("remote_remove_failed", {{"pool", name}, {"message", r.error().message}});
    });
}

void WireRemotePort::notify(const engine::RemoteNotice& notice) {
  auto to = pools_.canonical(notice.to_pool);
  if (!to || pools_.down(*to)) return;
  runtime::Client* c = pools_.client(*to);
  if (!c) return;
  wpool::RemoteNotice msg;
  msg.kind = std::string(notice_name(notice.kind));
  msg.from_pool = pools_.me();
  msg.origin_action = notice.origin_action;
  msg.remote_action = notice.remote_action;
  if (notice.error) msg.error = wire::ErrorInfo::from(*notice.error);
  c->call<wpool::RemoteNotice>(msg, [this, name = *to](proto::Result<wire::Empty> r) {
    if (r.ok()) pools_.answered(name);
    if (!r.ok()) log_.warn("remote_notice_failed", {{"pool", name}, {"message", r.error().message}});
  });
}

void WireRemotePort::received(const engine::RemoteNotice& notice) {
  using K = engine::RemoteNotice::Kind;
  if (notice.kind == K::Completed || notice.kind == K::Failed || notice.kind == K::Removed)
    if (auto from = pools_.canonical(notice.from_pool)) outstanding_.erase({*from, notice.remote_action});
}

void WireRemotePort::pool_down(const std::string& pool) {
  log_.warn("pool_down", {{"pool", pool}});
  if (!pool_) return;
  // What it was running for us will never be reported: fail it here now.
  std::vector<engine::RemoteNotice> notices;
  for (auto it = outstanding_.begin(); it != outstanding_.end();) {
    if (it->first.first != pool) {
      ++it;
      continue;
    }
    engine::RemoteNotice n;
    n.kind = engine::RemoteNotice::Kind::Failed;
    n.from_pool = pool;
    n.to_pool = pools_.me();
    n.origin_action = it->second;
    n.remote_action = it->first.second;
    n.error = make_error(ErrorCode::Unavailable, "pool '" + pool + "' went down (no heartbeat)", "pool " + pools_.me());
    notices.push_back(n);
    it = outstanding_.erase(it);
  }
  for (const auto& n : notices) pool_->remote_notice(n);
}

// ---- Event Listeners ---------------------------------------------------------------------------

ListenerElPort::ListenerElPort(runtime::Loop& loop, std::string client_name, std::string endpoint, double timeout, int retries)
    : loop_(loop) {
  if (!connectable(endpoint)) return;
  runtime::ClientOptions co;
  co.name = std::move(client_name);
  co.endpoint = std::move(endpoint);
  co.timeout = timeout;
  co.retries = retries;
  client_ = std::make_unique<runtime::Client>(loop, co);
}

void ListenerElPort::apply(const engine::ElCommand& command, engine::ElDone done) {
  if (!client_) {
    loop_.post([done] {
      done(make_error(ErrorCode::Unavailable, "no listener in the robot config: cannot start or stop an EL", "pool"));
    });
    return;
  }
  const wire::listener::ElKey key{command.pool, command.task, command.el};
  auto finish = [done, key](proto::Result<wire::Empty> r) {
    if (r.ok()) return done({});
    proto::Error e = r.error();
    e.message = "listener (EL " + std::to_string(key.el) + " of task " + std::to_string(key.task) + "): " + e.message;
    done(e);
  };
  if (command.kind == engine::ElCommand::Kind::Stop) {
    client_->call<wire::listener::StopEl>({key}, finish);
    return;
  }
  if (!command.def) {
    loop_.post([done] { done(make_error(ErrorCode::InvalidArgument, "ELstart without a definition", "pool")); });
    return;
  }
  wire::listener::StartEl msg;
  msg.key = key;
  msg.action = command.action;
  msg.spec = wire::listener::ElSpec::from(*command.def);
  msg.filename = command.filename;
  client_->call<wire::listener::StartEl>(msg, finish);
}

}  // namespace actionpool::pool::detail
