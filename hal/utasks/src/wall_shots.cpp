// ComputeWallShots (thesis Fig. 7.13) and the C++ function behind it.
#include "actionpool/utasks/wall_shots.hpp"

#include <cmath>
#include <sstream>

#include "hal_common.hpp"
#include "hal_registration.hpp"

namespace actionpool::utasks {

namespace {

// Evenly spread n centres of images of extent `image` over [lo, hi], the first and last flush
// with the ends; n is the fewest that keeps neighbours overlapping by at least `overlap`.
std::vector<double> spread(double lo, double hi, double image, double overlap) {
  const double span = hi - lo;
  if (span <= image) return {(lo + hi) / 2};
  const double step = image * (1 - overlap);
  const int n = static_cast<int>(std::ceil((span - image) / step - 1e-9)) + 1;
  std::vector<double> out;
  for (int k = 0; k < n; ++k) out.push_back(lo + image / 2 + k * (span - image) / (n - 1));
  return out;
}

}  // namespace

std::string WallShots::to_text() const {
  std::ostringstream s;
  s.precision(6);
  for (const auto& shot : shots) {
    if (shot.index) s << "; ";
    s << shot.location.x << ' ' << shot.location.y << ' ' << shot.location.theta << ' ' << shot.centre[0] << ' '
      << shot.centre[1] << ' ' << shot.centre[2] << ' ' << shot.pan << ' ' << shot.tilt;
  }
  return s.str();
}

proto::Result<WallShots> compute_wall_shots(const hal::WallPlane& wall, const WallShotParams& p,
                                            const hal::CameraGeometry& camera) {
  auto bad = [](std::string m) {
    return proto::Error{std::move(m), proto::Severity::Recoverable, {}, proto::ErrorCode::InvalidArgument};
  };
  if (!(p.overlap_h >= 0 && p.overlap_h <= 0.9)) return bad("overlapH must be in [0, 0.9]");
  if (!(p.overlap_v >= 0 && p.overlap_v <= 0.9)) return bad("overlapV must be in [0, 0.9]");
  if (!(p.distance > 0)) return bad("distance must be > 0");
  if (!(p.zoom > 0)) return bad("zoom must be > 0");
  if (!(wall.width > 0 && wall.height > 0)) return bad("the wall segment has no size");
  const double d = p.distance - camera.ptu_in_robot.x;  // the camera faces the wall from here
  if (!(d > 0.05)) return bad("distance must exceed the PTU's forward mounting offset");

  WallShots out;
  const double tan_h = std::tan(camera.hfov(p.zoom) / 2);
  const double tan_v = tan_h * camera.height / std::max(1, camera.width);
  out.image_fov_v = 2 * std::atan(tan_v);
  // A tilted view's narrowest horizontal footprint is at its lower edge, where the wall is
  // nearest along the optical axis: depth >= d cos(vfov/2) (the perspective the stitching undoes).
  out.image_width = 2 * d * std::cos(out.image_fov_v / 2) * tan_h;

  // The wall's edges are kept 2% of an image inside the outer images, not on their last pixel.
  const double margin_h = 0.02 * out.image_width, margin_v = 0.02 * out.image_fov_v;
  const std::vector<double> cols = spread(-margin_h, wall.width + margin_h, out.image_width, p.overlap_h);
  // Rows in elevation angle, so every image overlaps its neighbour by j of its field of view.
  const double bottom = wall.centre[2] - wall.height / 2, top = wall.centre[2] + wall.height / 2;
  const double h = camera.height_above_floor;
  const std::vector<double> tilts = spread(std::atan2(bottom - h, d) - margin_v, std::atan2(top - h, d) + margin_v,
                                           out.image_fov_v, p.overlap_v);
  out.columns = static_cast<int>(cols.size());
  out.rows = static_cast<int>(tilts.size());

  const hal::Vec3 n = wall.normal();
  for (int c = 0; c < out.columns; ++c) {
    const hal::Vec3 foot = wall.point(cols[static_cast<std::size_t>(c)], 0);
    hal::Pose2 at{foot[0] + p.distance * n[0], foot[1] + p.distance * n[1], std::remainder(wall.yaw + M_PI, 2 * M_PI)};
    for (int r = 0; r < out.rows; ++r) {
      WallShot s;
      s.index = c * out.rows + r;
      s.column = c;
      s.row = r;
      s.location = at;
      s.centre = {foot[0], foot[1], h + d * std::tan(tilts[static_cast<std::size_t>(r)])};
      utasks::hal_detail::look_at(camera, at, s.centre[0], s.centre[1], s.centre[2], &s.pan, &s.tilt);
      out.shots.push_back(s);
    }
  }
  return out;
}

namespace hal_detail {

namespace {

using hal::Step;

class ComputeWallShots final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    Params p(ctx, "ComputeWallShots");
    const auto id = p.require_integer("wallID");
    WallShotParams wp;
    wp.overlap_h = p.number_or("overlapH", wp.overlap_h);
    wp.overlap_v = p.number_or("overlapV", wp.overlap_v);
    wp.distance = p.number_or("distance", wp.distance);
    wp.zoom = p.number_or("zoom", wp.zoom);
    if (!p.ok()) return p.failure();
    hal::WorldAccess* world = ctx.robot.world();
    if (!world) return fatal("ComputeWallShots", "robot has no world model");
    const auto obj = world->object(*id);
    if (!obj)
      return Step::fail("ComputeWallShots: wallID " + std::to_string(*id) + " is not in the world model",
                        proto::Severity::Recoverable);
    const auto plane = hal::wall_plane(*obj);
    if (!plane)
      return Step::fail("ComputeWallShots: object " + std::to_string(*id) + " ('" + obj->name +
                            "') is not a plane with a size (shape '" + obj->shape + "')",
                        proto::Severity::Recoverable);
    const hal::CameraGeometry cam = ctx.robot.camera() ? ctx.robot.camera()->geometry() : hal::CameraGeometry{};
    auto result = compute_wall_shots(*plane, wp, cam);
    if (!result.ok()) return Step::fail("ComputeWallShots: " + result.error().message, result.error().severity);
    const auto& shots = result.value();
    ctx.outputs["count"] = static_cast<std::int64_t>(shots.shots.size());
    ctx.outputs["columns"] = shots.columns;
    ctx.outputs["rows"] = shots.rows;
    ctx.outputs["shots"] = shots.to_text();
    for (const auto& s : shots.shots) {
      const std::string k = "shot" + std::to_string(s.index + 1) + "_";
      ctx.outputs[k + "x"] = s.location.x;
      ctx.outputs[k + "y"] = s.location.y;
      ctx.outputs[k + "theta"] = s.location.theta;
      ctx.outputs[k + "cx"] = s.centre[0];
      ctx.outputs[k + "cy"] = s.centre[1];
      ctx.outputs[k + "cz"] = s.centre[2];
      ctx.outputs[k + "pan"] = s.pan;
      ctx.outputs[k + "tilt"] = s.tilt;
    }
    return Step::done();
  }
  Step step(hal::UTaskContext&) override { return Step::done(); }
};

}  // namespace

