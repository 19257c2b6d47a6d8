#pragma once
// A top view of a world as a picture (`actionpool sim render`, docs): walls, wall segments
// (coloured, labelled, with an arrow on their textured side), the roadmap, named free locations,
// objects, humans at a given time and the robot. Map x to the right, y up; 1 m scale bar.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/sim/simulator.hpp"
#include "actionpool/sim/world.hpp"

namespace actionpool::sim {

// Bounds of the picture: any valid world renders in bounded memory (the scale shrinks until the
// world fits kMaxMapSidePx x kMaxMapSidePx), and labels show at most kMaxMapLabelChars bytes
// (then "...").
inline constexpr int kMinMapWidthPx = 100;
inline constexpr int kMaxMapSidePx = 8000;
inline constexpr std::size_t kMaxMapLabelChars = 80;

struct MapRenderOptions {
  int width_px = 900;                  // image width, clamped to [kMinMapWidthPx, kMaxMapSidePx]; height follows the world's aspect ratio
  bool labels = true;
  bool roadmap = true;
  double human_time = -1;              // draw humans where their scripts put them at this time; <0: at their start
  std::optional<hal::Pose2> robot;     // robot pose to draw, with
  double robot_radius = 0.23;
  std::vector<Vec2> path;              // a path being driven, drawn over the roadmap
  std::string title;
};

cv::Mat render_map(const World& world, const MapRenderOptions& options = {});

}  // namespace actionpool::sim
