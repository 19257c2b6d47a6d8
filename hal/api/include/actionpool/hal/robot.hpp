#pragma once
// A robot as uTasks see it: its resources and devices by role, and the slice of the world model
// they use. The simulator driver and hardware drivers implement it; absent devices return nullptr.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/hal/image_store.hpp"
#include "actionpool/hal/resource.hpp"
#include "actionpool/hal/sensors.hpp"

namespace actionpool::hal {

// What a uTask may read of a world-model object (thesis Table A.2, the fields uTasks need).
struct ObjectInfo {
  Id id = 0;
  std::string name;
  std::string cls;              // human, wall_segment, object, place, ...
  ObjectPose pose;              // world frame
  std::string shape;            // cube, box, ball, cone, plane, cylinder
  double size = 0, shape_ratio = 0;
  double existence = 0;
};

// The world model as the HAL and uTasks use it. Implemented over the world-model client.
class WorldAccess : public ObjectLocator {
 public:
  virtual std::optional<ObjectInfo> object(Id id) const = 0;
  virtual std::vector<ObjectInfo> by_class(std::string_view cls) const = 0;
  // Store a picture as the object's front (or back) texture.
  virtual proto::Status store_texture(Id id, const Image& image, bool front = true) = 0;
  std::optional<ObjectPose> locate(Id id) const override {
    auto o = object(id);
    if (!o) return std::nullopt;
    return o->pose;
  }
};

class Robot {
 public:
  virtual ~Robot() = default;
  virtual std::string name() const = 0;
  virtual Resource* resource(std::string_view name) = 0;  // "base", "ptu"; aliases like "PS" allowed
  virtual Localization* localization() = 0;
  virtual Laser* laser() = 0;
  virtual Camera* camera() = 0;
  virtual Bumper* bumper() = 0;
  virtual Speaker* speaker() = 0;
  virtual WorldAccess* world() = 0;
  // Images the uTasks of this robot share by handle (TakeImage -> StitchImages / StoreTexture).
  virtual ImageStore& images() { return images_; }

 private:
  ImageStore images_;
};

}  // namespace actionpool::hal
