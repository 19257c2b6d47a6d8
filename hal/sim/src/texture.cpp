// Procedural ground-truth pictures: wall textures, human silhouettes and object pictures. They
// carry real structure at several scales (blobs, edges, corners, glyphs) so that SIFT and the
// stitching have something to lock on to; cv::RNG seeded from the seed makes them repeatable.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <opencv2/imgproc.hpp>

#include "actionpool/sim/camera_view.hpp"

namespace actionpool::sim {

namespace {

// splitmix64, so neighbouring seeds give unrelated RNG states (cv::RNG(0) is special-cased).
cv::RNG rng_for(unsigned seed, std::uint64_t salt) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 8) + salt + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return cv::RNG(z | 1);
}

cv::Scalar colour(cv::RNG& rng, int lo = 0, int hi = 256) {
  return cv::Scalar(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
}

// A colour that stands out from `under` (luminance difference of at least ~60).
cv::Scalar contrasting(cv::RNG& rng, const cv::Vec3b& under) {
  const double lum = 0.114 * under[0] + 0.587 * under[1] + 0.299 * under[2];
  for (int tries = 0; tries < 8; ++tries) {
    const cv::Scalar c = colour(rng);
    const double l = 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2];
    if (std::abs(l - lum) > 60) return c;
  }
  return lum > 128 ? cv::Scalar(20, 20, 20) : cv::Scalar(235, 235, 235);
}

// Low-frequency colour variation: a coarse random grid upsampled smoothly.
void smooth_field(cv::Mat& img, cv::RNG& rng, int cells, const cv::Scalar& base, int amplitude) {
  const int cx = std::max(2, cells * img.cols / std::max(img.cols, img.rows) + 1);
  const int cy = std::max(2, cells * img.rows / std::max(img.cols, img.rows) + 1);
  cv::Mat coarse(cy, cx, CV_8UC3);
  for (int r = 0; r < cy; ++r)
    for (int c = 0; c < cx; ++c)
      for (int ch = 0; ch < 3; ++ch)
        coarse.at<cv::Vec3b>(r, c)[ch] = cv::saturate_cast<uchar>(base[ch] + rng.uniform(-amplitude, amplitude + 1));
  cv::resize(coarse, img, img.size(), 0, 0, cv::INTER_CUBIC);
}

const int kFonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_COMPLEX,
                      cv::FONT_HERSHEY_TRIPLEX, cv::FONT_HERSHEY_PLAIN};
const char kGlyphs[] = "ABCDEFGHJKLMNPQRSTUVWXYZ0123456789#%&@$?";

