#pragma once
// The simulated PTU camera (hal::Camera): turns the world — wall segments with their ground-truth
// textures, plain walls in grey, humans as silhouettes facing the camera, objects as textured
// patches on their front faces — and the current robot pose and PTU state into TexturedQuads and
// renders them with sim::render_view (camera_view.hpp).
#include <map>
#include <string>
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/sim/camera_view.hpp"
#include "actionpool/sim/simulator.hpp"

namespace actionpool::sim {

class SimCamera final : public hal::Camera {
 public:
  explicit SimCamera(const Simulator& sim, double texture_px_per_m = 160);
  hal::Image capture() override;

  // What capture() renders, for tests and the map view.
  std::vector<TexturedQuad> scene() const;
  CameraPose pose() const;
  CameraIntrinsics intrinsics() const;
  // Texture files that could not be read (the procedural texture was used instead).
  const std::vector<std::string>& texture_warnings() const { return warnings_; }
  // The ground-truth texture of a wall segment (tests compare stitched results with it).
  const cv::Mat& wall_texture(long segment_id) const;

 private:
  const Simulator& sim_;
  double px_per_m_;
  std::map<long, cv::Mat> wall_textures_, object_pictures_, silhouettes_;
  cv::Mat grey_;
  std::vector<std::string> warnings_;
};

}  // namespace actionpool::sim
