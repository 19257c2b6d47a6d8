#include "actionpool/sim/camera_view.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace actionpool::sim {

namespace {

constexpr double kNear = 0.01;  // near clipping plane [m]

hal::Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Sutherland–Hodgman: keep the part of a polygon where inside(p) >= 0; `cut` returns the point on
// edge (a, b) where the boundary is crossed.
template <class P, class Inside>
std::vector<P> clip(const std::vector<P>& poly, Inside inside) {
  std::vector<P> out;
  if (poly.empty()) return out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P& a = poly[i];
    const P& b = poly[(i + 1) % poly.size()];
    const double da = inside(a), db = inside(b);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out.push_back(a + (b - a) * t);
    }
  }
  return out;
}

// Homography taking texture pixel centres to points of the quad's plane in a 2D basis
// (origin c0, axes e1, e2), exact for any planar convex quad (affine for parallelograms).
struct PlaneFrame {
  Eigen::Vector3d origin, e1, e2;
};

PlaneFrame plane_frame(const TexturedQuad& q) {
  PlaneFrame f;
  f.origin = q.corners[0];
  f.e1 = (q.corners[1] - q.corners[0]).normalized();
  Eigen::Vector3d side = q.corners[3] - q.corners[0];
  f.e2 = (side - side.dot(f.e1) * f.e1).normalized();
  return f;
}

cv::Mat to_premultiplied_bgra(const cv::Mat& tex) {
  cv::Mat out;
  if (tex.type() == CV_8UC3) {
    cv::cvtColor(tex, out, cv::COLOR_BGR2BGRA);
    return out;
  }
  if (tex.type() == CV_8UC1) {
    cv::cvtColor(tex, out, cv::COLOR_GRAY2BGRA);
    return out;
  }
  out = tex.clone();
  // Premultiplied alpha, so the bilinear warp does not bleed the colour of transparent pixels.
  for (int r = 0; r < out.rows; ++r) {
    auto* p = out.ptr<cv::Vec4b>(r);
    for (int c = 0; c < out.cols; ++c) {
      const int a = p[c][3];
      for (int ch = 0; ch < 3; ++ch) p[c][ch] = static_cast<uchar>((p[c][ch] * a + 127) / 255);
    }
  }
  return out;
}

// Texture pixels per image pixel at image point (u, v) for homography H (texture -> image).
double texture_scale_at(const cv::Matx33d& h_inv, double u, double v) {
  auto map = [&](double x, double y) {
    const cv::Vec3d p = h_inv * cv::Vec3d(x, y, 1.0);
    return cv::Point2d(p[0] / p[2], p[1] / p[2]);
  };
  const cv::Point2d c = map(u, v), du = map(u + 1, v) - c, dv = map(u, v + 1) - c;
  return std::sqrt(std::abs(du.x * dv.y - du.y * dv.x));
}

void shade_background(cv::Mat& img, const CameraPose& pose, const CameraIntrinsics& k, const cv::Scalar& bg) {
  const hal::CameraModel m = camera_model(pose, k);
  // Rows above the horizon are ceiling (lighter), below it floor (darker): thesis-era corridors.
  const double horizon = m.cy() + m.fx() * std::tan(pose.pitch);
  const cv::Scalar ceiling = bg + cv::Scalar(25, 25, 25), floor = bg - cv::Scalar(20, 20, 20);
  const int split = std::clamp(static_cast<int>(std::lround(horizon)), 0, img.rows);
  img.rowRange(0, split).setTo(ceiling);
  img.rowRange(split, img.rows).setTo(floor);
}

}  // namespace

double CameraIntrinsics::fx() const {
  hal::CameraModel m;
  m.width = width;
  m.height = height;
  m.hfov = hfov;
  return m.fx();
}

hal::CameraModel camera_model(const CameraPose& pose, const CameraIntrinsics& k) {
  hal::CameraModel m;
  m.position = vec3(pose.position);
  m.yaw = pose.yaw;
  m.pitch = pose.pitch;
  m.width = k.width;
  m.height = k.height;
  m.hfov = k.hfov;
  return m;
}

Eigen::Matrix<double, 3, 4> projection(const CameraPose& pose, const CameraIntrinsics& k) {
  const auto p = camera_model(pose, k).projection();
  Eigen::Matrix<double, 3, 4> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = p[static_cast<std::size_t>(4 * r + c)];
  return out;
}

cv::Matx33d texture_to_image(const TexturedQuad& quad, const CameraPose& pose, const CameraIntrinsics& k) {
  const double w = quad.texture.cols, h = quad.texture.rows;
  const PlaneFrame f = plane_frame(quad);
  // Texture pixel centres -> plane coordinates: the texture's outer edges sit on the quad's edges.
  std::array<cv::Point2f, 4> tex{cv::Point2f(-0.5f, -0.5f), cv::Point2f(static_cast<float>(w - 0.5), -0.5f),
                                 cv::Point2f(static_cast<float>(w - 0.5), static_cast<float>(h - 0.5)),
                                 cv::Point2f(-0.5f, static_cast<float>(h - 0.5))};
  std::array<cv::Point2f, 4> plane;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d d = quad.corners[i] - f.origin;
    plane[i] = cv::Point2f(static_cast<float>(d.dot(f.e1)), static_cast<float>(d.dot(f.e2)));
  }
  const cv::Matx33d tex_to_plane(cv::getPerspectiveTransform(tex.data(), plane.data()));
  // Plane coordinates (a, b, 1) -> world origin + a e1 + b e2 -> image by P.
  const Eigen::Matrix<double, 3, 4> p = projection(pose, k);
  Eigen::Matrix<double, 4, 3> basis;
  basis << f.e1, f.e2, f.origin, Eigen::RowVector3d(0, 0, 1);
  const Eigen::Matrix3d plane_to_image = p * basis;
  cv::Matx33d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = plane_to_image(r, c);
  cv::Matx33d hm = m * tex_to_plane;
  if (std::abs(hm(2, 2)) > 1e-12) hm = hm * (1.0 / hm(2, 2));
  return hm;
}

