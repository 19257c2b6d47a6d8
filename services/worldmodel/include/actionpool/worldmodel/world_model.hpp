#pragma once
// The world model (thesis §5.4, §6.2.1, Appendix A; SPEC §1.9) on PostgreSQL: objects in a tree,
// queries in world coordinates, pictures, fused observations and change events. One WorldModel
// is one database connection: use it from one thread at a time (one per thread, libpqxx rule).
// Every write commits durably unless the call says otherwise.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/worldmodel/change.hpp"
#include "actionpool/worldmodel/database.hpp"
#include "actionpool/worldmodel/error.hpp"
#include "actionpool/worldmodel/frames.hpp"
#include "actionpool/worldmodel/object.hpp"
#include "actionpool/worldmodel/observation.hpp"
#include "actionpool/worldmodel/picture.hpp"

namespace actionpool::worldmodel {

// What an observation batch did: the objects it changed and the observations it refused.
struct BatchResult {
  std::size_t applied = 0;
  std::vector<std::pair<std::size_t, Error>> rejected;  // index in the batch, why
  // Of the rejected: older than the object's last evidence while the model has process noise
  // (ErrorCode::Conflict, "out of order"); see observe().
  std::size_t out_of_order = 0;
};

// Query and archive defaults (issue 14, point 6).
inline constexpr double kDefaultMinExistence = 0.5;  // near(), by_class(): more likely there than not
inline constexpr double kArchiveExistence = 0.01;    // archive(): about ten misses in a row
inline constexpr double kArchiveAge = 60;            // archive(): [s] without evidence
inline constexpr double kMaxNearRadius = 1e100;      // [m] covers any world; keeps r² finite

enum class RemoveMode {
  Refuse,   // an object with children is not removed
  Subtree,  // remove the object and everything below it
};

class WorldModel {
 public:
  struct Options {
    // Seconds since 1970 for "now" (object time on create, extrapolation); the system clock if
    // empty. Simulations pass the robot Clock.
    std::function<double()> clock;
    std::size_t max_picture_bytes = kMaxPictureBytes;
    // The constant-velocity model's process noise: how fast the variances of an estimate grow
    // with its age, when an observation brings it to its own time and when a reader extrapolates
    // (WorldModelAccess). 0 (the default) says the world is static between observations.
    // Velocities are not estimated here: an observation's velocity replaces the stored one, so
    // only agents that track motion (the human tracker) set one; without, the object stands.
    double process_noise = 0;     // [m²/s] position variance, per axis
    double heading_noise = 0;     // [rad²/s] heading (g) variance
    double existence_floor = 1e-3;
    bool migrate = true;          // apply db/migrations on open (idempotent)
    // Change records kept for readers that fall behind; older ones are pruned as writes go on
    // (a reader further behind gets Conflict and takes a snapshot). 0 keeps everything.
    std::int64_t keep_changes = 200000;
    // Every call fails with Unavailable after these instead of hanging (db/README.md).
    DatabaseTimeouts timeouts;
  };

  // Connects (postgresql:// URL or key=value string) and brings the schema up to date.
  static Result<WorldModel> open(const std::string& url, Options options);
  static Result<WorldModel> open(const std::string& url) { return open(url, Options{}); }

  WorldModel(WorldModel&&) noexcept;
  WorldModel& operator=(WorldModel&&) noexcept;
  ~WorldModel();

  // ---- objects --------------------------------------------------------------------------------
  // Creates the object under its parent; returns it as stored (id, version, world pose).
  Result<Object> create(const Object& object);
  // Creates many in one transaction (e.g. loading a world): all or none. A parent may be an
  // earlier object of the same batch (give it an explicit id).
  Result<std::vector<Object>> create_all(std::span<const Object> objects);
  Result<Object> get(Id id);
  // Atomic read-modify-write: `edit` sees the stored object and changes it; the result is
  // validated and written with the world frame of it and its subtree. Changing id is refused.
  Result<Object> update(Id id, const std::function<void(Object&)>& edit);
  // Moves the object under another parent; keep_world_pose recomputes the local pose so the
  // object stays where it is in the world (e.g. the robot picks something up).
  Result<Object> reparent(Id id, Id new_parent, bool keep_world_pose = true);
  Status remove(Id id, RemoveMode mode = RemoveMode::Refuse);

  // ---- queries (world coordinates) -----------------------------------------------------------
  Result<std::vector<Object>> by_name(std::string_view name);
  // Objects of a class that exist with probability at least min_existence (see near()).
  Result<std::vector<Object>> by_class(std::string_view cls, double min_existence = kDefaultMinExistence);
  Result<std::vector<Object>> children(Id id);
  // Objects whose world position is within `radius` of `point`, nearest first; optionally of
  // one class. Index-backed (GiST on the maintained world position). The world (id 0) is the
  // frame, not a thing at the origin: never in the result. Only objects that exist with
  // probability at least min_existence (default 0.5: more likely there than not) are answers;
  // 0 gives every stored object. A radius beyond kMaxNearRadius is taken as kMaxNearRadius.
  Result<std::vector<Object>> near(const Point3& point, double radius, std::string_view cls = {},
                                   double min_existence = kDefaultMinExistence);
  // Moves long-gone objects out of the model into the objects_archive table: existence at most
  // max_existence, no evidence for min_age seconds (model clock), no children. Each leaves a
  // Deleted change. Returns how many were archived. The model does not call it by itself: the
  // process that owns the world model calls it now and then (e.g. every few seconds).
  Result<std::size_t> archive(double max_existence = kArchiveExistence, double min_age = kArchiveAge);
  Result<std::int64_t> count();

  // ---- pictures (textures) ------------------------------------------------------------------
  Status set_picture(Id id, PictureSide side, std::span<const std::uint8_t> bytes);
  Status clear_picture(Id id, PictureSide side);
  Result<Picture> picture(Id id, PictureSide side);

  // ---- observations ---------------------------------------------------------------------------
  // Fuses one observation (see observation.hpp) and commits durably.
  Result<Object> observe(const Observation& observation);
  // Fuses many in one transaction, in order: each observation sees the objects (frames too) as
  // the ones before it in the batch left them, so a batch gives exactly the result of its
  // observations applied one by one. An observation older than the object's last evidence is
  // brought forward with the object's velocity when process_noise is 0 (exact for that model);
  // with process noise it is refused as out of order (counted in BatchResult::out_of_order).
  // Observations that are invalid or name an unknown object are refused one by one (the rest
  // is applied). durable = false commits without waiting for the
  // WAL flush: a crash may lose the last few hundred milliseconds of observations, never
  // consistency. Operator edits, statistics and the log always commit durably.
  Result<BatchResult> observe(std::span<const Observation> batch, bool durable = true);

  // ---- change events and snapshot ------------------------------------------------------------
  Result<std::int64_t> sequence();  // the last change's sequence number
  Result<std::vector<Change>> changes_since(std::int64_t after_seq, std::size_t limit = 10000);
  Result<Snapshot> snapshot(bool with_pictures = false);
  // Drops change records up to and including seq (readers behind it must take a snapshot).
  Status prune_changes(std::int64_t up_to_seq);

  double now() const;
  const Options& options() const;

 private:
  struct Impl;
  explicit WorldModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actionpool::worldmodel
