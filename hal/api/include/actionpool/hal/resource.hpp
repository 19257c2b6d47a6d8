#pragma once
// A Resource (thesis §5.1, SPEC §1.1): a part of the robot that occupies space and is in one state
// at a time. Exactly three operations, so one Action pool implementation serves every resource:
// state(), reserve() (the context switch) and estimate() (its expected cost, without moving).
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "actionpool/proto/model.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::hal {

using proto::Id;

inline constexpr Id kWorldId = 0;
inline constexpr Id kRobotId = 1;

// Current state: base = (x, y, theta) in the map; ptu = (pan, tilt, zoom). Variances per axis.
struct ResourceState {
  std::vector<double> pose;
  std::vector<double> variance;
  double stamp = 0;
};

// Where an Action wants the resource: an explicit pose with tolerances, or a world-model object
// whose pose is looked up at estimation / reservation time (so a moving target is followed).
struct Target {
  std::optional<Id> object_id;
  std::vector<double> location;
  std::vector<double> sigma;
  // objectID="1" is the robot itself: pure computation, no reservation needed.
  bool is_self() const { return object_id && *object_id == kRobotId; }
};

// Expected reservation time and its variance (thesis: t_r, v_r).
struct Estimate {
  double time = 0;
  double variance = 0;
  bool reachable = true;  // false: no path / outside limits; time is then meaningless
};

// World pose of an object as the world model knows it now (already extrapolated by the reader).
struct ObjectPose {
  double x = 0, y = 0, z = 0, yaw = 0;
  double var_x = 0, var_y = 0, var_z = 0;
  double stamp = 0;
};

// How resources resolve object targets. The world-model client implements it; tests use a map.
class ObjectLocator {
 public:
  virtual ~ObjectLocator() = default;
  virtual std::optional<ObjectPose> locate(Id object) const = 0;
};

// A reservation in progress. cancel() stops the motion; after it returns, the completion callback
// is never called. pause() holds the resource in a safe state, resume() continues.
class Reservation {
 public:
  virtual ~Reservation() = default;
  virtual void cancel() = 0;
  virtual void pause() {}
  virtual void resume() {}
};

// Called once, on the loop thread: ok() = reached within sigma, else why not.
using ReserveDone = std::function<void(proto::Status)>;

class Resource {
 public:
  virtual ~Resource() = default;
  virtual std::string name() const = 0;
  virtual ResourceState state() const = 0;
  virtual std::unique_ptr<Reservation> reserve(const Target& target, ReserveDone done) = 0;
  virtual Estimate estimate(const ResourceState& from, const Target& target) const = 0;
  // Selection asks for every Action at once; resources with an expensive estimate (the base's
  // roadmap planner) override this to share work (one single-source search per selection).
  virtual void estimate_batch(const ResourceState& from, std::span<const Target* const> targets,
                              std::span<Estimate> out) const {
    for (std::size_t i = 0; i < targets.size() && i < out.size(); ++i) out[i] = estimate(from, *targets[i]);
  }
};

}  // namespace actionpool::hal
