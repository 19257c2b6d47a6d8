#include "actionpool/pool/pool_service.hpp"

#include <algorithm>

#include "actionpool/engine/interpreter_plan_runner.hpp"
#include "actionpool/engine/stats_store.hpp"
#include "actionpool/pool/persistent_stats_store.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/proto/xml.hpp"
#include "actionpool/sim/sim_robot.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "hal_link.hpp"
#include "remote_utasks.hpp"
#include "wire_ports.hpp"

namespace actionpool::pool {

namespace wire = proto::wire;
namespace wpool = proto::wire::pool;
using proto::ErrorCode;
using proto::make_error;

namespace {

// A selection of 10,000 Actions would make a 2 MB event: the event carries the best candidates
// (and the chosen one); every Action's latest terms stay readable with pool.list_actions.
constexpr std::size_t kMaxCandidatesInEvent = 64;

wpool::Terms to_wire(const engine::CandidateTerms& t) {
  return {t.action, t.task, t.p, t.t_p, t.v_p, t.t_r, t.v_r, t.t_w, t.v_w, t.t_ave, t.t, t.lambda, t.score, t.running, t.reachable};
}

wpool::ActionInfo to_wire(const engine::ActionInfo& a) {
  wpool::ActionInfo w;
  w.id = a.id;
  w.task = a.task;
  w.name = a.name;
  w.status = std::string(engine::to_string(a.status));
  w.priority = a.priority;
  if (a.last_terms) w.terms = to_wire(*a.last_terms);
  w.failures = a.failures;
  w.remote_pool = a.remote_pool;
  w.remote = a.remote;
  return w;
}

wpool::TaskInfo to_wire(const engine::TaskInfo& t) {
  wpool::TaskInfo w;
  w.id = t.id;
  w.name = t.name;
  w.status = std::string(engine::to_string(t.status));
  w.priority = t.priority;
  w.focused = t.focused;
  w.set = std::max(0, t.set);  // a single Action's placeholder Task has no tPlan set (-1)
  w.cycles = t.cycles;
  w.actions = t.actions;
  for (int e : t.els) w.els.push_back(e);
  if (t.error) w.error = wire::ErrorInfo::from(*t.error);
  w.placeholder = t.placeholder;
  return w;
}

engine::TaskStart to_start(std::optional<double> priority, const proto::ValueMap& params,
                           const std::vector<wire::TargetInfo>& targets) {
  engine::TaskStart s;
  s.priority = priority;
  s.parameters = params;
  for (const auto& t : targets) s.targets.push_back(proto::TargetRef{t.id, t.name, {}, 0});
  return s;
}

proto::Error bad_definition(const std::string& what, const proto::Diagnostics& d) {
  return make_error(ErrorCode::InvalidArgument, what + ": " + d.str());
}

}  // namespace

struct PoolService::Impl final : engine::PoolObserver {
  runtime::Loop& loop;
  PoolServiceOptions options;
  std::string name;  // the Resource
  std::unique_ptr<runtime::Node> node;
  std::unique_ptr<hal::Robot> estimator_robot;  // the robot's map and real-time layer, never stepped here
  std::unique_ptr<detail::HalLink> hal;
  std::unique_ptr<detail::RemoteResource> resource;
  std::unique_ptr<detail::PoolRobot> robot;
  std::unique_ptr<engine::StatsStore> stats;
  std::unique_ptr<detail::PoolDirectory> pools;
  std::unique_ptr<detail::WireRemotePort> remote;
  std::unique_ptr<detail::ListenerElPort> els;
  std::unique_ptr<engine::InterpreterPlanRunner> runner;
  std::unique_ptr<engine::ActionPool> pool;

  Impl(runtime::Loop& l, PoolServiceOptions o) : loop(l), options(std::move(o)) {}
  ~Impl() override {
    if (pool) pool->remove_observer(this);
    pool.reset();
    runner.reset();
  }

  std::string stream() const { return wpool::stream_of(name); }

  void on_event(const engine::PoolEvent& e) override {
    wpool::PoolEventBody b;
    b.kind = std::string(engine::to_string(e.kind));
    b.time = e.time;
    b.pool = e.pool;
    b.task = e.task;
    b.action = e.action;
    b.name = e.name;
    b.detail = e.detail;
    if (e.error) b.error = wire::ErrorInfo::from(*e.error);
    if (e.kind == engine::EventKind::Selected) {
      std::vector<const engine::CandidateTerms*> best;
      best.reserve(e.candidates.size());
      for (const auto& c : e.candidates) best.push_back(&c);
      if (best.size() > kMaxCandidatesInEvent) {
        std::partial_sort(best.begin(), best.begin() + kMaxCandidatesInEvent, best.end(),
                          [](auto* a, auto* c) { return a->score > c->score; });
        best.resize(kMaxCandidatesInEvent);
        if (e.chosen && std::find(best.begin(), best.end(), e.chosen) == best.end()) best.push_back(e.chosen);
        if (b.detail.empty()) b.detail = std::to_string(e.candidates.size()) + " candidates, the best " +
                                         std::to_string(kMaxCandidatesInEvent) + " listed";
      }
      for (const auto* c : best) b.candidates.push_back(to_wire(*c));
      if (e.chosen) b.chosen = e.chosen->action;
    }
    node->publish(stream(), wpool::event_type(b.kind), b.kind, wire::encode(b));
  }

