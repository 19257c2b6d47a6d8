#include "actionpool/hal_service/hal_service.hpp"

#include <algorithm>
#include <cstring>
#include <deque>
#include <map>
#include <set>

#include "actionpool/hal/driver.hpp"
#include "actionpool/hal/utask.hpp"
#include "actionpool/hal/wire_convert.hpp"
#include "actionpool/proto/wire/hal.hpp"
#include "actionpool/sim/sim_robot.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "actionpool/utasks/hal_utasks.hpp"

namespace actionpool::hal_service {

namespace wire = proto::wire;
namespace whal = proto::wire::hal;
using proto::ErrorCode;
using proto::make_error;

std::string bind_address(const std::string& endpoint) {
  if (endpoint.rfind("tcp://", 0) == 0 && endpoint.size() > 2 && endpoint.compare(endpoint.size() - 2, 2, ":0") == 0)
    return endpoint.substr(0, endpoint.size() - 1) + "*";
  return endpoint;
}

namespace {

runtime::Frame bytes_of(const void* data, std::size_t n) {
  runtime::Frame f(n);
  if (n) std::memcpy(f.data(), data, n);
  return f;
}

}  // namespace

struct HalService::Impl {
  runtime::Loop& loop;
  HalServiceOptions options;
  std::unique_ptr<hal::Robot> robot;
  std::unique_ptr<runtime::Node> node;
  hal::UTaskRegistry registry;
  std::shared_ptr<bool> alive = std::make_shared<bool>(true);

  struct Reservation {
    whal::ReservationInfo info;
    std::unique_ptr<hal::Reservation> handle;
  };
  std::map<std::string, Reservation> reservations;      // by name, active and recently ended
  std::map<std::string, std::string> active_by_resource;  // resource -> reservation name
  std::deque<std::string> ended_reservations;

  struct Execution {
    whal::UTaskInfo info;
    std::unique_ptr<hal::UTask> task;
    std::unique_ptr<hal::UTaskContext> ctx;
    hal::EventLoop::TimerId timer = 0;
    std::uint64_t serial = 0;
    bool in_hook = false, woken = false;
    int busy = 0;
  };
  std::map<std::string, Execution> executions;
  std::deque<std::string> ended_executions;
  std::uint64_t next_serial = 1;

  std::map<std::string, double> camera_demands;  // who -> rate (0 = default)
  hal::EventLoop::TimerId camera_timer = 0, state_timer = 0, laser_timer = 0;
  double last_scan_stamp = -1;

  Impl(runtime::Loop& l, HalServiceOptions o) : loop(l), options(std::move(o)) {}
  ~Impl() {
    *alive = false;
    for (auto t : {camera_timer, state_timer, laser_timer})
      if (t) loop.cancel(t);
    for (auto& [name, x] : executions)
      if (x.timer) loop.cancel(x.timer);
    // Executions and reservations go before the robot they use.
    executions.clear();
    reservations.clear();
    node.reset();
  }

  std::vector<std::string> resource_names() const {
    std::vector<std::string> out;
    for (const char* n : {"base", "ptu"})
      if (robot->resource(n)) out.emplace_back(n);
    return out;
  }

  // ---- reservations ----------------------------------------------------------------------

  void publish_reservation(const whal::ReservationInfo& info) {
    whal::ReservationEvent e;
    static_cast<whal::ReservationInfo&>(e) = info;
    node->publish(whal::kExecStream, e);
  }

