#include "actionpool/runtime/subscription.hpp"

#include <deque>
#include <stdexcept>

#include "actionpool/proto/wire/common.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/log.hpp"
#include "sockets.hpp"

namespace actionpool::runtime {

namespace wire = proto::wire;

struct Subscription::Impl : std::enable_shared_from_this<Subscription::Impl> {
  enum class Phase { Waiting, Requested, Live };

  Loop& loop;
  SubscriptionOptions options;
  Replica& replica;
  Log log;
  std::string prefix;
  zmq::socket_t sub;
  Loop::WatchId watch = 0;
  std::unique_ptr<Client> snapshots;
  Phase phase = Phase::Waiting;
  std::uint64_t seq = 0;
  std::string incarnation;
  bool synced = false;
  std::deque<ReceivedEvent> buffer;
  SubscriptionStats stats;
  std::function<void()> synced_callback;
  hal::EventLoop::TimerId retry_timer = 0;

  Impl(Loop& l, SubscriptionOptions o, Replica& r)
      : loop(l), options(std::move(o)), replica(r), log(options.name), prefix(options.stream + "."),
        sub(make_socket(SocketRole::Subscriber, options.sockets)) {}

  bool replicated() const { return !options.snapshot_type.empty(); }

  void start() {
    sub.set(zmq::sockopt::subscribe, prefix);
    sub.set(zmq::sockopt::subscribe, "hb.");
    try {
      sub.connect(options.events);
    } catch (const zmq::error_t& e) {
      close_socket(sub);
      throw std::invalid_argument("cannot subscribe to '" + options.events + "': " + e.what());
    }
    watch = detail::LoopAccess::watch_socket(loop, sub, [weak = weak_from_this()] {
      if (auto self = weak.lock()) self->on_readable();
    });
    if (replicated()) {
      ClientOptions co;
      co.name = options.name;
      co.endpoint = options.requests;
      co.timeout = options.snapshot_timeout;
      co.retries = options.snapshot_retries;
      co.sockets = options.sockets;
      snapshots = std::make_unique<Client>(loop, co);
      request_snapshot();  // subscribed first, so nothing after the snapshot is missed unseen
    }
  }

  void stop() {
    loop.cancel(retry_timer);
    if (watch) loop.unwatch(watch);
    close_socket(sub);
    snapshots.reset();
  }

  void on_readable() {
    std::vector<zmq::message_t> parts;
    for (int i = 0; i < 1024 && receive(sub, parts, log); ++i) {
      if (parts.size() < 2) continue;
      ReceivedEvent ev;
      ev.topic = parts[0].to_string();
      const std::string_view text(static_cast<const char*>(parts[1].data()), parts[1].size());
      auto parsed = wire::parse_event(text, total_size(parts, 1));
      if (!parsed.ok()) {
        log.warn("event.malformed", {{"topic", ev.topic}, {"message", parsed.error().message}});
        continue;
      }
      ev.event = std::move(parsed.value());
      if (ev.topic.rfind("hb.", 0) == 0) {
        on_heartbeat(ev.event);
        continue;
      }
      if (ev.event.stream != options.stream) continue;
      for (std::size_t k = 2; k < parts.size(); ++k) ev.frames.push_back(to_frame(parts[k]));
      ++stats.received;
      on_event(std::move(ev));
    }
  }

  void on_event(ReceivedEvent ev) {
    if (!replicated()) return apply_latest(ev);
    if (phase != Phase::Live) {
      if (buffer.size() >= options.max_buffered) buffer.pop_front();  // the gap shows after the snapshot
      buffer.push_back(std::move(ev));
      return;
    }
    on_live(std::move(ev));
  }

  // Latest-value streams: apply everything newer, count what was lost.
  void apply_latest(const ReceivedEvent& ev) {
    if (ev.event.incarnation != incarnation) {
      if (!incarnation.empty()) ++stats.restarts;
      incarnation = ev.event.incarnation;
      seq = 0;
    }
    if (ev.event.seq <= seq) {
      ++stats.duplicates;
      return;
    }
    if (seq != 0 && ev.event.seq > seq + 1) ++stats.gaps;
    seq = ev.event.seq;
    ++stats.applied;
    synced = true;
    replica.apply(ev);
  }

