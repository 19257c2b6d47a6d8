#pragma once
// The pool's view of hal (private to the pool service): a client for hal's requests, the
// "hal.exec" stream replicated by the Clone pattern so every reservation and uTask execution this
// pool started learns its end even across a lost event, and the latest Resource states of
// "hal.resource". On it: the Resource proxy the engine reserves through, and the uTask proxies
// the interpreter runs hardware uTasks with. Loop thread only.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "actionpool/hal/resource.hpp"
#include "actionpool/hal/robot.hpp"
#include "actionpool/hal/utask.hpp"
#include "actionpool/proto/wire/hal.hpp"
#include "actionpool/runtime/client.hpp"
#include "actionpool/runtime/log.hpp"
#include "actionpool/runtime/subscription.hpp"

namespace actionpool::pool::detail {

namespace whal = proto::wire::hal;

class HalLink {
 public:
  HalLink(runtime::Loop& loop, const std::string& client_name, const std::string& requests, const std::string& events,
          double timeout, int retries, const runtime::Log& log);
  ~HalLink();

  runtime::Client& client() { return *client_; }
  runtime::Loop& loop() { return loop_; }
  const runtime::Log& log() const { return log_; }
  // A name for the next reservation or execution this pool starts: unique across its restarts.
  std::string next_name(char kind);

  // Called with every phase of the named reservation / execution until unwatched.
  void watch_reservation(const std::string& name, std::function<void(const whal::ReservationInfo&)> fn);
  void watch_utask(const std::string& name, std::function<void(const whal::UTaskInfo&)> fn);
  void unwatch(const std::string& name);

  std::optional<hal::ResourceState> state(const std::string& resource) const;
  bool synced() const;

  struct ExecReplica;
  struct StateReplica;

 private:
  void on_reservation(const whal::ReservationInfo& info);
  void on_utask(const whal::UTaskInfo& info);

  runtime::Loop& loop_;
  const runtime::Log& log_;
  std::string prefix_;
  std::uint64_t counter_ = 0;
  std::unique_ptr<runtime::Client> client_;
  std::map<std::string, std::function<void(const whal::ReservationInfo&)>> reservations_;
  std::map<std::string, std::function<void(const whal::UTaskInfo&)>> utasks_;
  std::map<std::string, hal::ResourceState> states_;
  std::unique_ptr<ExecReplica> exec_replica_;
  std::unique_ptr<StateReplica> state_replica_;
  std::unique_ptr<runtime::Subscription> exec_sub_, state_sub_;
};

// The pool's Resource: state as hal streams it, reservations through hal, estimates from a local
// estimator (the same real-time layer over the robot's map) so a selection costs no round trip.
class RemoteResource final : public hal::Resource {
 public:
  // estimator may be null: then estimates are 0 s (reachable) until a driver offers one here.
  RemoteResource(HalLink& link, std::string name, const hal::Resource* estimator);
  std::string name() const override { return name_; }
  hal::ResourceState state() const override;
  std::unique_ptr<hal::Reservation> reserve(const hal::Target& target, hal::ReserveDone done) override;
  hal::Estimate estimate(const hal::ResourceState& from, const hal::Target& target) const override;
  void estimate_batch(const hal::ResourceState& from, std::span<const hal::Target* const> targets,
                      std::span<hal::Estimate> out) const override;

 private:
  HalLink& link_;
  std::string name_;
  const hal::Resource* estimator_;
};

// Registers every uTask of hal's library (hal/utasks register_hal_utasks) as a proxy that runs it
// in hal over the wire.
void register_remote_hal_utasks(hal::UTaskRegistry& registry, HalLink& link);

// The robot as the pool's interpreter sees it: its one Resource (under its name and aliases);
// the devices live in hal.
class PoolRobot final : public hal::Robot {
 public:
  PoolRobot(std::string name, hal::Resource& resource, std::vector<std::string> aliases)
      : name_(std::move(name)), resource_(resource), aliases_(std::move(aliases)) {}
  std::string name() const override { return name_; }
  hal::Resource* resource(std::string_view name) override {
    if (name == resource_.name()) return &resource_;
    for (const auto& a : aliases_)
      if (a == name) return &resource_;
    return nullptr;
  }
  hal::Localization* localization() override { return nullptr; }
  hal::Laser* laser() override { return nullptr; }
  hal::Camera* camera() override { return nullptr; }
  hal::Bumper* bumper() override { return nullptr; }
  hal::Speaker* speaker() override { return nullptr; }
  hal::WorldAccess* world() override { return nullptr; }

 private:
  std::string name_;
  hal::Resource& resource_;
  std::vector<std::string> aliases_;
};

}  // namespace actionpool::pool::detail
