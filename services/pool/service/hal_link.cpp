#include "hal_link.hpp"

#include "actionpool/hal/wire_convert.hpp"
#include "actionpool/utasks/hal_utasks.hpp"

namespace actionpool::pool::detail {

namespace wire = proto::wire;
using proto::ErrorCode;
using proto::make_error;

namespace {
bool ended(const std::string& phase) { return phase == "done" || phase == "failed" || phase == "cancelled" || phase == "aborted"; }
}  // namespace

// hal.exec: every phase of every reservation and execution, snapshot hal.state.
struct HalLink::ExecReplica final : runtime::Replica {
  HalLink& link;
  explicit ExecReplica(HalLink& l) : link(l) {}
  proto::Status load(const wire::Json& snapshot) override {
    auto s = wire::decode<whal::HalState>(snapshot, "/body");
    if (!s.ok()) return s.error();
    for (const auto& r : s.value().reservations) link.on_reservation(r);
    for (const auto& u : s.value().utasks) link.on_utask(u);
    for (const auto& r : s.value().resources) link.states_[r.resource] = hal::to_state(r);
    return {};
  }
  void apply(const runtime::ReceivedEvent& e) override {
    if (e.event.type == whal::ReservationEvent::kType) {
      if (auto r = wire::decode<whal::ReservationInfo>(e.event.body); r.ok()) link.on_reservation(r.value());
    } else if (e.event.type == whal::UTaskEvent::kType) {
      if (auto u = wire::decode<whal::UTaskInfo>(e.event.body); u.ok()) link.on_utask(u.value());
    }
  }
};

// hal.resource: latest value per Resource.
struct HalLink::StateReplica final : runtime::Replica {
  HalLink& link;
  explicit StateReplica(HalLink& l) : link(l) {}
  proto::Status load(const wire::Json&) override { return {}; }
  void apply(const runtime::ReceivedEvent& e) override {
    if (auto r = wire::decode<whal::ResourceState>(e.event.body); r.ok()) link.states_[r.value().resource] = hal::to_state(r.value());
  }
};

HalLink::HalLink(runtime::Loop& loop, const std::string& client_name, const std::string& requests,
                 const std::string& events, double timeout, int retries, const runtime::Log& log)
    : loop_(loop), log_(log), prefix_(client_name) {
  runtime::ClientOptions co;
  co.name = client_name;
  co.endpoint = requests;
  co.timeout = timeout;
  co.retries = retries;
  client_ = std::make_unique<runtime::Client>(loop, co);
  exec_replica_ = std::make_unique<ExecReplica>(*this);
  state_replica_ = std::make_unique<StateReplica>(*this);
  if (!events.empty()) {
    runtime::SubscriptionOptions so;
    so.name = client_name;
    so.events = events;
    so.requests = requests;
    so.stream = std::string(whal::kExecStream);
    so.snapshot_type = std::string(whal::State::kType);
    so.snapshot_timeout = timeout;
    exec_sub_ = std::make_unique<runtime::Subscription>(loop, so, *exec_replica_);
    so.stream = std::string(whal::kResourceStream);
    so.snapshot_type.clear();
    state_sub_ = std::make_unique<runtime::Subscription>(loop, so, *state_replica_);
  }
}

HalLink::~HalLink() {
  exec_sub_.reset();
  state_sub_.reset();
  client_.reset();
}

std::string HalLink::next_name(char kind) { return prefix_ + "/" + kind + std::to_string(++counter_); }

void HalLink::watch_reservation(const std::string& name, std::function<void(const whal::ReservationInfo&)> fn) {
  reservations_[name] = std::move(fn);
}
void HalLink::watch_utask(const std::string& name, std::function<void(const whal::UTaskInfo&)> fn) {
  utasks_[name] = std::move(fn);
}
void HalLink::unwatch(const std::string& name) {
  reservations_.erase(name);
  utasks_.erase(name);
}

void HalLink::on_reservation(const whal::ReservationInfo& info) {
  auto it = reservations_.find(info.reservation);
  if (it == reservations_.end()) return;
  auto fn = it->second;  // it may unwatch itself
  fn(info);
}
void HalLink::on_utask(const whal::UTaskInfo& info) {
  auto it = utasks_.find(info.execution);
  if (it == utasks_.end()) return;
  auto fn = it->second;
  fn(info);
}

std::optional<hal::ResourceState> HalLink::state(const std::string& resource) const {
  auto it = states_.find(resource);
  if (it == states_.end()) return std::nullopt;
  return it->second;
}
bool HalLink::synced() const { return exec_sub_ && exec_sub_->synced(); }

// ---- the Resource proxy ----------------------------------------------------------------------

namespace {

struct ReservationState {
  bool over = false;  // done reported, or cancelled by the pool
  hal::ReserveDone done;
};

class HalReservation final : public hal::Reservation {
 public:
  HalReservation(HalLink& link, std::string name, std::shared_ptr<ReservationState> st)
      : link_(link), name_(std::move(name)), st_(std::move(st)) {}
  ~HalReservation() override {
    if (!st_->over) cancel();
  }
  void cancel() override {
    if (st_->over) return;
    st_->over = true;
    link_.unwatch(name_);
    link_.client().call<whal::CancelReservation>({{name_}}, [](auto) {});
  }
  void pause() override {
    if (!st_->over) link_.client().call<whal::PauseReservation>({{name_}}, [](auto) {});
  }
  void resume() override {
    if (!st_->over) link_.client().call<whal::ResumeReservation>({{name_}}, [](auto) {});
  }