  void end_reservation(const std::string& name, std::string phase, std::optional<proto::Error> error) {
    auto it = reservations.find(name);
    if (it == reservations.end() || it->second.info.phase == "done" || it->second.info.phase == "failed" ||
        it->second.info.phase == "cancelled")
      return;
    auto& r = it->second;
    r.info.phase = std::move(phase);
    r.info.ended = loop.now();
    if (error) r.info.error = wire::ErrorInfo::from(*error);
    if (auto a = active_by_resource.find(r.info.resource); a != active_by_resource.end() && a->second == name)
      active_by_resource.erase(a);
    publish_reservation(r.info);
    ended_reservations.push_back(name);
    // The handle is dropped later, never from inside its own completion callback.
    loop.post([this, alive = std::weak_ptr<bool>(alive), name] {
      if (alive.expired()) return;
      if (auto i = reservations.find(name); i != reservations.end() && i->second.info.ended > 0) i->second.handle.reset();
      while (ended_reservations.size() > options.keep_ended) {
        reservations.erase(ended_reservations.front());
        ended_reservations.pop_front();
      }
    });
  }

  proto::Result<wire::Empty> reserve(const whal::Reserve& req, const runtime::RequestContext& ctx) {
    if (auto it = reservations.find(req.reservation); it != reservations.end()) {
      if (it->second.info.resource != req.resource || !(it->second.info.target == req.target))
        return make_error(ErrorCode::Conflict, "reservation '" + req.reservation + "' exists with another target", "hal");
      return wire::Empty{};  // the same request again: it is already under way (or done)
    }
    hal::Resource* resource = robot->resource(req.resource);
    if (!resource) return make_error(ErrorCode::NotFound, "no Resource '" + req.resource + "' on this robot", "hal");
    const std::string canonical = resource->name();
    // One motion per Resource: a new reservation supersedes the one still running.
    if (auto a = active_by_resource.find(canonical); a != active_by_resource.end()) {
      const std::string old = a->second;
      if (auto o = reservations.find(old); o != reservations.end() && o->second.handle) o->second.handle->cancel();
      end_reservation(old, "cancelled",
                      make_error(ErrorCode::Conflict, "superseded by reservation '" + req.reservation + "'", "hal"));
    }
    Reservation& r = reservations[req.reservation];
    r.info.reservation = req.reservation;
    r.info.resource = canonical;
    r.info.owner = ctx.from;
    r.info.target = req.target;
    r.info.phase = "running";
    r.info.started = loop.now();
    active_by_resource[canonical] = req.reservation;
    publish_reservation(r.info);
    const std::string name = req.reservation;
    auto handle = resource->reserve(hal::to_target(req.target), [this, alive = std::weak_ptr<bool>(alive), name](proto::Status s) {
      if (alive.expired()) return;
      if (s.ok()) end_reservation(name, "done", std::nullopt);
      else end_reservation(name, "failed", s.error());
    });
    // reserve() may have finished synchronously (already there): then the entry has ended.
    if (auto it = reservations.find(name); it != reservations.end() && it->second.info.ended == 0)
      it->second.handle = std::move(handle);
    return wire::Empty{};
  }

  proto::Result<Reservation*> active_reservation(const std::string& name) {
    auto it = reservations.find(name);
    if (it == reservations.end()) return make_error(ErrorCode::NotFound, "no reservation '" + name + "'", "hal");
    if (it->second.info.ended > 0 || !it->second.handle)
      return make_error(ErrorCode::Conflict, "reservation '" + name + "' has ended (" + it->second.info.phase + ")", "hal");
    return &it->second;
  }

  // ---- uTask executions --------------------------------------------------------------------

  void publish_execution(const whal::UTaskInfo& info) {
    whal::UTaskEvent e;
    static_cast<whal::UTaskInfo&>(e) = info;
    node->publish(whal::kExecStream, e);
  }

  void end_execution(Execution& x, std::string phase, std::optional<proto::Error> error) {
    if (x.timer) loop.cancel(x.timer);
    x.timer = 0;
    x.info.phase = std::move(phase);
    x.info.ended = loop.now();
    if (error) x.info.error = wire::ErrorInfo::from(*error);
    if (x.info.phase == "done" && x.ctx) x.info.outputs = x.ctx->outputs;
    ++x.serial;  // a late wake() of this uTask is stale now
    publish_execution(x.info);
    ended_executions.push_back(x.info.execution);
    const std::string name = x.info.execution;
    loop.post([this, alive = std::weak_ptr<bool>(alive), name] {
      if (alive.expired()) return;
      if (auto i = executions.find(name); i != executions.end()) {
        i->second.task.reset();
        i->second.ctx.reset();
      }
      while (ended_executions.size() > options.keep_ended) {
        executions.erase(ended_executions.front());
        ended_executions.pop_front();
      }
    });
  }

