#include "actionpool/listener/listener_service.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "actionpool/listener/el_kind.hpp"
#include "actionpool/proto/wire/perception.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/proto/xml.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/service_args.hpp"
#include "actionpool/runtime/subscription.hpp"

namespace actionpool::listener {

namespace lw = proto::wire::listener;
namespace wmw = proto::wire::wm;
namespace pw = proto::wire::pool;
namespace perw = proto::wire::perception;
using proto::wire::Empty;
using proto::wire::ErrorInfo;

namespace {

constexpr std::string_view kSource = "listener";

proto::Error error(proto::ErrorCode code, std::string message) {
  return proto::make_error(code, std::move(message), std::string(kSource));
}

std::string key_text(const lw::ElKey& k) {
  return k.pool + "/" + std::to_string(k.task) + "/" + std::to_string(k.el);
}

bool beyond(const lw::ElSpec& spec, double value) {
  return spec.type == proto::TriggerType::Above ? value >= spec.threshold : value <= spec.threshold;
}

}  // namespace

struct El {
  lw::ElKey key;
  proto::Id action = 0;
  lw::ElSpec spec;
  std::string filename;
  std::unique_ptr<ElKind> kind;
  std::optional<double> value;
  bool armed = true;
  std::uint64_t evaluations = 0, triggers = 0;
  std::optional<ErrorInfo> error;
  std::vector<std::string> demands;
  double started = 0;
  double last_eval = -std::numeric_limits<double>::infinity();
  std::optional<hal::EventLoop::TimerId> deferred, periodic, due;

  std::string who() const { return "EL " + key_text(key); }
  lw::ElInfo info() const {
    return lw::ElInfo{key, action, spec, value, armed, evaluations, triggers, error, demands};
  }
};

struct ListenerService::Impl : runtime::Replica {
  runtime::Node& node;
  runtime::Loop& loop;
  ListenerOptions options;
  std::shared_ptr<bool> alive = std::make_shared<bool>(true);
  std::mt19937_64 random;
  World world;
  std::map<lw::ElKey, El> els;
  std::map<std::string, std::unique_ptr<runtime::Client>> pools;  // by Resource name
  std::unique_ptr<runtime::Client> perception;
  std::unique_ptr<runtime::Subscription> world_feed;

  Impl(runtime::Node& n, ListenerOptions o)
      : node(n), loop(n.loop()), options(std::move(o)), random(options.seed ? options.seed : std::random_device{}()) {}

  ~Impl() override {
    *alive = false;
    for (auto& [k, el] : els) cancel_timers(el);
    world_feed.reset();
    perception.reset();
    pools.clear();
  }

  runtime::ClientOptions client_options(std::string endpoint) const {
    runtime::ClientOptions c;
    c.name = "listener";
    c.endpoint = std::move(endpoint);
    c.timeout = options.call_timeout;
    c.retries = options.call_retries;
    return c;
  }

  // ---- the world-model replica (Clone pattern) ---------------------------------------------
  proto::Status load(const proto::wire::Json& snapshot) override {
    auto state = proto::wire::decode<wmw::WorldState>(snapshot, "/body");
    if (!state.ok()) return state.error();
    world.clear();
    for (auto& o : state.value().objects) world[o.id] = std::move(o);
    world_changed();
    return {};
  }

  void apply(const runtime::ReceivedEvent& event) override {
    auto change = proto::wire::decode<wmw::ObjectChange>(event.event.body, "/body");
    if (!change.ok()) {
      node.log().warn("bad_world_event", {{"type", event.event.type}, {"message", change.error().message}});
      return;
    }
    if (event.event.type == wmw::Deleted::kType) world.erase(change->id);
    else if (change->object) world[change->id] = std::move(*change->object);
    world_changed();
  }

  void world_changed() {
    for (auto& [k, el] : els)
      if (el.kind->world_driven()) request_evaluation(el.key);
  }

  // ---- evaluation --------------------------------------------------------------------------
  void request_evaluation(const lw::ElKey& key) {
    auto it = els.find(key);
    if (it == els.end()) return;
    El& el = it->second;
    if (el.deferred) return;  // already due at the end of the rate's gap
    const double now = loop.now();
    if (el.spec.rate_hz) {
      const double next = el.last_eval + 1.0 / *el.spec.rate_hz;
      if (now < next) {
        el.deferred = loop.call_at(next, [this, key] {
          if (auto e = els.find(key); e != els.end()) {
            e->second.deferred.reset();
            evaluate(e->second);
          }
        });
        return;
      }
    }
    evaluate(el);
  }