// One random mark of characteristic size s (pixels) centred at p.
void draw_mark(cv::Mat& img, cv::RNG& rng, cv::Point2d p, double s) {
  const cv::Point2i pi(cvRound(p.x), cvRound(p.y));
  const cv::Vec3b under = img.at<cv::Vec3b>(std::clamp(pi.y, 0, img.rows - 1), std::clamp(pi.x, 0, img.cols - 1));
  const cv::Scalar c = contrasting(rng, under);
  const int thick = std::max(1, cvRound(s * rng.uniform(0.08, 0.25)));
  const double angle = rng.uniform(0.0, 180.0);
  switch (rng.uniform(0, 8)) {
    case 0:  // filled blob
      cv::ellipse(img, pi, cv::Size(std::max(1, cvRound(s)), std::max(1, cvRound(s * rng.uniform(0.4, 1.0)))),
                  angle, 0, 360, c, cv::FILLED, cv::LINE_AA);
      break;
    case 1:  // ring
      cv::circle(img, pi, std::max(2, cvRound(s)), c, thick, cv::LINE_AA);
      break;
    case 2: {  // rotated filled rectangle: four corners
      cv::RotatedRect rr(p, cv::Size2f(static_cast<float>(2 * s), static_cast<float>(2 * s * rng.uniform(0.3, 1.0))),
                         static_cast<float>(angle));
      cv::Point2f v[4];
      rr.points(v);
      std::vector<cv::Point> pts(v, v + 4);
      cv::fillConvexPoly(img, pts, c, cv::LINE_AA);
      break;
    }
    case 3: {  // triangle
      std::vector<cv::Point> pts;
      for (int i = 0; i < 3; ++i) {
        const double a = angle * CV_PI / 180 + i * 2 * CV_PI / 3 + rng.uniform(-0.4, 0.4);
        pts.emplace_back(cvRound(p.x + s * std::cos(a)), cvRound(p.y + s * std::sin(a)));
      }
      cv::fillConvexPoly(img, pts, c, cv::LINE_AA);
      break;
    }
    case 4: {  // line segment
      const double a = angle * CV_PI / 180, len = s * rng.uniform(1.5, 4.0);
      const cv::Point2d d(std::cos(a) * len / 2, std::sin(a) * len / 2);
      cv::line(img, p - d, p + d, c, thick, cv::LINE_AA);
      break;
    }
    case 5: {  // cross / T-junction
      const int r = std::max(2, cvRound(s));
      cv::line(img, pi - cv::Point(r, 0), pi + cv::Point(r, 0), c, thick, cv::LINE_AA);
      cv::line(img, pi, pi + cv::Point(0, rng.uniform(0, 2) ? r : -r), c, thick, cv::LINE_AA);
      break;
    }
    case 6: {  // 2x2 checker: strong X-corners
      const int r = std::max(2, cvRound(s * 0.7));
      const cv::Scalar c2 = contrasting(rng, cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]),
                                                       static_cast<uchar>(c[2])));
      cv::rectangle(img, cv::Rect(pi.x - r, pi.y - r, r, r), c, cv::FILLED);
      cv::rectangle(img, cv::Rect(pi.x, pi.y, r, r), c, cv::FILLED);
      cv::rectangle(img, cv::Rect(pi.x, pi.y - r, r, r), c2, cv::FILLED);
      cv::rectangle(img, cv::Rect(pi.x - r, pi.y, r, r), c2, cv::FILLED);
      break;
    }
    default: {  // glyph
      const int font = kFonts[rng.uniform(0, 5)];
      const std::string text(1, kGlyphs[rng.uniform(0, static_cast<int>(sizeof(kGlyphs) - 1))]);
      int base = 0;
      const cv::Size unit = cv::getTextSize(text, font, 1.0, 1, &base);
      const double scale = 2 * s / std::max(1, unit.height);
      const int t = std::max(1, cvRound(scale * rng.uniform(1.0, 2.5)));
      const cv::Size sz = cv::getTextSize(text, font, scale, t, &base);
      cv::putText(img, text, cv::Point(pi.x - sz.width / 2, pi.y + sz.height / 2), font, scale, c, t, cv::LINE_AA);
      break;
    }
  }
}

// Marks at sizes from `smallest` pixels up to a third of the shorter side, doubling each time;
// `density` is the fraction of the area each scale covers.
void draw_multiscale(cv::Mat& img, cv::RNG& rng, double smallest, double density) {
  const double area = static_cast<double>(img.cols) * img.rows;
  const double largest = std::min(img.cols, img.rows) / 3.0;
  std::vector<double> scales;
  for (double s = largest; s >= smallest; s /= 2) scales.push_back(s);  // large first: small on top
  for (const double s : scales) {
    const int n = std::clamp(static_cast<int>(area * density / (CV_PI * s * s)), 1, 4000);
    for (int i = 0; i < n; ++i) {
      const cv::Point2d p(rng.uniform(0.0, static_cast<double>(img.cols)), rng.uniform(0.0, static_cast<double>(img.rows)));
      draw_mark(img, rng, p, s * rng.uniform(0.7, 1.3));
    }
  }
}

// A few long straight edges: seams, skirting, frames (structure at the largest scale).
void draw_long_lines(cv::Mat& img, cv::RNG& rng, int n) {
  for (int i = 0; i < n; ++i) {
    const bool horizontal = rng.uniform(0, 2) == 0;
    const int t = std::max(1, cvRound(std::min(img.cols, img.rows) * rng.uniform(0.004, 0.02)));
    const cv::Scalar c = colour(rng, 20, 236);
    if (horizontal) {
      const int y = rng.uniform(0, img.rows);
      cv::line(img, cv::Point(0, y), cv::Point(img.cols - 1, y + rng.uniform(-3, 4)), c, t, cv::LINE_AA);
    } else {
      const int x = rng.uniform(0, img.cols);
      cv::line(img, cv::Point(x, 0), cv::Point(x + rng.uniform(-3, 4), img.rows - 1), c, t, cv::LINE_AA);
    }
  }
}

