#pragma once
// The simulator's ground truth (SPEC §6): a 2D line map of walls, wall segments that carry
// textures the camera can see, objects with pictures, a roadmap, named free locations and
// scripted humans with two legs each. Loaded from and saved to a world file (hal/sim/WORLD.md);
// load errors name file:line. Ids are world-model ids: unique over wall segments, objects,
// places and humans, and never 0 (the world) or 1 (the robot).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/xml.hpp"
#include "actionpool/rtl/line_map.hpp"
#include "actionpool/rtl/roadmap.hpp"

namespace actionpool::sim {

using rtl::Vec2;

// A plain wall of the line map: an obstacle the camera sees as untextured grey.
struct Wall {
  Vec2 a, b;
  double height = 2.5;
};

// A wall segment with a ground-truth texture (thesis §7.2.2): also an obstacle. The textured front
// faces the RIGHT of a→b: seen from the front, `a` is the left end and the texture's (0,0) is the
// top-left corner above `a` (hal::wall_plane_between(a, b, bottom, top) gives the plane).
struct WallSegment {
  long id = 0;
  std::string name;
  Vec2 a, b;
  double bottom = 0.0, top = 2.5;  // height above the floor [m]
  unsigned texture_seed = 1;       // procedural texture (camera_view.hpp) unless texture_file is set
  std::string texture_file;        // image file, relative to the world file's folder
  double width() const { return rtl::distance(a, b); }
  double height() const { return top - bottom; }
};

// An object with a picture: drawn by the camera as a textured patch facing `yaw`; an obstacle for
// the laser and bumper when `obstacle` (a table, a stove), not when it is small (a cup on a table).
struct WorldObject {
  long id = 0;
  std::string name;
  std::string cls = "object";   // world-model class: object, drink, appliance, ...
  std::string shape = "box";    // world-model shape
  double x = 0, y = 0, z = 0, yaw = 0;       // centre of the footprint; z = bottom above floor
  double width = 0.3, depth = 0.3, height = 0.3;
  unsigned picture_seed = 1;
  std::string picture_file;     // relative to the world file's folder
  bool obstacle = false;
};

// A named free location (thesis §7.2.1: "ten predefined free locations").
struct Place {
  long id = 0;
  std::string name;
  double x = 0, y = 0, theta = 0;
};

struct HumanWaypoint {
  Vec2 p;
  double speed = 1.0;  // walking speed towards this waypoint [m/s]
  double pause = 0.0;  // standing still after arriving [s]
};

// A scripted human: appears at the first waypoint at `start_time`, walks the waypoints in order
// (forever if `loop`), and leaves the world after the last one unless `stay`.
struct HumanScript {
  long id = 0;
  std::string name;
  double start_time = 0;
  double leg_radius = 0.06;   // [m]
  double leg_spacing = 0.25;  // centre-to-centre distance between the legs [m]
  double height = 1.75;       // for the camera silhouette [m]
  double width = 0.5;         // shoulder width for the silhouette [m]
  unsigned picture_seed = 1;
  bool loop = false;
  bool stay = true;           // stay at the last waypoint (true) or vanish (false)
  std::vector<HumanWaypoint> waypoints;
};

struct World {
  std::string name;
  std::filesystem::path folder;  // texture/picture files are relative to it
  std::vector<Wall> walls;
  std::vector<WallSegment> wall_segments;
  std::vector<WorldObject> objects;
  std::vector<Place> places;
  rtl::Roadmap roadmap;
  std::vector<HumanScript> humans;

  // Every obstacle line: walls, wall segments and the footprints of obstacle objects.
  std::vector<rtl::Segment> obstacle_segments() const;
  // Walls and wall segments only (the map the planner gets; objects are not in the map).
  rtl::LineMap line_map(double grid_radius = 0.5) const;
  const Place* place(std::string_view name) const;
  const WallSegment* wall_segment(long id) const;
  const WorldObject* object(long id) const;
};

// Corners of an object's footprint, counter-clockwise.
std::vector<Vec2> footprint(const WorldObject& o);

// A world file larger than this is refused unread (hal/sim/WORLD.md).
inline constexpr std::size_t kMaxWorldFileBytes = 16u * 1024u * 1024u;

// Load a world file (a regular file of at most kMaxWorldFileBytes); errors name file:line and
// what is wrong, warnings list unknown tags and attributes. Semantic checks: unique non-reserved
// ids, edges between existing nodes, humans with at least one waypoint, positive sizes.
proto::Loaded<World> load_world(const std::filesystem::path& file);
proto::Loaded<World> parse_world(std::string_view xml, const std::string& file_label = "<string>",
                                 const std::filesystem::path& folder = {});
// Write a world in the same format (load(save(w)) == w up to floating-point printing).
std::string world_to_xml(const World& world);
proto::Status save_world(const World& world, const std::filesystem::path& file);

}  // namespace actionpool::sim