 private:
  HalLink& link_;
  std::string name_;
  std::shared_ptr<ReservationState> st_;
};

}  // namespace

RemoteResource::RemoteResource(HalLink& link, std::string name, const hal::Resource* estimator)
    : link_(link), name_(std::move(name)), estimator_(estimator) {}

hal::ResourceState RemoteResource::state() const {
  if (auto s = link_.state(name_)) return *s;
  if (estimator_) return estimator_->state();  // before hal's first state: where the robot starts
  return {};
}

std::unique_ptr<hal::Reservation> RemoteResource::reserve(const hal::Target& target, hal::ReserveDone done) {
  const std::string name = link_.next_name('r');
  auto st = std::make_shared<ReservationState>();
  st->done = std::move(done);
  auto finish = [st](proto::Status s) {
    if (st->over) return;
    st->over = true;
    auto done_fn = std::move(st->done);
    done_fn(std::move(s));
  };
  link_.watch_reservation(name, [this, name, finish](const whal::ReservationInfo& info) {
    if (!ended(info.phase)) return;
    link_.unwatch(name);
    if (info.phase == "done") return finish({});
    proto::Error e = info.error ? info.error->to_error()
                                : make_error(ErrorCode::Failed, "reservation " + info.phase + " in hal", "hal");
    if (e.source.empty()) e.source = "hal";
    finish(std::move(e));
  });
  link_.client().call<whal::Reserve>({name, name_, hal::to_wire(target)},
                                     [this, name, finish](proto::Result<wire::Empty> r) {
                                       if (r.ok()) return;
                                       link_.unwatch(name);
                                       proto::Error e = r.error();
                                       e.message = "hal.reserve: " + e.message;
                                       finish(std::move(e));
                                     });
  return std::make_unique<HalReservation>(link_, name, st);
}

hal::Estimate RemoteResource::estimate(const hal::ResourceState& from, const hal::Target& target) const {
  if (!estimator_ || from.pose.empty()) return {};
  return estimator_->estimate(from, target);
}

void RemoteResource::estimate_batch(const hal::ResourceState& from, std::span<const hal::Target* const> targets,
                                    std::span<hal::Estimate> out) const {
  if (!estimator_ || from.pose.empty()) {
    for (auto& e : out) e = {};
    return;
  }
  estimator_->estimate_batch(from, targets, out);
}

// ---- uTask proxies ---------------------------------------------------------------------------

namespace {

struct ExecState {
  bool ended = false;
  std::optional<whal::UTaskInfo> info;
  std::optional<proto::Error> error;
};

class RemoteUTask final : public hal::UTask {
 public:
  RemoteUTask(HalLink& link, std::string short_name) : link_(link), short_(std::move(short_name)) {}
  ~RemoteUTask() override {
    if (started_ && !st_->ended) {
      link_.unwatch(name_);
      link_.client().call<whal::AbortUTask>({{name_}}, [](auto) {});
    }
  }