// Posters: framed rectangles with a row of glyphs, like notices on a corridor wall.
void draw_posters(cv::Mat& img, cv::RNG& rng, int n) {
  const int side = std::min(img.cols, img.rows);
  for (int i = 0; i < n; ++i) {
    const int w = rng.uniform(side / 6 + 2, side / 2 + 3), h = rng.uniform(side / 6 + 2, side / 2 + 3);
    const cv::Rect r(rng.uniform(0, std::max(1, img.cols - w)), rng.uniform(0, std::max(1, img.rows - h)), w, h);
    const cv::Scalar paper = colour(rng, 150, 256);
    cv::rectangle(img, r, paper, cv::FILLED);
    cv::rectangle(img, r, colour(rng, 0, 110), std::max(1, side / 150), cv::LINE_AA);
    const int lines = rng.uniform(2, 6);
    for (int l = 0; l < lines; ++l) {
      std::string text;
      for (int k = rng.uniform(3, 9); k > 0; --k) text += kGlyphs[rng.uniform(0, static_cast<int>(sizeof(kGlyphs) - 1))];
      const int font = kFonts[rng.uniform(0, 5)];
      int base = 0;
      const cv::Size unit = cv::getTextSize(text, font, 1.0, 1, &base);
      const double scale = std::min(0.8 * w / std::max(1, unit.width), 0.6 * h / lines / std::max(1, unit.height));
      const int y = r.y + (l + 1) * h / (lines + 1);
      cv::putText(img, text, cv::Point(r.x + w / 10, y), font, scale, colour(rng, 0, 120),
                  std::max(1, cvRound(scale * 1.5)), cv::LINE_AA);
    }
  }
}

}  // namespace

cv::Mat generate_wall_texture(unsigned seed, int width_px, int height_px) {
  cv::RNG rng = rng_for(seed, 1);
  cv::Mat img(std::max(1, height_px), std::max(1, width_px), CV_8UC3);
  smooth_field(img, rng, 6, colour(rng, 90, 200), 45);
  const double area_ratio = static_cast<double>(img.cols) * img.rows / (std::min(img.cols, img.rows) * 1.0 *
                                                                         std::min(img.cols, img.rows));
  draw_long_lines(img, rng, 3 + cvRound(2 * area_ratio));
  draw_posters(img, rng, 1 + cvRound(1.5 * area_ratio));
  draw_multiscale(img, rng, 4.0, 0.06);
  return img;
}

cv::Mat generate_object_picture(unsigned seed, int width_px, int height_px) {
  cv::RNG rng = rng_for(seed, 2);
  cv::Mat img(std::max(1, height_px), std::max(1, width_px), CV_8UC3);
  smooth_field(img, rng, 3, colour(rng, 40, 220), 60);
  // A label: frame, a logo of nested shapes, then dense marks at every scale.
  const int side = std::min(img.cols, img.rows);
  cv::rectangle(img, cv::Rect(0, 0, img.cols, img.rows), colour(rng, 0, 256), std::max(2, side / 20));
  draw_long_lines(img, rng, 2);
  draw_multiscale(img, rng, 3.0, 0.10);
  return img;
}