cv::Mat render_view(const std::vector<TexturedQuad>& quads, const CameraPose& pose, const CameraIntrinsics& k,
                    const cv::Scalar& background) {
  cv::Mat out(k.height, k.width, CV_8UC3);
  shade_background(out, pose, k, background);
  const hal::CameraModel cam = camera_model(pose, k);

  // Painter's order: farthest quad (by centroid distance) first, so nearer ones cover it.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < quads.size(); ++i) {
    if (quads[i].texture.empty()) continue;
    const Eigen::Vector3d centroid =
        (quads[i].corners[0] + quads[i].corners[1] + quads[i].corners[2] + quads[i].corners[3]) / 4.0;
    order.emplace_back((centroid - pose.position).norm(), i);
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });

  const cv::Rect frame(0, 0, k.width, k.height);
  for (const auto& [depth, index] : order) {
    (void)depth;
    const TexturedQuad& q = quads[index];
    // 1. Clip the quad polygon (camera frame) against the near plane.
    std::vector<Eigen::Vector3d> poly;
    for (const auto& c : q.corners) {
      const auto cc = cam.to_camera(vec3(c));
      poly.emplace_back(cc[0], cc[1], cc[2]);
    }
    poly = clip(poly, [](const Eigen::Vector3d& p) { return p.z() - kNear; });
    if (poly.size() < 3) continue;
    // 2. Project, then clip against the image (with a margin) so coordinates stay bounded.
    std::vector<Eigen::Vector2d> px;
    for (const auto& p : poly) px.emplace_back(cam.cx() + cam.fx() * p.x() / p.z(), cam.cy() + cam.fx() * p.y() / p.z());
    const double lo_x = -2, lo_y = -2, hi_x = k.width + 1.0, hi_y = k.height + 1.0;
    px = clip(px, [&](const Eigen::Vector2d& p) { return p.x() - lo_x; });
    px = clip(px, [&](const Eigen::Vector2d& p) { return hi_x - p.x(); });
    px = clip(px, [&](const Eigen::Vector2d& p) { return p.y() - lo_y; });
    px = clip(px, [&](const Eigen::Vector2d& p) { return hi_y - p.y(); });
    if (px.size() < 3) continue;
    double area = 0;
    for (std::size_t i = 0; i < px.size(); ++i) {
      const auto& a = px[i];
      const auto& b = px[(i + 1) % px.size()];
      area += a.x() * b.y() - a.y() * b.x();
    }
    if (std::abs(area) / 2 < 0.25) continue;  // edge-on or sub-pixel
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const auto& p : px) {
      x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y()), x1 = std::max(x1, p.x()), y1 = std::max(y1, p.y());
    }
    const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0))),
                                  cv::Point(static_cast<int>(std::ceil(x1)) + 1, static_cast<int>(std::ceil(y1)) + 1)) &
                         frame;
    if (roi.empty()) continue;

    // 3. Pick the texture pyramid level that matches the on-screen scale (no aliasing when far).
    cv::Matx33d h = texture_to_image(q, pose, k);
    const Eigen::Vector2d mid = std::accumulate(px.begin(), px.end(), Eigen::Vector2d(0, 0)) / static_cast<double>(px.size());
    const double scale = texture_scale_at(h.inv(), mid.x(), mid.y());
    cv::Mat tex = to_premultiplied_bgra(q.texture);
    int level = 0;
    for (double s = scale; s >= 2.0 && tex.cols >= 16 && tex.rows >= 16; s /= 2, ++level) {
      cv::Mat down;
      cv::pyrDown(tex, down);
      tex = down;
    }
    const double f = std::ldexp(1.0, level);  // level pixel x -> level-0 pixel f x
    h = h * cv::Matx33d(f, 0, 0, 0, f, 0, 0, 0, 1);
    const cv::Matx33d shift(1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1);

    // 4. Warp into the ROI, mask by the clipped polygon, composite (premultiplied alpha).
    cv::Mat warped;
    cv::warpPerspective(tex, warped, shift * h, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::Mat mask = cv::Mat::zeros(roi.size(), CV_8UC1);
    constexpr int kShift = 4;
    std::vector<cv::Point> pts;
    for (const auto& p : px)
      pts.emplace_back(static_cast<int>(std::lround((p.x() - roi.x) * (1 << kShift))),
                       static_cast<int>(std::lround((p.y() - roi.y) * (1 << kShift))));
    cv::fillConvexPoly(mask, pts, cv::Scalar(255), cv::LINE_AA, kShift);
    cv::Mat dst = out(roi);
    for (int r = 0; r < roi.height; ++r) {
      const auto* w = warped.ptr<cv::Vec4b>(r);
      const auto* m = mask.ptr<uchar>(r);
      auto* d = dst.ptr<cv::Vec3b>(r);
      for (int c = 0; c < roi.width; ++c) {
        if (m[c] == 0 || w[c][3] == 0) continue;
        const int cover = m[c];
        const int a = w[c][3] * cover / 255;
        for (int ch = 0; ch < 3; ++ch)
          d[c][ch] = cv::saturate_cast<uchar>((w[c][ch] * cover + d[c][ch] * (255 - a) + 127) / 255);
      }
    }
  }
  return out;
}

}  // namespace actionpool::sim