  void on_live(ReceivedEvent ev) {
    if (ev.event.incarnation != incarnation) {
      ++stats.restarts;
      log.info("subscription.publisher_restarted", {{"stream", options.stream}, {"incarnation", ev.event.incarnation}});
      return resync(std::move(ev));
    }
    if (ev.event.seq <= seq) {
      ++stats.duplicates;
      return;
    }
    if (ev.event.seq == seq + 1) {
      seq = ev.event.seq;
      ++stats.applied;
      replica.apply(ev);
      return;
    }
    ++stats.gaps;
    log.info("subscription.gap", {{"stream", options.stream}, {"after", seq}, {"got", ev.event.seq}});
    resync(std::move(ev));
  }

  void on_heartbeat(const wire::Event& ev) {
    if (!replicated() || phase != Phase::Live) return;
    auto hb = wire::decode<wire::Heartbeat>(ev.body, "/body");
    if (!hb.ok()) return;
    if (hb->incarnation != incarnation) {
      ++stats.restarts;
      return resync();
    }
    auto it = hb->streams.find(options.stream);
    if (it != hb->streams.end() && it->second > seq) {  // events were published that never arrived
      ++stats.gaps;
      log.info("subscription.lost_tail", {{"stream", options.stream}, {"at", seq}, {"published", it->second}});
      resync();
    }
  }

  void resync(std::optional<ReceivedEvent> keep = std::nullopt) {
    synced = false;
    buffer.clear();
    if (keep) buffer.push_back(std::move(*keep));
    request_snapshot();
  }

  void request_snapshot() {
    phase = Phase::Requested;
    snapshots->call_raw(options.snapshot_type, wire::Json::object(), [weak = weak_from_this()](proto::Result<RawReply> r) {
      if (auto self = weak.lock()) self->on_snapshot(std::move(r));
    });
  }

  void snapshot_failed(const std::string& why) {
    ++stats.failed_snapshots;
    log.warn("subscription.snapshot_failed", {{"stream", options.stream}, {"message", why}});
    phase = Phase::Waiting;
    retry_timer = loop.call_after(options.retry_delay * loop.clock().time_scale(), [weak = weak_from_this()] {
      if (auto self = weak.lock(); self && self->phase == Phase::Waiting) self->request_snapshot();
    });
  }

  void on_snapshot(proto::Result<RawReply> reply) {
    if (!reply.ok()) return snapshot_failed(reply.error().message);
    const wire::Json& body = reply->body;
    if (!body.is_object() || !body.contains("position")) return snapshot_failed("the snapshot names no stream position");
    auto pos = wire::decode<wire::StreamPosition>(body["position"], "/body/position");
    if (!pos.ok()) return snapshot_failed(pos.error().message);
    if (pos->stream != options.stream)
      return snapshot_failed("the snapshot is of stream '" + pos->stream + "', not '" + options.stream + "'");
    if (auto st = replica.load(body); !st.ok()) return snapshot_failed(st.error().message);
    ++stats.snapshots;
    seq = pos->seq;
    incarnation = pos->incarnation;
    phase = Phase::Live;
    std::deque<ReceivedEvent> held = std::move(buffer);
    buffer.clear();
    while (!held.empty() && phase == Phase::Live) {
      ReceivedEvent ev = std::move(held.front());
      held.pop_front();
      if (ev.event.incarnation != incarnation) continue;  // from before the snapshot's publisher
      on_live(std::move(ev));
    }
    for (auto& ev : held) buffer.push_back(std::move(ev));  // a new snapshot is on its way
    if (phase == Phase::Live) {
      synced = true;
      log.debug("subscription.synced", {{"stream", options.stream}, {"seq", seq}});
      if (synced_callback) synced_callback();
    }
  }
};

Subscription::Subscription(Loop& loop, SubscriptionOptions options, Replica& replica)
    : impl_(std::make_shared<Impl>(loop, std::move(options), replica)) {
  impl_->start();
}

Subscription::~Subscription() { impl_->stop(); }

bool Subscription::synced() const { return impl_->synced; }
std::uint64_t Subscription::position() const { return impl_->seq; }
const std::string& Subscription::incarnation() const { return impl_->incarnation; }
const SubscriptionStats& Subscription::stats() const { return impl_->stats; }
void Subscription::on_synced(std::function<void()> callback) { impl_->synced_callback = std::move(callback); }

}  // namespace actionpool::runtime