cv::Mat generate_silhouette(unsigned seed, int width_px, int height_px) {
  cv::RNG rng = rng_for(seed, 3);
  const int w = std::max(8, width_px), h = std::max(16, height_px);
  cv::Mat bgr(h, w, CV_8UC3, cv::Scalar::all(0));
  cv::Mat alpha(h, w, CV_8UC1, cv::Scalar(0));
  static const cv::Scalar kSkins[] = {{170, 200, 240}, {120, 160, 210}, {80, 120, 170}, {60, 80, 120}};
  const cv::Scalar skin = kSkins[rng.uniform(0, 4)];
  const cv::Scalar hair = colour(rng, 10, 90);
  const cv::Scalar shirt = colour(rng, 30, 240), trousers = colour(rng, 20, 140), shoes = colour(rng, 0, 60);
  auto both = [&](auto&& draw, const cv::Scalar& c) {
    draw(bgr, c);
    draw(alpha, cv::Scalar(255));
  };
  const double cx = w / 2.0;
  const double head_r = std::min(0.065 * h, 0.16 * w);
  const cv::Point head(cvRound(cx), cvRound(head_r + 0.01 * h));
  const int shoulder_y = cvRound(0.17 * h), hip_y = cvRound(0.53 * h);
  const int torso_half = cvRound(0.27 * w);
  const int limb = std::max(2, cvRound(0.11 * w));
  // Legs (slightly apart, a random stride), then torso, arms and head on top.
  const double stride = rng.uniform(-0.05, 0.05) * w;
  for (int side = -1; side <= 1; side += 2) {
    const cv::Point hip(cvRound(cx + side * 0.12 * w), hip_y);
    const cv::Point foot(cvRound(cx + side * (0.16 * w) + side * stride), h - limb / 2 - 1);
    both([&](cv::Mat& m, const cv::Scalar& c) { cv::line(m, hip, foot, c, cvRound(limb * 1.3), cv::LINE_AA); }, trousers);
    both([&](cv::Mat& m, const cv::Scalar& c) {
      cv::ellipse(m, foot + cv::Point(side * limb / 3, 0), cv::Size(limb, limb / 2), 0, 0, 360, c, cv::FILLED, cv::LINE_AA);
    }, shoes);
  }
  both([&](cv::Mat& m, const cv::Scalar& c) {
    std::vector<cv::Point> torso{{cvRound(cx) - torso_half, shoulder_y}, {cvRound(cx) + torso_half, shoulder_y},
                                 {cvRound(cx + 0.8 * torso_half), hip_y + limb}, {cvRound(cx - 0.8 * torso_half), hip_y + limb}};
    cv::fillConvexPoly(m, torso, c, cv::LINE_AA);
  }, shirt);
  // Shirt pattern (stripes or a logo) for texture inside the silhouette.
  if (rng.uniform(0, 2)) {
    const cv::Scalar stripe = colour(rng, 0, 256);
    for (int y = shoulder_y + limb; y < hip_y; y += 2 * limb / 2 + 2)
      cv::line(bgr, cv::Point(cvRound(cx) - torso_half + 2, y), cv::Point(cvRound(cx) + torso_half - 2, y), stripe,
               std::max(1, limb / 3), cv::LINE_AA);
  } else {
    cv::Mat logo = bgr(cv::Rect(cvRound(cx) - torso_half / 2, shoulder_y + limb, torso_half, std::max(2, (hip_y - shoulder_y) / 3)));
    draw_multiscale(logo, rng, 2.0, 0.15);
  }
  for (int side = -1; side <= 1; side += 2) {
    const cv::Point shoulder(cvRound(cx + side * (torso_half - limb / 2)), shoulder_y + limb / 2);
    const double swing = rng.uniform(0.05, 0.35);
    const cv::Point hand(cvRound(shoulder.x + side * swing * 0.35 * h), cvRound(shoulder.y + std::cos(swing) * 0.33 * h));
    both([&](cv::Mat& m, const cv::Scalar& c) { cv::line(m, shoulder, hand, c, limb, cv::LINE_AA); }, shirt);
    both([&](cv::Mat& m, const cv::Scalar& c) { cv::circle(m, hand, std::max(1, limb * 2 / 3), c, cv::FILLED, cv::LINE_AA); }, skin);
  }
  both([&](cv::Mat& m, const cv::Scalar& c) {
    cv::line(m, head, cv::Point(head.x, shoulder_y + 1), c, std::max(2, cvRound(head_r * 0.8)), cv::LINE_AA);
  }, skin);
  both([&](cv::Mat& m, const cv::Scalar& c) { cv::circle(m, head, cvRound(head_r), c, cv::FILLED, cv::LINE_AA); }, skin);
  cv::ellipse(bgr, head - cv::Point(0, cvRound(head_r * 0.35)), cv::Size(cvRound(head_r), cvRound(head_r * 0.7)), 0, 180,
              360, hair, cv::FILLED, cv::LINE_AA);
  // Eyes: small dark marks (features on the face).
  for (int side = -1; side <= 1; side += 2)
    cv::circle(bgr, head + cv::Point(cvRound(side * head_r * 0.35), 0), std::max(1, cvRound(head_r * 0.12)),
               cv::Scalar(30, 30, 30), cv::FILLED, cv::LINE_AA);

  cv::Mat out;
  std::vector<cv::Mat> parts;
  cv::split(bgr, parts);
  parts.push_back(alpha);
  cv::merge(parts, out);
  // Transparent pixels carry no colour (the renderer works in premultiplied alpha anyway).
  out.setTo(cv::Scalar::all(0), alpha == 0);
  return out;
}

}  // namespace actionpool::sim
