#include "actionpool/runtime/liveness.hpp"

#include <map>
#include <stdexcept>

#include "actionpool/proto/wire/common.hpp"
#include "actionpool/proto/wire/envelope.hpp"
#include "actionpool/runtime/log.hpp"
#include "sockets.hpp"

namespace actionpool::runtime {

namespace wire = proto::wire;

struct Liveness::Impl : std::enable_shared_from_this<Liveness::Impl> {
  Loop& loop;
  LivenessOptions options;
  Log log{"liveness"};
  zmq::socket_t sub;
  Loop::WatchId watch = 0;
  hal::EventLoop::TimerId timer = 0;
  std::map<std::string, PeerStatus, std::less<>> peers;
  std::map<std::string, std::string> endpoint_of_expected;
  std::function<void(const PeerStatus&)> callback;

  Impl(Loop& l, LivenessOptions o) : loop(l), options(o), sub(make_socket(SocketRole::Subscriber, options.sockets)) {
    sub.set(zmq::sockopt::subscribe, "hb.");
  }

  void start() {
    watch = detail::LoopAccess::watch_socket(loop, sub, [weak = weak_from_this()] {
      if (auto self = weak.lock()) self->on_readable();
    });
    schedule();
  }

  void changed(const PeerStatus& p) {
    if (callback) callback(p);
  }

  void schedule() {
    timer = loop.call_after(options.check_interval * loop.clock().time_scale(), [weak = weak_from_this()] {
      if (auto self = weak.lock()) {
        self->check();
        self->schedule();
      }
    });
  }

  void check() {
    const double now = Clock::wall_now();
    for (auto& [name, p] : peers) {
      if (!p.alive) continue;
      if (now - p.last_seen > options.dead_after * p.interval) {
        p.alive = false;
        changed(p);
      }
    }
  }

  void on_readable() {
    std::vector<zmq::message_t> parts;
    for (int i = 0; i < 256 && receive(sub, parts, log); ++i) {
      if (parts.size() < 2) continue;
      const std::string_view text(static_cast<const char*>(parts[1].data()), parts[1].size());
      auto ev = wire::parse_event(text, text.size());
      if (!ev.ok() || ev->type != wire::Heartbeat::kType) continue;
      auto hb = wire::decode<wire::Heartbeat>(ev->body, "/body");
      if (!hb.ok()) continue;
      heard(*hb);
    }
  }

  void heard(const wire::Heartbeat& hb) {
    PeerStatus& p = peers[hb.node];
    const bool was_alive = p.alive;
    const bool restarted = !p.incarnation.empty() && p.incarnation != hb.incarnation;
    if (p.node.empty()) p.node = hb.node;
    if (restarted) ++p.restarts;
    if (auto it = endpoint_of_expected.find(hb.node); it != endpoint_of_expected.end()) p.endpoint = it->second;
    p.incarnation = hb.incarnation;
    p.pid = hb.pid;
    p.interval = hb.interval;
    p.last_seen = Clock::wall_now();
    ++p.beats;
    p.stopped = hb.stopping;
    p.alive = !hb.stopping;
    if (was_alive != p.alive || restarted || hb.stopping) changed(p);
  }
};

Liveness::Liveness(Loop& loop, LivenessOptions options) : impl_(std::make_shared<Impl>(loop, options)) { impl_->start(); }

Liveness::~Liveness() {
  impl_->loop.cancel(impl_->timer);
  if (impl_->watch) impl_->loop.unwatch(impl_->watch);
  close_socket(impl_->sub);
}

void Liveness::watch(const std::string& events_endpoint, const std::string& node) {
  try {
    impl_->sub.connect(events_endpoint);
  } catch (const zmq::error_t& e) {
    throw std::invalid_argument("cannot watch '" + events_endpoint + "': " + e.what());
  }
  if (!node.empty()) {
    impl_->endpoint_of_expected[node] = events_endpoint;
    PeerStatus& p = impl_->peers[node];
    p.node = node;
    p.endpoint = events_endpoint;
  }
}

std::vector<PeerStatus> Liveness::peers() const {
  std::vector<PeerStatus> out;
  for (const auto& [name, p] : impl_->peers) out.push_back(p);
  return out;
}

std::optional<PeerStatus> Liveness::peer(std::string_view node) const {
  auto it = impl_->peers.find(node);
  if (it == impl_->peers.end()) return std::nullopt;
  return it->second;
}

void Liveness::on_change(std::function<void(const PeerStatus&)> callback) { impl_->callback = std::move(callback); }

}  // namespace actionpool::runtime