  proto::Result<proto::Action> load_action(const std::optional<std::string>& file, const std::optional<std::string>& xml) {
    const auto& lib = options.config.library;
    proto::Loaded<proto::Action> loaded;
    if (file) {
      std::string f = *file;
      if (f.size() < 4 || f.compare(f.size() - 4, 4, ".xml") != 0) f += ".xml";
      if (auto why = proto::Library::refusal(f)) return make_error(ErrorCode::InvalidArgument, "Action file '" + f + "': " + *why);
      auto path = lib.find(lib.action_dirs, f);
      if (!path) return make_error(ErrorCode::NotFound, "no Action file '" + f + "' in the library");
      loaded = proto::load_action(*path);
    } else {
      loaded = proto::parse_action(*xml, "<posted Action>");
    }
    if (!loaded) return bad_definition("Action", loaded.diagnostics);
    proto::Diagnostics d;
    proto::resolve(*loaded.value, lib, d);
    if (d.has_errors()) return bad_definition("Action", d);
    return std::move(*loaded.value);
  }

  void install_handlers();
};

void PoolService::Impl::install_handlers() {
  runtime::Node& n = *node;
  using Ctx = runtime::RequestContext;
  const auto empty = [](proto::Status s) -> proto::Result<wire::Empty> {
    if (!s.ok()) return s.error();
    return wire::Empty{};
  };

  n.handle<wpool::AddTask>([this](const wpool::AddTask& r, Ctx&) -> proto::Result<wire::TaskRef> {
    const auto start = to_start(r.priority, r.params, r.targets);
    if (r.name) {
      auto id = pool->add_task_file(*r.name, start);
      if (!id.ok()) return id.error();
      return wire::TaskRef{id.value()};
    }
    auto loaded = proto::parse_task(*r.xml, "<posted Task>");
    if (!loaded) return bad_definition("Task", loaded.diagnostics);
    proto::Diagnostics d;
    proto::resolve(*loaded.value, options.config.library, d);
    if (d.has_errors()) return bad_definition("Task", d);
    auto id = pool->add_task(std::move(*loaded.value), start);
    if (!id.ok()) return id.error();
    return wire::TaskRef{id.value()};
  });
  n.handle<wpool::AddAction>([this](const wpool::AddAction& r, Ctx&) -> proto::Result<wire::ActionRef> {
    auto action = load_action(r.name, r.xml);
    if (!action.ok()) return action.error();
    auto id = r.task ? pool->add_action_to_task(*r.task, std::move(action.value()), r.priority)
                     : pool->add_action(std::move(action.value()), r.priority, r.params);
    if (!id.ok()) return id.error();
    auto info = pool->action(id.value());
    return wire::ActionRef{id.value(), info ? info->task : r.task.value_or(0)};
  });
  n.handle<wpool::RemoveTask>([this, empty](const wpool::RemoveTask& r, Ctx&) { return empty(pool->remove_task(r.task)); });
  n.handle<wpool::PauseTask>([this, empty](const wpool::PauseTask& r, Ctx&) { return empty(pool->pause_task(r.task)); });
  n.handle<wpool::ResumeTask>([this, empty](const wpool::ResumeTask& r, Ctx&) { return empty(pool->resume_task(r.task)); });
  n.handle<wpool::RemoveAction>([this, empty](const wpool::RemoveAction& r, Ctx&) { return empty(pool->remove_action(r.action)); });
  n.handle<wpool::RestartAction>([this, empty](const wpool::RestartAction& r, Ctx&) { return empty(pool->restart_action(r.action)); });
  n.handle<wpool::SetPriority>([this, empty](const wpool::SetPriority& r, Ctx&) { return empty(pool->set_priority(r.task, r.priority)); });
  n.handle<wpool::Pause>([this](const wpool::Pause&, Ctx&) -> proto::Result<wire::Empty> {
    pool->pause();
    return wire::Empty{};
  });
  n.handle<wpool::Resume>([this](const wpool::Resume&, Ctx&) -> proto::Result<wire::Empty> {
    pool->resume();
    return wire::Empty{};
  });
  n.handle<wpool::SetPolicy>([this](const wpool::SetPolicy& r, Ctx&) -> proto::Result<wire::Empty> {
    auto p = engine::parse_selection_policy(r.policy);
    if (!p) return make_error(ErrorCode::InvalidArgument, "/body/policy: unknown policy '" + r.policy + "'");
    pool->set_policy(*p);
    return wire::Empty{};
  });

  n.handle<wpool::ListTasks>([this](const wpool::ListTasks&, Ctx&) -> proto::Result<wpool::ListTasks::Reply> {
    wpool::ListTasks::Reply reply;
    for (const auto& t : pool->tasks()) reply.tasks.push_back(to_wire(t));
    return reply;
  });
  n.handle<wpool::GetTask>([this](const wpool::GetTask& r, Ctx&) -> proto::Result<wpool::TaskInfo> {
    auto t = pool->task(r.task);
    if (!t) return make_error(ErrorCode::NotFound, "no Task " + std::to_string(r.task) + " in pool '" + name + "'", "pool " + name);
    return to_wire(*t);
  });
  n.handle<wpool::ListActions>([this](const wpool::ListActions&, Ctx&) -> proto::Result<wpool::ListActions::Reply> {
    wpool::ListActions::Reply reply;
    for (const auto& a : pool->actions()) reply.actions.push_back(to_wire(a));
    return reply;
  });
  n.handle<wpool::GetAction>([this](const wpool::GetAction& r, Ctx&) -> proto::Result<wpool::ActionInfo> {
    auto a = pool->action(r.action);
    if (!a) return make_error(ErrorCode::NotFound, "no Action " + std::to_string(r.action) + " in pool '" + name + "'", "pool " + name);
    return to_wire(*a);
  });
  n.handle_snapshot<wpool::State>(stream(), [this](const wpool::State&, Ctx&) -> proto::Result<wpool::PoolState> {
    wpool::PoolState s;
    s.name = name;
    s.paused = pool->paused();
    s.policy = std::string(engine::to_string(pool->policy()));
    s.t_ave = pool->t_ave();
    if (auto r = pool->running()) s.running = r->id;
    for (const auto& t : pool->tasks()) s.tasks.push_back(to_wire(t));
    for (const auto& a : pool->actions()) s.actions.push_back(to_wire(a));
    for (const auto& e : pool->errors()) s.errors.push_back({e.time, e.task, e.action, wire::ErrorInfo::from(e.error)});
    return s;
  });

  n.handle<wpool::ApplyResponse>([this, empty](const wpool::ApplyResponse& r, Ctx&) {
    return empty(pool->apply_response(r.response.to_response(), {r.el.task, r.el.action, static_cast<int>(r.el.el)}));
  });
  n.handle<wpool::ElError>([this](const wpool::ElError& r, Ctx&) -> proto::Result<wire::Empty> {
    if (r.el.task != 0 && !pool->task(r.el.task))
      return make_error(ErrorCode::NotFound, "no Task " + std::to_string(r.el.task) + " in pool '" + name + "'", "pool " + name);
    pool->report_el_error({r.el.task, r.el.action, static_cast<int>(r.el.el)}, r.error.to_error());
    return wire::Empty{};
  });

  n.handle<wpool::RemoteAdd>([this](const wpool::RemoteAdd& r, Ctx&) -> proto::Result<wire::ActionRef> {
    auto action = load_action(std::nullopt, r.action_xml);
    if (!action.ok()) return action.error();
    engine::RemoteRequest req;
    req.from_pool = r.from_pool;
    req.to_pool = name;
    req.kind = r.kind;
    req.origin_task = r.origin_task;
    req.origin_action = r.origin_action;
    req.action = std::move(action.value());
    req.priority = r.priority;
    req.parameters = r.params;
    auto id = pool->accept_remote(req);
    if (!id.ok()) return id.error();
    auto info = pool->action(id.value());
    return wire::ActionRef{id.value(), info ? info->task : 1};
  });
  n.handle<wpool::RemoteRemove>([this](const wpool::RemoteRemove& r, Ctx&) -> proto::Result<wire::Empty> {
    if (!pool->action(r.action))
      return make_error(ErrorCode::NotFound, "no Action " + std::to_string(r.action) + " in pool '" + name + "'", "pool " + name);
    pool->remote_remove(r.action);
    return wire::Empty{};
  });
  n.handle<wpool::RemoteNotice>([this](const wpool::RemoteNotice& r, Ctx&) -> proto::Result<wire::Empty> {
    engine::RemoteNotice notice;
    notice.kind = detail::notice_kind(r.kind);
    notice.from_pool = r.from_pool;
    notice.to_pool = name;
    notice.origin_action = r.origin_action;
    notice.remote_action = r.remote_action;
    if (r.error) notice.error = r.error->to_error();
    remote->received(notice);
    pool->remote_notice(notice);
    return wire::Empty{};
  });
}

proto::Result<std::unique_ptr<PoolService>> PoolService::create(runtime::Loop& loop, PoolServiceOptions options) {
  auto impl = std::make_unique<Impl>(loop, std::move(options));
  Impl& s = *impl;
  const proto::RobotConfig& cfg = s.options.config;
  const proto::ResourceConfig* rc = cfg.resource(s.options.resource);
  if (!rc) {
    std::string names;
    for (const auto& r : cfg.resources) names += (names.empty() ? "" : ", ") + r.name;
    return make_error(ErrorCode::NotFound, "the robot config has no Resource '" + s.options.resource + "' (it has " + names + ")",
                      cfg.file.string());
  }
  s.name = rc->name;
  auto hal_req = cfg.services.find("hal");
  if (hal_req == cfg.services.end())
    return make_error(ErrorCode::InvalidArgument, "the robot config names no <Service name=\"hal\" endpoint=...>", cfg.file.string());
  std::string hal_events;
  if (auto it = cfg.service_events.find("hal"); it != cfg.service_events.end()) hal_events = it->second;
  std::string listener;
  if (auto it = cfg.services.find("listener"); it != cfg.services.end()) listener = it->second;

  runtime::NodeOptions no;
  no.name = wpool::node_of(s.name);
  no.requests = detail::bind_address(rc->endpoint);
  no.events = detail::bind_address(rc->events);
  no.heartbeat_interval = s.options.heartbeat_interval;
  auto node = runtime::Node::create(loop, std::move(no));
  if (!node.ok()) return node.error();
  s.node = std::move(node.value());

  // The estimator: the simulator driver's real-time layer over the same map, never stepped.
  if (cfg.driver.name == "sim") {
    auto setup = sim::sim_setup_from_config(cfg);
    if (!setup.ok()) return setup.error();
    setup.value().params.speech_to_stderr = false;
    setup.value().params.speech_dir.clear();
    auto robot = std::make_unique<sim::SimRobot>(std::move(setup.value().world), std::move(setup.value().params), loop);
    robot->simulator().stop();
    s.estimator_robot = std::move(robot);
  }
  const hal::Resource* estimator = s.estimator_robot ? s.estimator_robot->resource(s.name) : nullptr;

  const std::string client = s.node->name() + "-" + s.node->incarnation().substr(0, 8);
  s.hal = std::make_unique<detail::HalLink>(loop, client, hal_req->second, hal_events, s.options.hal_timeout,
                                            s.options.retries, s.node->log());
  s.resource = std::make_unique<detail::RemoteResource>(*s.hal, s.name, estimator);
  s.robot = std::make_unique<detail::PoolRobot>(cfg.name, *s.resource, rc->aliases);

  if (!s.options.database_url.empty()) {
    auto store = PersistentStatsStore::open(s.options.database_url, [log = &s.node->log()](const proto::Error& e) {
      log->warn("stats_write_failed", {{"message", e.message}});
    });
    if (!store.ok()) return make_error(ErrorCode::Unavailable, "statistics store: " + store.error().message, "pool " + s.name);
    s.stats = std::move(store.value());
  } else {
    s.stats = std::make_unique<engine::InMemoryStatsStore>();
  }

  s.pools = std::make_unique<detail::PoolDirectory>(loop, cfg, s.name, s.options.peer_timeout, s.options.retries, s.node->log());
  s.remote = std::make_unique<detail::WireRemotePort>(*s.pools, s.node->log());
  s.els = std::make_unique<detail::ListenerElPort>(loop, s.node->name(), listener, s.options.peer_timeout, s.options.retries);

  detail::HalLink* link = s.hal.get();
  detail::PoolDirectory* pools = s.pools.get();
  s.runner = std::make_unique<engine::InterpreterPlanRunner>(loop, *s.robot, cfg.library, [link, pools](hal::UTaskRegistry& r) {
    utasks::register_basic_utasks(r);
    detail::register_remote_hal_utasks(r, *link);
    detail::register_remote_pool_utasks(r, *pools);
  });

  engine::PoolConfig pc = s.options.pool;
  pc.name = s.name;
  pc.aliases = rc->aliases;
  pc.library = cfg.library;
  s.pool = std::make_unique<engine::ActionPool>(pc, loop, *s.resource, *s.runner, *s.stats, s.els.get(), s.remote.get());
  s.remote->attach(*s.pool);
  s.pool->add_observer(&s);
  s.install_handlers();
  return std::unique_ptr<PoolService>(new PoolService(std::move(impl)));
}

PoolService::PoolService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoolService::~PoolService() = default;
runtime::Node& PoolService::node() { return *impl_->node; }
engine::ActionPool& PoolService::pool() { return *impl_->pool; }
bool PoolService::has_resource_state() const { return impl_->hal->state(impl_->name).has_value(); }

}  // namespace actionpool::pool
