#pragma once
// An in-memory world model for simulator-only runs and tests (the PostgreSQL world model replaces
// it in the stack): seeded from the world file — wall segments (class wall_segment, shape plane,
// hal/wall_plane.hpp convention), objects, places — plus the humans as class human and the robot
// (id 1) read live from the simulator's ground truth. Stored textures are kept in memory.
#include <map>
#include <mutex>

#include "actionpool/hal/robot.hpp"
#include "actionpool/sim/simulator.hpp"

namespace actionpool::sim {

class SimWorldAccess final : public hal::WorldAccess {
 public:
  explicit SimWorldAccess(const Simulator& sim);

  std::optional<hal::ObjectInfo> object(hal::Id id) const override;
  std::vector<hal::ObjectInfo> by_class(std::string_view cls) const override;
  proto::Status store_texture(hal::Id id, const hal::Image& image, bool front = true) override;

  // Operators / tests: add or move an object (id must not be 0, 1 or a human's).
  void put(const hal::ObjectInfo& info);
  std::optional<hal::Image> texture(hal::Id id, bool front = true) const;
  std::size_t texture_count() const;

 private:
  const Simulator& sim_;
  std::map<hal::Id, hal::ObjectInfo> objects_;  // static part: segments, objects, places
  mutable std::mutex mu_;
  std::map<std::pair<hal::Id, bool>, hal::Image> textures_;
  std::optional<hal::ObjectInfo> human(hal::Id id) const;
  hal::ObjectInfo robot() const;
};

}  // namespace actionpool::sim