  // Runs one hook, catching what it throws: a throwing uTask fails, the service goes on.
  template <class F>
  bool guarded(Execution& x, F&& f) {
    x.in_hook = true;
    try {
      f();
    } catch (const std::exception& e) {
      x.in_hook = false;
      end_execution(x, "failed", make_error(ErrorCode::Internal, std::string("uTask threw: ") + e.what(), "hal " + x.info.name));
      return false;
    }
    x.in_hook = false;
    return true;
  }

  void arm(Execution& x, double at) {
    if (x.timer) loop.cancel(x.timer);
    const std::string name = x.info.execution;
    const std::uint64_t serial = x.serial;
    x.timer = loop.call_at(at, [this, name, serial] {
      auto it = executions.find(name);
      if (it == executions.end() || it->second.serial != serial) return;
      it->second.timer = 0;
      step(it->second);
    });
  }

  void handle(Execution& x, const hal::Step& s) {
    const bool woken = std::exchange(x.woken, false);
    switch (s.kind) {
      case hal::Step::Kind::Done: return end_execution(x, "done", std::nullopt);
      case hal::Step::Kind::Failed: {
        proto::Error e = s.error;
        if (e.source.empty()) e.source = "hal " + x.info.name;
        return end_execution(x, "failed", std::move(e));
      }
      case hal::Step::Kind::Running:
        if (x.info.phase != "running") return;  // paused: resume steps it again
        if (woken || s.wake_at > loop.now()) {
          x.busy = 0;
          arm(x, woken ? loop.now() : s.wake_at);
        } else {
          // "next turn"; a uTask that polls without letting time pass is slowed to 1 kHz.
          arm(x, ++x.busy < 100 ? loop.now() : loop.now() + 0.001 * loop.clock().time_scale());
        }
    }
  }

  void step(Execution& x) {
    if (x.info.phase != "running" || !x.task) return;
    hal::Step s;
    if (!guarded(x, [&] { s = x.task->step(*x.ctx); })) return;
    handle(x, s);
  }

  proto::Result<wire::Empty> start_utask(const whal::StartUTask& req, const runtime::RequestContext& ctx) {
    if (auto it = executions.find(req.execution); it != executions.end()) {
      if (it->second.info.name != req.name)
        return make_error(ErrorCode::Conflict, "execution '" + req.execution + "' exists for another uTask", "hal");
      return wire::Empty{};  // a retry: already running or ended
    }
    auto task = registry.create(req.name);
    if (!task) return make_error(ErrorCode::NotFound, "no uTask '" + req.name + "' in hal", "hal");
    std::string category = req.resource;
    if (category.empty())
      if (auto split = hal::UTaskRegistry::split_name(req.name)) category = split->first;
    Execution& x = executions[req.execution];
    x.info.execution = req.execution;
    x.info.name = req.name;
    x.info.owner = ctx.from;
    x.info.phase = "running";
    x.info.started = loop.now();
    x.serial = next_serial++;
    const std::string name = req.execution;
    const std::uint64_t serial = x.serial;
    auto wake = [this, alive = std::weak_ptr<bool>(alive), name, serial] {
      loop.post([this, alive, name, serial] {
        if (alive.expired()) return;
        auto it = executions.find(name);
        if (it == executions.end() || it->second.serial != serial) return;
        if (it->second.in_hook) {
          it->second.woken = true;
          return;
        }
        if (it->second.info.phase == "running") arm(it->second, loop.now());
      });
    };
    x.ctx = std::make_unique<hal::UTaskContext>(hal::UTaskContext{loop, *robot, req.inputs, {}, std::move(wake), category});
    x.task = std::move(task);
    publish_execution(x.info);
    hal::Step s;
    if (guarded(x, [&] { s = x.task->start(*x.ctx); })) handle(x, s);
    return wire::Empty{};
  }