  hal::Step start(hal::UTaskContext& ctx) override {
    name_ = link_.next_name('u');
    started_ = true;
    st_ = std::make_shared<ExecState>();
    auto st = st_;
    auto wake = ctx.wake;
    const std::string name = name_;
    HalLink* link = &link_;
    link_.watch_utask(name, [st, wake, name, link](const whal::UTaskInfo& info) {
      if (!ended(info.phase)) return;
      link->unwatch(name);
      st->ended = true;
      st->info = info;
      if (wake) wake();
    });
    const std::string node = (ctx.resource.empty() ? std::string("PS") : ctx.resource) + "_uTask" + short_;
    link_.client().call<whal::StartUTask>({name, node, ctx.resource, ctx.inputs},
                                          [st, wake, name, link](proto::Result<proto::wire::Empty> r) {
                                            if (r.ok() || st->ended) return;
                                            link->unwatch(name);
                                            st->ended = true;
                                            proto::Error e = r.error();
                                            e.message = "hal.utask.start: " + e.message;
                                            st->error = std::move(e);
                                            if (wake) wake();
                                          });
    return waiting(ctx);
  }

  hal::Step step(hal::UTaskContext& ctx) override {
    if (!st_->ended) return waiting(ctx);
    if (st_->error) return {hal::Step::Kind::Failed, 0, *st_->error};
    const auto& info = *st_->info;
    if (info.phase == "done") {
      ctx.outputs = info.outputs;
      return hal::Step::done();
    }
    proto::Error e = info.error ? info.error->to_error()
                                : make_error(ErrorCode::Failed, "uTask " + info.name + " " + info.phase + " in hal", "hal");
    return {hal::Step::Kind::Failed, 0, std::move(e)};
  }

  void pause(hal::UTaskContext&) override {
    if (!st_->ended) link_.client().call<whal::PauseUTask>({{name_}}, [](auto) {});
  }
  void resume(hal::UTaskContext&) override {
    if (!st_->ended) link_.client().call<whal::ResumeUTask>({{name_}}, [](auto) {});
  }
  void abort(hal::UTaskContext&) override {
    if (st_->ended) return;
    st_->ended = true;
    link_.unwatch(name_);
    link_.client().call<whal::AbortUTask>({{name_}}, [](auto) {});
  }

 private:
  // Nothing to do until hal reports: sleep until woken (an hour is "until woken").
  static hal::Step waiting(hal::UTaskContext& ctx) { return hal::Step::running(ctx.loop.now() + 3600); }

  HalLink& link_;
  std::string short_;
  std::string name_;
  bool started_ = false;
  std::shared_ptr<ExecState> st_ = std::make_shared<ExecState>();
};

}  // namespace

void register_remote_hal_utasks(hal::UTaskRegistry& registry, HalLink& link) {
  hal::UTaskRegistry hal_side;
  utasks::register_hal_utasks(hal_side);
  for (auto info : hal_side.list()) {
    const std::string name = info.name;
    info.description = "(runs in hal) " + info.description;
    registry.add(std::move(info), [&link, name] { return std::make_unique<RemoteUTask>(link, name); });
  }
}

}  // namespace actionpool::pool::detail
