#pragma once
// hal::WorldAccess over the world model, for uTasks and resources: objects in world coordinates
// extrapolated to now, and camera images stored as object textures (encoded as JPEG). Calls are
// serialised over one connection, so any thread may use it.
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "actionpool/hal/robot.hpp"
#include "actionpool/worldmodel/world_model.hpp"

namespace actionpool::worldmodel {

class WorldModelAccess final : public hal::WorldAccess {
 public:
  // `now` gives robot time for extrapolation (the model's clock if empty).
  static Result<std::unique_ptr<WorldModelAccess>> open(const std::string& url, WorldModel::Options options = {});
  explicit WorldModelAccess(WorldModel model);

  std::optional<hal::ObjectInfo> object(Id id) const override;
  std::vector<hal::ObjectInfo> by_class(std::string_view cls) const override;
  proto::Status store_texture(Id id, const hal::Image& image, bool front = true) override;

  // Extrapolated to now; the variances grow with the model's process and heading noise.
  static hal::ObjectInfo info(const Object& object, double now, const WorldModel::Options& noise = {});

 private:
  mutable std::mutex mutex_;
  mutable WorldModel model_;
};

// BGR pixels -> JPEG within max_bytes (quality is lowered, then the image halved, until it fits).
Result<std::vector<std::uint8_t>> encode_jpeg(const hal::Image& image, std::size_t max_bytes = kMaxPictureBytes);

}  // namespace actionpool::worldmodel
