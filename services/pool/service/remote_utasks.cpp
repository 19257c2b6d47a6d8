#include "remote_utasks.hpp"

#include <memory>

#include "actionpool/proto/wire/pool.hpp"
#include "wire_ports.hpp"

namespace actionpool::pool::detail {

namespace wire = proto::wire;
namespace wpool = proto::wire::pool;
using proto::ErrorCode;
using proto::Value;
using proto::ValueType;

namespace {

std::optional<std::string> text_input(const hal::UTaskContext& ctx, const char* name) {
  auto it = ctx.inputs.find(name);
  if (it == ctx.inputs.end() || it->second.is_unknown()) return std::nullopt;
  return it->second.as_string();
}

// The reply of one request, kept for the next step (the loop wakes the uTask when it lands).
template <class R>
struct Pending {
  bool done = false;
  std::optional<proto::Result<R>> result;
};

runtime::Client* client_for(PoolDirectory& pools, const std::string& pool, std::string& why) {
  auto canonical = pools.canonical(pool);
  if (!canonical) {
    why = "the robot has no pool '" + pool + "'";
    return nullptr;
  }
  if (pools.down(*canonical)) {
    why = "pool '" + *canonical + "' is down";
    return nullptr;
  }
  runtime::Client* c = pools.client(*canonical);
  if (!c) why = "pool '" + *canonical + "' has no endpoint in the robot config";
  return c;
}

class AddRemoteAction final : public hal::UTask {
 public:
  explicit AddRemoteAction(PoolDirectory& pools) : pools_(pools) {}
  hal::Step start(hal::UTaskContext& ctx) override {
    auto pool = text_input(ctx, "pool");
    auto file = text_input(ctx, "filename");
    if (!pool || !file) return hal::Step::fail("AddRemoteAction needs parameters pool and filename");
    std::string why;
    runtime::Client* c = client_for(pools_, *pool, why);
    if (!c) return hal::Step::fail("AddRemoteAction: " + why);
    wpool::AddAction msg;
    msg.name = *file;
    if (auto it = ctx.inputs.find("priority"); it != ctx.inputs.end()) msg.priority = it->second.as_double();
    auto p = pending_ = std::make_shared<Pending<wire::ActionRef>>();
    auto wake = ctx.wake;
    c->call<wpool::AddAction>(msg, [p, wake](proto::Result<wire::ActionRef> r) {
      p->done = true;
      p->result = std::move(r);
      if (wake) wake();
    });
    pool_ = *pool;
    return hal::Step::running(ctx.loop.now() + 3600);
  }
  hal::Step step(hal::UTaskContext& ctx) override {
    if (!pending_->done) return hal::Step::running(ctx.loop.now() + 3600);
    const auto& r = *pending_->result;
    if (!r.ok()) {
      proto::Error e = r.error();
      e.message = "AddRemoteAction to pool '" + pool_ + "': " + e.message;
      return {hal::Step::Kind::Failed, 0, e};
    }
    ctx.outputs["actionID"] = Value(static_cast<std::int64_t>(r.value().action));
    ctx.outputs["taskID"] = Value(static_cast<std::int64_t>(r.value().task));
    return hal::Step::done();
  }

 private:
  PoolDirectory& pools_;
  std::string pool_;
  std::shared_ptr<Pending<wire::ActionRef>> pending_ = std::make_shared<Pending<wire::ActionRef>>();
};

class WaitRemote final : public hal::UTask {
 public:
  explicit WaitRemote(PoolDirectory& pools) : pools_(pools) {}
  hal::Step start(hal::UTaskContext& ctx) override {
    auto pool = text_input(ctx, "pool");
    auto task = ctx.inputs.find("taskID");
    if (!pool || task == ctx.inputs.end()) return hal::Step::fail("WaitRemote needs parameters pool and taskID");
    auto id = task->second.as_int();
    if (!id || *id < 1) return hal::Step::fail("WaitRemote: taskID must be a positive integer");
    pool_ = *pool;
    task_ = *id;
    if (auto it = ctx.inputs.find("pollInterval"); it != ctx.inputs.end())
      if (auto v = it->second.as_double(); v && *v > 0) interval_ = *v;
    return ask(ctx);
  }
  hal::Step step(hal::UTaskContext& ctx) override {
    if (paused_) return hal::Step::running(ctx.loop.now() + 3600);
    if (!pending_) return ask(ctx);  // the poll interval has passed
    if (!pending_->done) return hal::Step::running(ctx.loop.now() + 3600);
    auto r = std::move(*pending_->result);
    pending_.reset();
    if (!r.ok()) {
      proto::Error e = r.error();
      e.message = "WaitRemote on task " + std::to_string(task_) + " of pool '" + pool_ + "': " + e.message;
      return {hal::Step::Kind::Failed, 0, e};
    }
    const auto& t = r.value();
    if (t.status == "completed") {
      ctx.outputs["status"] = Value(t.status);
      return hal::Step::done();
    }
    if (t.status == "failed" || t.status == "removed") {
      std::string why = t.error ? ": " + t.error->message : "";
      return {hal::Step::Kind::Failed, 0,
              proto::Error{"WaitRemote: task " + std::to_string(task_) + " of pool '" + pool_ + "' " + t.status + why,
                           proto::Severity::Fatal, "pool " + pool_, ErrorCode::Failed}};
    }
    return hal::Step::running(ctx.loop.now() + interval_);  // then ask again
  }
  void pause(hal::UTaskContext&) override { paused_ = true; }
  void resume(hal::UTaskContext&) override { paused_ = false; }

 private:
  hal::Step ask(hal::UTaskContext& ctx) {
    std::string why;
    runtime::Client* c = client_for(pools_, pool_, why);
    if (!c) return {hal::Step::Kind::Failed, 0, proto::make_error(ErrorCode::Unavailable, "WaitRemote: " + why)};
    auto p = pending_ = std::make_shared<Pending<wpool::TaskInfo>>();
    auto wake = ctx.wake;
    c->call<wpool::GetTask>({{task_}}, [p, wake](proto::Result<wpool::TaskInfo> r) {
      p->done = true;
      p->result = std::move(r);
      if (wake) wake();
    });
    return hal::Step::running(ctx.loop.now() + 3600);
  }

  PoolDirectory& pools_;
  std::string pool_;
  proto::Id task_ = 0;
  double interval_ = 0.5;
  bool paused_ = false;
  std::shared_ptr<Pending<wpool::TaskInfo>> pending_;
};

}  // namespace

void register_remote_pool_utasks(hal::UTaskRegistry& registry, PoolDirectory& pools) {
  registry.add({"AddRemoteAction", "", "add an Action of the library to another pool as a single Action",
                {{"pool", ValueType::String, true, "the pool (its Resource name or an alias)"},
                 {"filename", ValueType::String, true, "Action file of the library"},
                 {"priority", ValueType::Double, false, "its priority there"}},
                {{"actionID", ValueType::Integer, false, "the Action's id in that pool"},
                 {"taskID", ValueType::Integer, false, "its placeholder Task there (for WaitRemote)"}}},
               [&pools] { return std::make_unique<AddRemoteAction>(pools); });
  registry.add({"WaitRemote", "", "wait until a Task of another pool has ended (completed: success)",
                {{"pool", ValueType::String, true, "the pool"},
                 {"taskID", ValueType::Integer, true, "the Task (AddRemoteAction's taskID)"},
                 {"pollInterval", ValueType::Double, false, "robot seconds between checks (0.5)"}},
                {{"status", ValueType::String, false, "completed"}}},
               [&pools] { return std::make_unique<WaitRemote>(pools); });
}

}  // namespace actionpool::pool::detail