  void evaluate(El& el) {
    const double now = loop.now();
    ElContext ctx{world, now, el.started, el.spec, random};
    auto r = el.kind->evaluate(ctx);
    ++el.evaluations;
    el.last_eval = now;
    if (!r.ok()) {
      report_error(el, r.error());
      return;
    }
    el.error.reset();
    const double v = r.value();
    el.value = v;
    const lw::ElKey key = el.key;
    node.publish(lw::kStream, lw::ElValue{key, now, v, el.spec.threshold});
    const bool over = beyond(el.spec, v);
    if (el.armed && over) {
      el.armed = false;
      ++el.triggers;
      trigger(el, now, v);
    } else if (!el.armed && !over) {
      el.armed = true;
    }
    schedule_due(key);
  }

  void report_error(El& el, const proto::Error& e) {
    if (el.error && el.error->message == e.message) return;  // once per new message
    el.error = ErrorInfo::from(e);
    node.log().warn("el_error", {{"el", key_text(el.key)}, {"message", e.message}});
    node.publish(lw::kStream, lw::Failed{{el.info(), e.message}});
    if (el.key.task == 0) return;
    if (runtime::Client* pool = pool_client(el.key.pool)) {
      pw::ElError msg{pw::ElSource{el.key.task, el.action, el.key.el}, *el.error};
      pool->call<pw::ElError>(msg, [this, alive = alive, key = el.key](proto::Result<Empty> r) {
        if (*alive && !r.ok())
          node.log().warn("el_error_undelivered", {{"el", key_text(key)}, {"message", r.error().message}});
      });
    }
  }

  void trigger(El& el, double now, double value) {
    node.log().info("el_triggered", {{"el", key_text(el.key)}, {"value", value}, {"threshold", el.spec.threshold}});
    node.publish(lw::kStream, lw::Triggered{el.key, now, value, el.spec.threshold, el.spec.responses});
    for (const auto& response : el.spec.responses) {
      const std::string& target = response.pool.empty() ? el.key.pool : response.pool;
      runtime::Client* pool = pool_client(target);
      if (!pool) {
        report_error(el, error(proto::ErrorCode::NotFound, "response " + response.command + ": no pool '" + target +
                                                               "' in the robot config"));
        continue;
      }
      pw::ApplyResponse msg{response, pw::ElSource{el.key.task, el.action, el.key.el}};
      pool->call<pw::ApplyResponse>(msg, [this, alive = alive, key = el.key, command = response.command,
                                          target](proto::Result<Empty> r) {
        if (!*alive || r.ok()) return;
        node.log().warn("response_failed", {{"el", key_text(key)}, {"command", command}, {"pool", target},
                                            {"message", r.error().message}});
        if (auto it = els.find(key); it != els.end()) {
          proto::Error e = r.error();
          e.message = "response " + command + " to pool " + target + ": " + e.message;
          it->second.error = ErrorInfo::from(e);
          node.publish(lw::kStream, lw::Failed{{it->second.info(), e.message}});
        }
      });
    }
  }

  // Time-driven kinds: the next evaluation on their own.
  void schedule_due(const lw::ElKey& key) {
    auto it = els.find(key);
    if (it == els.end()) return;
    El& el = it->second;
    ElContext ctx{world, loop.now(), el.started, el.spec, random};
    if (auto at = el.kind->next_due(ctx); at && !el.due) {
      el.due = loop.call_at(*at, [this, key] {
        if (auto e = els.find(key); e != els.end()) {
          e->second.due.reset();
          evaluate(e->second);
        }
      });
    }
  }

  void schedule_periodic(const lw::ElKey& key) {
    auto it = els.find(key);
    if (it == els.end()) return;
    El& el = it->second;
    std::optional<double> period;
    if (!el.kind->world_driven()) period = el.spec.rate_hz ? 1.0 / *el.spec.rate_hz : el.kind->default_period();
    if (!period) return;
    el.periodic = loop.call_after(*period, [this, key] {
      if (auto e = els.find(key); e != els.end()) {
        e->second.periodic.reset();
        evaluate(e->second);
        schedule_periodic(key);
      }
    });
  }

  void cancel_timers(El& el) {
    for (auto* t : {&el.deferred, &el.periodic, &el.due})
      if (*t) {
        loop.cancel(**t);
        t->reset();
      }
  }

