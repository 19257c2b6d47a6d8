#pragma once
// Perspective-compensated stitching (thesis Fig. 7.13: "the distortion caused by the perspective
// is compensated for in the image-stitching process"): every image is rectified onto the wall
// plane by the homography its camera pose induces (hal/camera_model.hpp), and the rectified views
// are blended with weights that fall off towards each image's border (feathering), so seams fade.
#include <array>
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/hal/wall_plane.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::utasks {

struct StitchParams {
  double pixels_per_metre = 0;  // texture resolution; 0 = from the images (their finest view of the wall)
  double max_pixels_per_metre = 400;
  // Experimental, off by default: refine each rectified image's placement by phase correlation
  // with the mosaic so far (the robot's pose estimate is a few centimetres off), then move the
  // mosaic to the mean of the corrections. On the simulator with its default localisation error it
  // did not yet beat geometry-only stitching (NCC 0.59 vs 0.64), so it is not the default.
  bool register_overlaps = false;
  double max_correction = 0.10;  // [m] larger disagreements are not trusted
};

struct StitchResult {
  hal::Image texture;           // width x height = wall size x resolution; uncovered pixels black
  double pixels_per_metre = 0;
  double coverage = 0;          // fraction of the wall seen by at least one image
  int images_used = 0;          // images that saw some of the wall
};

// Incremental form, so a uTask can spread the work over loop turns (one image per step).
class WallStitcher {
 public:
  WallStitcher(const hal::WallPlane& wall, double pixels_per_metre, const StitchParams& params = {});
  // Add one image; false if it does not see the wall at all.
  bool add(const hal::Image& image);
  StitchResult result() const;
  // Corrections applied by registration, one per image added [texture pixels].
  const std::vector<std::array<double, 2>>& corrections() const { return corrections_; }

 private:
  hal::WallPlane wall_;
  double ppm_;
  StitchParams params_;
  int width_, height_, used_ = 0;
  std::vector<float> sum_;     // weighted BGR
  std::vector<float> weight_;
  std::vector<std::array<double, 2>> corrections_;
};

// Resolution at which `image` sees the wall around its centre [px/m]; 0 if it does not see it.
double wall_resolution(const hal::WallPlane& wall, const hal::Image& image);

proto::Result<StitchResult> stitch_wall(const hal::WallPlane& wall, const std::vector<const hal::Image*>& images,
                                        const StitchParams& params = {});

}  // namespace actionpool::utasks