  proto::Result<Execution*> live_execution(const std::string& name) {
    auto it = executions.find(name);
    if (it == executions.end()) return make_error(ErrorCode::NotFound, "no uTask execution '" + name + "'", "hal");
    if (it->second.info.ended > 0 || !it->second.task)
      return make_error(ErrorCode::Conflict, "uTask execution '" + name + "' has ended (" + it->second.info.phase + ")", "hal");
    return &it->second;
  }

  // ---- sensor streams ------------------------------------------------------------------------

  void publish_states() {
    if (auto* loc = robot->localization()) node->publish(whal::kPoseStream, hal::to_wire(loc->pose()));
    for (const auto& n : resource_names()) {
      whal::ResourceEvent e;
      static_cast<whal::ResourceState&>(e) = hal::to_wire(n, robot->resource(n)->state());
      node->publish(whal::kResourceStream, e);
    }
  }

  void publish_scan() {
    auto* laser = robot->laser();
    if (!laser) return;
    hal::LaserScan s = laser->scan();
    if (s.stamp == last_scan_stamp) return;
    last_scan_stamp = s.stamp;
    runtime::Frames frames;
    frames.push_back(bytes_of(s.ranges.data(), s.ranges.size() * sizeof(float)));
    node->publish(whal::kLaserStream, hal::to_wire(s), std::move(frames));
  }

  double camera_period() const {
    double rate = 0;
    for (const auto& [who, r] : camera_demands) rate = std::max(rate, r);
    if (rate <= 0) rate = options.camera_rate_hz;
    return 1.0 / rate;
  }

  void camera_tick() {
    camera_timer = 0;
    if (camera_demands.empty() || !robot->camera()) return;
    hal::Image img = robot->camera()->capture();
    runtime::Frames frames;
    frames.push_back(std::move(img.bgr));
    node->publish(whal::kCameraStream, hal::to_wire(img), std::move(frames));
    camera_timer = loop.call_after(camera_period(), [this] { camera_tick(); });
  }

  template <class F>
  void every(double rate_hz, hal::EventLoop::TimerId& timer, F f) {
    if (rate_hz <= 0) return;
    timer = loop.call_after(1.0 / rate_hz, [this, rate_hz, &timer, f]() mutable {
      f();
      every(rate_hz, timer, f);
    });
  }