  // ---- peers -------------------------------------------------------------------------------
  runtime::Client* pool_client(std::string_view name) {
    std::string n(name);
    if (n.rfind("pool.", 0) == 0) n = n.substr(5);
    const proto::ResourceConfig* r = options.robot.resource(n);
    if (!r || r->endpoint.empty()) return nullptr;
    auto& c = pools[r->name];
    if (!c) c = std::make_unique<runtime::Client>(loop, client_options(r->endpoint));
    return c.get();
  }

  void demand_agents(const lw::ElKey& key) {
    auto it = els.find(key);
    if (it == els.end() || !perception) return;
    const std::string who = it->second.who();
    for (const auto& agent : it->second.kind->demands()) {
      perception->call<perw::Demand>(perw::Demand{agent, who}, [this, alive = alive, key, agent](proto::Result<Empty> r) {
        if (!*alive) return;
        if (!r.ok()) {
          node.log().warn("demand_failed", {{"el", key_text(key)}, {"agent", agent}, {"message", r.error().message}});
          return;
        }
        if (auto e = els.find(key); e != els.end()) e->second.demands.push_back(agent);
      });
    }
  }

  void release_agents(const El& el) {
    if (!perception || el.kind->demands().empty()) return;
    perception->call<perw::ReleaseAll>(perw::ReleaseAll{el.who()}, [this, alive = alive, who = el.who()](
                                                                       proto::Result<perw::ReleaseAll::Reply> r) {
      if (*alive && !r.ok()) node.log().warn("release_failed", {{"who", who}, {"message", r.error().message}});
    });
  }

  // ---- starting and stopping ---------------------------------------------------------------
  proto::Status start(const lw::ElKey& key, proto::Id action, lw::ElSpec spec, std::string filename, std::string reason) {
    if (!options.robot.resource(key.pool.rfind("pool.", 0) == 0 ? key.pool.substr(5) : key.pool))
      return error(proto::ErrorCode::NotFound, "no pool '" + key.pool + "' in the robot config");
    auto kind = make_el_kind(spec.kind);
    if (!kind.ok()) return kind.error();
    if (els.count(key)) (void)stop(key, "restarted");  // it is there: cannot fail
    El& el = els[key];
    el.key = key;
    el.action = action;
    el.spec = std::move(spec);
    el.filename = std::move(filename);
    el.kind = std::move(kind.value());
    el.started = loop.now();
    node.log().info("el_started", {{"el", key_text(key)}, {"kind", el.spec.kind}, {"reason", reason}});
    node.publish(lw::kStream, lw::Started{{el.info(), std::move(reason)}});
    demand_agents(key);
    schedule_periodic(key);
    // A first evaluation right away (world-driven kinds see the world as it is now); after the
    // reply, so a response cannot reach the pool before its ELstart is acknowledged.
    loop.post([this, key] {
      if (auto e = els.find(key); e != els.end()) {
        if (e->second.kind->world_driven() && world_synced()) request_evaluation(key);
        schedule_due(key);
      }
    });
    return {};
  }

  proto::Status stop(const lw::ElKey& key, std::string reason) {
    auto it = els.find(key);
    if (it == els.end()) return error(proto::ErrorCode::NotFound, "no EL " + key_text(key));
    El& el = it->second;
    cancel_timers(el);
    release_agents(el);
    node.log().info("el_stopped", {{"el", key_text(key)}, {"reason", reason}});
    lw::ElInfo info = el.info();
    els.erase(it);
    node.publish(lw::kStream, lw::Stopped{{std::move(info), std::move(reason)}});
    return {};
  }

  bool world_synced() const { return !world_feed || world_feed->synced(); }

  proto::Result<lw::ElSpec> load_file(const std::string& filename) {
    if (auto why = proto::Library::refusal(filename)) return error(proto::ErrorCode::InvalidArgument, *why);
    auto path = options.robot.library.find(options.robot.library.el_dirs, filename);
    if (!path) return error(proto::ErrorCode::NotFound, "no EL file '" + filename + "' in the library");
    auto loaded = proto::load_el(*path);
    if (!loaded) return error(proto::ErrorCode::InvalidArgument, loaded.diagnostics.str());
    return lw::ElSpec::from(*loaded.value);
  }

