#pragma once
// Thesis Fig. 7.13: where to stand and where to look to photograph a wall segment of size (w, h)
// with horizontal overlap i and vertical overlap j from distance d. Columns run from the wall's
// left end to its right end as seen from the front, one robot location L1..LN per column, and in
// each column the images are taken from the bottom up — the order of the figure's arrows.
#include <string>
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/hal/wall_plane.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::utasks {

struct WallShotParams {
  double overlap_h = 0.2;   // i: fraction of an image shared with its horizontal neighbour
  double overlap_v = 0.2;   // j: fraction shared with the image above / below
  double distance = 2.0;    // d: robot (pan axis) distance from the wall [m]
  double zoom = 1.0;
};

struct WallShot {
  int index = 0;            // 0-based, in taking order
  int column = 0, row = 0;  // row 0 = bottom
  hal::Pose2 location;      // where the robot stands: facing the wall
  hal::Vec3 centre{};       // the wall point at the image centre
  double pan = 0, tilt = 0; // PTU angles at `location` that look at `centre`
};

struct WallShots {
  int columns = 0, rows = 0;
  double image_width = 0;   // guaranteed footprint of one image on the wall [m] (horizontal)
  double image_fov_v = 0;   // vertical field of view [rad]
  std::vector<WallShot> shots;
  // "x y theta cx cy cz pan tilt; ..." one group per shot, for Actions and ELs that take text.
  std::string to_text() const;
};

// Errors (Recoverable) name the bad parameter: overlaps outside [0, 0.9], non-positive distance or zoom.
proto::Result<WallShots> compute_wall_shots(const hal::WallPlane& wall, const WallShotParams& params,
                                            const hal::CameraGeometry& camera);

}  // namespace actionpool::utasks