void register_compute_wall_shots(hal::UTaskRegistry& registry) {
  using proto::ValueType;
  registry.add({"ComputeWallShots",
                "",
                "thesis Fig. 7.13: robot locations and image centres that cover a wall segment, left to right, bottom up",
                {{"wallID", ValueType::Integer, true, "world-model id of the wall segment (shape plane)"},
                 {"overlapH", ValueType::Double, false, "i: horizontal overlap of neighbouring images (default 0.2)"},
                 {"overlapV", ValueType::Double, false, "j: vertical overlap (default 0.2)"},
                 {"distance", ValueType::Double, false, "d: robot distance from the wall [m] (default 2)"},
                 {"zoom", ValueType::Double, false, "zoom for the shots (default 1)"}},
                {{"count", ValueType::Integer, false, "number of images N"},
                 {"columns", ValueType::Integer, false, "robot locations"},
                 {"rows", ValueType::Integer, false, "images per location"},
                 {"shots", ValueType::String, false, "\"x y theta cx cy cz pan tilt; ...\" in taking order"},
                 {"shot<k>_x", ValueType::Double, false,
                  "per shot k = 1..N: _x _y _theta (location), _cx _cy _cz (image centre), _pan _tilt"}}},
               [] { return std::make_unique<ComputeWallShots>(); });
}

}  // namespace hal_detail

}  // namespace actionpool::utasks