  void install_handlers();
};

void HalService::Impl::install_handlers() {
  runtime::Node& n = *node;
  n.handle<whal::Reserve>([this](const whal::Reserve& r, runtime::RequestContext& ctx) { return reserve(r, ctx); });
  n.handle<whal::CancelReservation>([this](const whal::CancelReservation& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    auto it = reservations.find(r.reservation);
    if (it == reservations.end()) return make_error(ErrorCode::NotFound, "no reservation '" + r.reservation + "'", "hal");
    if (it->second.info.ended > 0) return wire::Empty{};  // already over: cancelling it again is no error
    if (it->second.handle) it->second.handle->cancel();
    end_reservation(r.reservation, "cancelled", std::nullopt);
    return wire::Empty{};
  });
  n.handle<whal::PauseReservation>([this](const whal::PauseReservation& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    auto a = active_reservation(r.reservation);
    if (!a.ok()) return a.error();
    if (a.value()->info.phase == "paused") return wire::Empty{};
    a.value()->handle->pause();
    a.value()->info.phase = "paused";
    publish_reservation(a.value()->info);
    return wire::Empty{};
  });
  n.handle<whal::ResumeReservation>([this](const whal::ResumeReservation& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    auto a = active_reservation(r.reservation);
    if (!a.ok()) return a.error();
    if (a.value()->info.phase == "running") return wire::Empty{};
    a.value()->handle->resume();
    a.value()->info.phase = "running";
    publish_reservation(a.value()->info);
    return wire::Empty{};
  });

  n.handle<whal::StartUTask>([this](const whal::StartUTask& r, runtime::RequestContext& ctx) { return start_utask(r, ctx); });
  n.handle<whal::PauseUTask>([this](const whal::PauseUTask& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    auto x = live_execution(r.execution);
    if (!x.ok()) return x.error();
    Execution& e = *x.value();
    if (e.info.phase == "paused") return wire::Empty{};
    if (e.timer) loop.cancel(e.timer);
    e.timer = 0;
    e.info.phase = "paused";
    if (guarded(e, [&] { e.task->pause(*e.ctx); })) publish_execution(e.info);
    return wire::Empty{};
  });
  n.handle<whal::ResumeUTask>([this](const whal::ResumeUTask& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    auto x = live_execution(r.execution);
    if (!x.ok()) return x.error();
    Execution& e = *x.value();
    if (e.info.phase == "running") return wire::Empty{};
    e.info.phase = "running";
    if (!guarded(e, [&] { e.task->resume(*e.ctx); })) return wire::Empty{};
    publish_execution(e.info);
    arm(e, loop.now());
    return wire::Empty{};
  });
  n.handle<whal::AbortUTask>([this](const whal::AbortUTask& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    auto it = executions.find(r.execution);
    if (it == executions.end()) return make_error(ErrorCode::NotFound, "no uTask execution '" + r.execution + "'", "hal");
    Execution& e = it->second;
    if (e.info.ended > 0 || !e.task) return wire::Empty{};  // over already
    if (e.timer) loop.cancel(e.timer);
    e.timer = 0;
    e.info.phase = "aborting";  // no hook result may end it twice
    try {
      e.task->abort(*e.ctx);
    } catch (const std::exception&) {
      // its interruption routine failed; the execution is aborted all the same
    }
    end_execution(e, "aborted", std::nullopt);
    return wire::Empty{};
  });

  n.handle<whal::GetResource>([this](const whal::GetResource& r, runtime::RequestContext&) -> proto::Result<whal::ResourceState> {
    hal::Resource* res = robot->resource(r.resource);
    if (!res) return make_error(ErrorCode::NotFound, "no Resource '" + r.resource + "' on this robot", "hal");
    return hal::to_wire(res->name(), res->state());
  });
  n.handle<whal::Estimate>([this](const whal::Estimate& r, runtime::RequestContext&) -> proto::Result<whal::Estimate::Reply> {
    hal::Resource* res = robot->resource(r.resource);
    if (!res) return make_error(ErrorCode::NotFound, "no Resource '" + r.resource + "' on this robot", "hal");
    hal::ResourceState from = res->state();
    if (r.from) from.pose = *r.from;
    std::vector<hal::Target> targets;
    targets.reserve(r.targets.size());
    for (const auto& t : r.targets) targets.push_back(hal::to_target(t));
    std::vector<const hal::Target*> ptrs;
    for (const auto& t : targets) ptrs.push_back(&t);
    std::vector<hal::Estimate> out(targets.size());
    res->estimate_batch(from, ptrs, out);
    whal::Estimate::Reply reply;
    for (const auto& e : out) reply.estimates.push_back(hal::to_wire(e));
    return reply;
  });
  n.handle<whal::Capture>([this](const whal::Capture&, runtime::RequestContext& ctx) -> proto::Result<whal::ImageInfo> {
    if (!robot->camera()) return make_error(ErrorCode::Unavailable, "this robot has no camera", "hal");
    hal::Image img = robot->camera()->capture();
    whal::ImageInfo info = hal::to_wire(img);
    ctx.reply_frames.push_back(std::move(img.bgr));
    return info;
  });
  n.handle<whal::Scan>([this](const whal::Scan&, runtime::RequestContext& ctx) -> proto::Result<whal::LaserScan> {
    if (!robot->laser()) return make_error(ErrorCode::Unavailable, "this robot has no laser scanner", "hal");
    hal::LaserScan s = robot->laser()->scan();
    ctx.reply_frames.push_back(bytes_of(s.ranges.data(), s.ranges.size() * sizeof(float)));
    return hal::to_wire(s);
  });
  n.handle<whal::Say>([this](const whal::Say& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    if (!robot->speaker()) return make_error(ErrorCode::Unavailable, "this robot has no speaker", "hal");
    robot->speaker()->say(r.text);
    return wire::Empty{};
  });
  n.handle<whal::StreamCamera>([this](const whal::StreamCamera& r, runtime::RequestContext&) -> proto::Result<wire::Empty> {
    if (!robot->camera()) return make_error(ErrorCode::Unavailable, "this robot has no camera", "hal");
    const bool was_on = !camera_demands.empty();
    if (r.on) camera_demands[r.who] = r.rate_hz.value_or(0);
    else camera_demands.erase(r.who);
    if (!was_on && !camera_demands.empty() && !camera_timer) camera_timer = loop.post([this] { camera_tick(); });
    if (camera_demands.empty() && camera_timer) {
      loop.cancel(camera_timer);
      camera_timer = 0;
    }
    return wire::Empty{};
  });
  n.handle_snapshot<whal::State>(std::string(whal::kExecStream), [this](const whal::State&, runtime::RequestContext&)
                                                                      -> proto::Result<whal::HalState> {
    whal::HalState s;
    s.robot = robot->name();
    s.driver = options.config.driver.name;
    for (const auto& name : resource_names()) s.resources.push_back(hal::to_wire(name, robot->resource(name)->state()));
    for (const auto& [name, r] : reservations) s.reservations.push_back(r.info);
    for (const auto& [name, x] : executions) s.utasks.push_back(x.info);
    return s;
  });
}

proto::Result<std::unique_ptr<HalService>> HalService::create(runtime::Loop& loop, HalServiceOptions options) {
  auto impl = std::make_unique<Impl>(loop, std::move(options));
  const auto& cfg = impl->options.config;
  std::string requests = impl->options.requests, events = impl->options.events;
  if (requests.empty())
    if (auto it = cfg.services.find("hal"); it != cfg.services.end()) requests = it->second;
  if (events.empty())
    if (auto it = cfg.service_events.find("hal"); it != cfg.service_events.end()) events = it->second;
  if (requests.empty())
    return make_error(ErrorCode::InvalidArgument, "the robot config names no <Service name=\"hal\" endpoint=...>",
                      cfg.file.string());

  hal::DriverRegistry drivers;
  sim::register_driver(drivers);
  auto robot = drivers.create(cfg, loop);
  if (!robot.ok()) return robot.error();
  impl->robot = std::move(robot.value());
  utasks::register_basic_utasks(impl->registry);
  utasks::register_hal_utasks(impl->registry);

  runtime::NodeOptions no;
  no.name = std::string(whal::kNode);
  no.requests = bind_address(requests);
  no.events = bind_address(events);
  no.heartbeat_interval = impl->options.heartbeat_interval;
  auto node = runtime::Node::create(loop, std::move(no));
  if (!node.ok()) return node.error();
  impl->node = std::move(node.value());
  impl->install_handlers();

  Impl* p = impl.get();
  p->every(p->options.state_rate_hz, p->state_timer, [p] { p->publish_states(); });
  p->every(p->options.laser_rate_hz, p->laser_timer, [p] { p->publish_scan(); });
  return std::unique_ptr<HalService>(new HalService(std::move(impl)));
}

HalService::HalService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HalService::~HalService() = default;
runtime::Node& HalService::node() { return *impl_->node; }
hal::Robot& HalService::robot() { return *impl_->robot; }

}  // namespace actionpool::hal_service