  void register_handlers() {
    node.handle<lw::StartEl>([this](const lw::StartEl& q, runtime::RequestContext&) -> proto::Result<Empty> {
      auto s = start(q.key, q.action, q.spec, q.filename, "ELstart of Action " + std::to_string(q.action));
      if (!s.ok()) return s.error();
      return Empty{};
    });
    node.handle<lw::StopEl>([this](const lw::StopEl& q, runtime::RequestContext&) -> proto::Result<Empty> {
      auto s = stop(q.key, "stopped by pool " + q.key.pool);
      if (!s.ok()) return s.error();
      return Empty{};
    });
    node.handle<lw::AddEl>([this](const lw::AddEl& q, runtime::RequestContext& ctx) -> proto::Result<lw::ElKey> {
      lw::ElSpec spec;
      if (q.spec) {
        spec = *q.spec;
      } else {
        auto loaded = load_file(*q.filename);
        if (!loaded.ok()) return loaded.error();
        spec = std::move(loaded.value());
      }
      lw::ElKey key{q.pool, q.task, 0};
      if (q.el) {
        key.el = *q.el;
        if (els.count(key)) return error(proto::ErrorCode::Conflict, "EL " + key_text(key) + " is running");
      } else {
        key.el = 1;
        while (els.count(key)) ++key.el;
      }
      auto s = start(key, 0, std::move(spec), q.filename.value_or(""), "added by " + (ctx.from.empty() ? "a user" : ctx.from));
      if (!s.ok()) return s.error();
      return key;
    });
    node.handle<lw::RemoveEl>([this](const lw::RemoveEl& q, runtime::RequestContext& ctx) -> proto::Result<Empty> {
      auto s = stop(q.key, "removed by " + (ctx.from.empty() ? "a user" : ctx.from));
      if (!s.ok()) return s.error();
      return Empty{};
    });
    node.handle<lw::SetThreshold>([this](const lw::SetThreshold& q, runtime::RequestContext&) -> proto::Result<Empty> {
      auto it = els.find(q.key);
      if (it == els.end()) return error(proto::ErrorCode::NotFound, "no EL " + key_text(q.key));
      El& el = it->second;
      el.spec.threshold = q.threshold;
      el.armed = !el.value || !beyond(el.spec, *el.value);
      if (el.due) {
        loop.cancel(*el.due);
        el.due.reset();
      }
      schedule_due(q.key);
      return Empty{};
    });
    node.handle<lw::ListEls>([this](const lw::ListEls&, runtime::RequestContext&) -> proto::Result<lw::ListEls::Reply> {
      lw::ListEls::Reply reply;
      for (const auto& [k, el] : els) reply.els.push_back(el.info());
      return reply;
    });
    node.handle_snapshot<lw::State>(std::string(lw::kStream),
                                    [this](const lw::State&, runtime::RequestContext&) -> proto::Result<lw::ListenerState> {
                                      lw::ListenerState state;
                                      for (const auto& [k, el] : els) state.els.push_back(el.info());
                                      return state;
                                    });
  }
};

proto::Result<std::unique_ptr<ListenerService>> ListenerService::create(runtime::Node& node, ListenerOptions options) {
  auto impl = std::make_unique<Impl>(node, std::move(options));
  impl->register_handlers();
  const auto& robot = impl->options.robot;
  if (auto perception = runtime::service_endpoint(robot, perw::kNode); perception.ok())
    impl->perception = std::make_unique<runtime::Client>(node.loop(), impl->client_options(perception.value()));
  auto wm_requests = runtime::service_endpoint(robot, wmw::kNode);
  auto wm_events = runtime::service_events(robot, wmw::kNode);
  if (wm_requests.ok() && wm_events.ok()) {
    runtime::SubscriptionOptions s;
    s.name = "listener";
    s.events = wm_events.value();
    s.requests = wm_requests.value();
    s.stream = std::string(wmw::kStream);
    s.snapshot_type = std::string(wmw::State::kType);
    s.retry_delay = 0.2;
    try {
      impl->world_feed = std::make_unique<runtime::Subscription>(node.loop(), s, *impl);
    } catch (const std::invalid_argument& e) {
      return error(proto::ErrorCode::InvalidArgument, e.what());
    }
  } else {
    node.log().warn("no_world_model", {{"message", "the robot config names no worldmodel endpoints: world-driven ELs see an empty world"}});
  }
  return std::unique_ptr<ListenerService>(new ListenerService(std::move(impl)));
}

ListenerService::ListenerService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ListenerService::~ListenerService() = default;

std::vector<lw::ElInfo> ListenerService::list() const {
  std::vector<lw::ElInfo> out;
  for (const auto& [k, el] : impl_->els) out.push_back(el.info());
  return out;
}

bool ListenerService::world_synced() const { return impl_->world_synced(); }

}  // namespace actionpool::listener
