#pragma once
// Pinhole rendering of textured planar patches (wall segments, human silhouettes, object
// pictures) as the simulated PTU camera sees them: each patch is warped by the homography that
// the camera pose and intrinsics induce on its plane. Pure functions; the Simulator turns its
// world and state into patches and a camera pose (SimCamera).
#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "actionpool/hal/camera_model.hpp"

namespace actionpool::sim {

// A planar patch in world coordinates. Corners in texture order: texture (0,0) -> c[0],
// (w,0) -> c[1], (w,h) -> c[2], (0,h) -> c[3]. Texture pixels with alpha 0 (CV_8UC4) are not drawn
// (silhouettes); CV_8UC3 textures are opaque.
struct TexturedQuad {
  std::array<Eigen::Vector3d, 4> corners;
  cv::Mat texture;
  int id = 0;  // world-model / world-file id, for tests and picking
};

struct CameraIntrinsics {
  int width = 640, height = 480;
  double hfov = 0.87;  // horizontal field of view [rad] at the current zoom
  double fx() const;   // focal length in pixels
};

// Camera pose: optical centre in world coordinates, and pan (yaw, about world z), tilt (pitch up
// positive). Camera axes: looking along +x of its yaw/pitch frame, image x to the right, y down.
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0, pitch = 0;
};

// The shared pinhole model (hal/camera_model.hpp: axes, focal length, OpenCV pixel centres).
hal::CameraModel camera_model(const CameraPose& pose, const CameraIntrinsics& k);

// 3x4 projection matrix K [R | t] mapping world points to pixels.
Eigen::Matrix<double, 3, 4> projection(const CameraPose& pose, const CameraIntrinsics& k);

// Homography from a quad's texture pixels to image pixels (for tests and for stitching), both in
// OpenCV pixel-centre coordinates: the texture's outer edges (-0.5 .. w-0.5) lie on the quad's
// edges, so cv::warpPerspective(texture, H) draws the quad.
cv::Matx33d texture_to_image(const TexturedQuad& quad, const CameraPose& pose, const CameraIntrinsics& k);

// Render quads front to back (painter's order by depth, nearest drawn last) over `background`
// (floor/ceiling shading). Patches behind the camera are clipped. Returns CV_8UC3.
// Each quad's polygon is clipped against the near plane and the image, then its texture (a pyramid
// level that matches the on-screen scale) is warped and alpha-composited inside that polygon.
cv::Mat render_view(const std::vector<TexturedQuad>& quads, const CameraPose& pose,
                    const CameraIntrinsics& k, const cv::Scalar& background = cv::Scalar(90, 90, 90));

// Procedural ground-truth wall texture with enough structure (multi-scale blobs, edges, corners,
// text-like marks) for SIFT and stitching to lock on; repeatable for a seed. CV_8UC3.
cv::Mat generate_wall_texture(unsigned seed, int width_px, int height_px);

// Human silhouette (CV_8UC4 with alpha) and a textured object picture, repeatable for a seed.
cv::Mat generate_silhouette(unsigned seed, int width_px, int height_px);
cv::Mat generate_object_picture(unsigned seed, int width_px, int height_px);

}  // namespace actionpool::sim
