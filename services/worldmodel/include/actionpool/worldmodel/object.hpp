#pragma once
// A world-model object (thesis Appendix A, Table A.2; SPEC §1.9). Poses are relative to the parent
// node (a tree rooted at the world, id 0; the robot is id 1); uncertainty is the first and second
// moment of each quantity. `world`, `version` and the picture flags are maintained by the library.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/hal/resource.hpp"
#include "actionpool/worldmodel/error.hpp"

namespace actionpool::worldmodel {

using Id = proto::Id;
using hal::kRobotId;
using hal::kWorldId;

// Table A.1. The dimensions each shape takes from size and shape_ratio * size are in x3d.cpp.
enum class Shape { Cube, Box, Ball, Cone, Plane, Cylinder };
std::optional<Shape> parse_shape(std::string_view name);
std::string_view to_string(Shape shape);

// Position and X-Y-Z Euler angles. Rotation R = Rz(g) * Ry(b) * Rx(a): about X (roll) first,
// then Y (pitch), then Z (yaw), all in the parent's frame; g is the heading.
struct Pose {
  double x = 0, y = 0, z = 0, a = 0, b = 0, g = 0;
};

// Table A.2 defaults: 99.9 means "not known"; the covariances start at zero.
struct PoseVariance {
  double x = 99.9, y = 99.9, z = 99.9, a = 99.9, b = 99.9, g = 99.9;
  double xy = 0, xz = 0, yz = 0;
};

// speedX, speedY, speedG of Table A.2 plus speed_z (ours), in the parent's frame.
struct Velocity {
  double x = 0, y = 0, z = 0, g = 0;
};

// Pose in the world frame with the position covariance (3x3, row-major) and angle variances.
struct WorldPose {
  Pose pose;
  std::array<double, 9> position_cov{};
  double var_a = 0, var_b = 0, var_g = 0;
};

struct Object {
  Id id = 0;                  // 0 on create = assign the next free id
  std::string name;           // empty on create = "object<id>"; not unique
  std::string cls = "object"; // human, wall_segment, object, place, ...
  Id node = kRobotId;         // parent (Table A.2 default: the robot)
  Pose place;
  PoseVariance place_var;
  std::string shape = "ball"; // cube, box, ball, cone, plane, cylinder
  double size = 0.5, size_var = 99.9;
  double shape_ratio = 0, shape_ratio_var = 99.9;
  std::optional<double> weight;
  double weight_var = 99.9;
  double colour = 0.5, colour_var = 99.9;  // hue in [0, 1]
  Velocity speed;
  double time = 0;            // last evidence [s since 1970]; 0 on create = the model's clock
  std::vector<std::string> associations;  // names of associated objects
  double existence = 0.95;    // probability of existence

  // Maintained by the world model; ignored when writing.
  std::int64_t version = 0;
  WorldPose world;
  bool has_pic_front = false, has_pic_back = false;
};

// What the world model keeps (db/README.md "Bounds"). Finite values beyond these would overflow
// later (a speed of 1e300 extrapolates to x = inf), so they are refused at the door.
inline constexpr Id kMaxExplicitId = 2147483647;       // explicit ids on create: 2 .. 2^31-1
inline constexpr double kMaxCoordinate = 1e9;          // |place|, |observed position| [m]
inline constexpr double kMaxSpeed = 1e4;               // |speed x/y/z| [m/s], |speed g| [rad/s]
inline constexpr double kMaxTime = 1e11;               // |time| [s since 1970] (about year 5100)
inline constexpr double kMaxMagnitude = 1e12;          // variances, size, weight, shape_ratio
inline constexpr std::size_t kMaxNameChars = 200;      // name; class 1..100; shape, associations
inline constexpr std::size_t kMaxClassChars = 100;

// Everything a stored object must satisfy; the message names the field (Table A.2 name).
// Text must be valid UTF-8 without NUL; lengths count characters.
Status validate(const Object& object);

}  // namespace actionpool::worldmodel
