#include "actionpool/sim/map_render.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace actionpool::sim {

namespace {

struct View {
  double x0, y1, scale;
  int margin;
  cv::Point px(Vec2 p) const { return {margin + to_px((p.x - x0) * scale), margin + to_px((y1 - p.y) * scale)}; }
  // Far outside the picture is clipped by OpenCV; only the int conversion must stay defined.
  static int to_px(double v) { return std::isnan(v) ? 0 : static_cast<int>(std::lround(std::clamp(v, -1e6, 1e6))); }
};

// Draws at most kMaxMapLabelChars characters of a label (a 10 MB place name took 19 s).
std::string bounded(const std::string& text) {
  if (text.size() <= kMaxMapLabelChars) return text;
  std::size_t cut = kMaxMapLabelChars;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xc0) == 0x80) --cut;  // not inside a UTF-8 character
  return text.substr(0, cut) + "...";
}

void label(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& colour, double size = 0.38) {
  // White halo so labels stay readable over lines. Callers pass bounded() text.
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 1, cv::LINE_AA);
}

cv::Scalar segment_colour(std::size_t i) {
  static const cv::Scalar palette[] = {{40, 40, 220}, {30, 150, 230}, {40, 170, 40}, {200, 120, 0},
                                       {170, 40, 170}, {0, 150, 150}, {120, 60, 200}, {20, 100, 160}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

}  // namespace

cv::Mat render_map(const World& w, const MapRenderOptions& o) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  auto grow = [&](Vec2 p) { x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y); };
  for (const auto& s : w.obstacle_segments()) grow(s.a), grow(s.b);
  for (const auto& p : w.places) grow({p.x, p.y});
  for (const auto& n : w.roadmap.nodes) grow(n.p);
  if (x0 > x1) x0 = y0 = 0, x1 = y1 = 1;
  const int margin = 36, bottom = 46;
  const int width = std::clamp(o.width_px, kMinMapWidthPx, kMaxMapSidePx);
  const int frame = margin + bottom + (o.title.empty() ? 0 : 16);  // rows that are not the map
  // The scale fits the world's extent into the width and into the height cap, whichever is
  // tighter: a 1 mm wide building or a 1 m x 10 km one must not ask for gigabytes.
  double scale = (width - 2 * margin) / std::max(1e-6, x1 - x0);
  if (y1 - y0 > 0) scale = std::min(scale, (kMaxMapSidePx - frame) / (y1 - y0));
  if (!std::isfinite(scale) || !(scale > 0)) scale = 1e-9;  // extents beyond a double: an empty map
  const int h = static_cast<int>(std::lround(std::clamp((y1 - y0) * scale, 0.0, static_cast<double>(kMaxMapSidePx - frame)))) + frame;
  const int top = o.title.empty() ? margin : margin + 16;
  cv::Mat img(h, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const View v{x0, y1, scale, margin};
  auto P = [&](Vec2 p) { return v.px(p) + cv::Point(0, top - margin); };
  // Thicknesses and radii stay in [1, 64]: OpenCV asserts 0 < thickness <= 32767.
  auto pixels = [&](double metres, int lo) { return std::clamp(View::to_px(std::min(metres * scale, 64.0)), lo, 64); };
  const int lw = pixels(0.08, 2);

  // Roadmap under everything else.
  if (o.roadmap) {
    for (auto [a, b] : w.roadmap.edges) cv::line(img, P(w.roadmap.nodes[a].p), P(w.roadmap.nodes[b].p), {235, 200, 150}, 1, cv::LINE_AA);
    for (const auto& n : w.roadmap.nodes) cv::circle(img, P(n.p), 3, {220, 160, 90}, cv::FILLED, cv::LINE_AA);
  }
  if (o.path.size() > 1)
    for (std::size_t i = 0; i + 1 < o.path.size(); ++i) cv::line(img, P(o.path[i]), P(o.path[i + 1]), {0, 140, 255}, 2, cv::LINE_AA);

  // Objects: furniture as filled footprints, small things as dots.
  for (const auto& ob : w.objects) {
    const auto fp = footprint(ob);
    std::vector<cv::Point> poly;
    for (auto p : fp) poly.push_back(P(p));
    const bool small = ob.width < 0.3 && ob.depth < 0.3;
    if (ob.obstacle || !small) {
      cv::fillConvexPoly(img, poly, ob.obstacle ? cv::Scalar(200, 200, 200) : cv::Scalar(225, 235, 240), cv::LINE_AA);
      cv::polylines(img, poly, true, {120, 120, 120}, 1, cv::LINE_AA);
    }
    if (ob.cls == "drink" || small) cv::circle(img, P({ob.x, ob.y}), 4, {0, 110, 230}, cv::FILLED, cv::LINE_AA);
  }
  // Walls, then wall segments on top, each with an arrow on its textured (front) side.
  for (const auto& wl : w.walls) cv::line(img, P(wl.a), P(wl.b), {30, 30, 30}, lw, cv::LINE_AA);
  for (std::size_t i = 0; i < w.wall_segments.size(); ++i) {
    const auto& s = w.wall_segments[i];
    const cv::Scalar c = segment_colour(i);
    cv::line(img, P(s.a), P(s.b), c, lw + 3, cv::LINE_AA);
    const Vec2 mid = (s.a + s.b) * 0.5, dir = (s.b - s.a) * (1.0 / s.width()), front{dir.y, -dir.x};
    cv::arrowedLine(img, P(mid), P(mid + front * 0.45), c, 2, cv::LINE_AA, 0, 0.35);
  }
  // Humans: two legs and a body circle.
  for (const auto& hs : w.humans) {
    const HumanState st = human_at(hs, o.human_time >= 0 ? o.human_time : hs.start_time);
    if (!st.present) continue;
    const int lr = pixels(hs.leg_radius, 2);
    cv::circle(img, P(st.body), pixels(0.3, 1), {60, 60, 200}, 1, cv::LINE_AA);
    for (const auto& l : st.legs) cv::circle(img, P(l), lr, {40, 40, 200}, cv::FILLED, cv::LINE_AA);
  }
  // Places: a green arrow along their heading.
  for (const auto& p : w.places) {
    const Vec2 at{p.x, p.y}, hd{std::cos(p.theta), std::sin(p.theta)};
    cv::circle(img, P(at), 4, {40, 150, 40}, cv::FILLED, cv::LINE_AA);
    cv::arrowedLine(img, P(at), P(at + hd * 0.4), {40, 150, 40}, 1, cv::LINE_AA, 0, 0.4);
  }
  if (o.robot) {
    const Vec2 at{o.robot->x, o.robot->y}, hd{std::cos(o.robot->theta), std::sin(o.robot->theta)};
    const int rr = pixels(o.robot_radius, 3);
    cv::circle(img, P(at), rr, {230, 120, 30}, cv::FILLED, cv::LINE_AA);
    cv::line(img, P(at), P(at + hd * o.robot_radius * 1.6), {80, 30, 0}, 2, cv::LINE_AA);
  }
  // Labels last, so nothing covers them; each takes the first of a few spots around its anchor
  // that does not overlap a label already placed.
  if (o.labels) {
    std::vector<cv::Rect> taken;
    auto place = [&](const std::string& full, cv::Point anchor, const cv::Scalar& colour, double size,
                     std::initializer_list<cv::Point> offsets) {
      const std::string t = bounded(full);
      int base = 0;
      const auto sz = cv::getTextSize(t, cv::FONT_HERSHEY_SIMPLEX, size, 1, &base);
      std::optional<cv::Rect> first;
      for (cv::Point off : offsets) {
        // off is the text box's top-left relative to the anchor; (-1, *) means "centred".
        cv::Point tl = anchor + off;
        if (off.x == -1) tl.x = anchor.x - sz.width / 2;
        if (off.x == -2) tl.x = anchor.x - sz.width - 6;
        tl.x = std::max(2, std::min(tl.x, img.cols - sz.width - 2));  // a label wider than the map starts at 2
        tl.y = std::max(2, std::min(tl.y, img.rows - sz.height - base - 2));
        const cv::Rect box(tl.x - 1, tl.y - 1, sz.width + 2, sz.height + base + 2);
        if (!first) first = box;
        bool clash = false;
        for (const auto& r : taken) clash = clash || (r & box).area() > 0;
        if (!clash) {
          first = box;
          break;
        }
      }
      taken.push_back(*first);
      label(img, t, {first->x + 1, first->y + 1 + sz.height}, colour, size);
    };
    for (std::size_t i = 0; i < w.wall_segments.size(); ++i) {
      const auto& s = w.wall_segments[i];
      const Vec2 mid = (s.a + s.b) * 0.5, dir = (s.b - s.a) * (1.0 / s.width()), front{dir.y, -dir.x};
      const bool vertical = std::abs(dir.x) < 0.5;
      // Horizontal segments are labelled behind the wall (corridors are crowded), vertical ones in front.
      const cv::Point at = P(mid + front * (vertical ? 0.55 : -0.25));
      const std::string t = std::to_string(s.id) + " " + s.name;
      if (vertical)
        place(t, at, segment_colour(i), 0.36, {cv::Point(front.x < 0 ? -2 : 6, -6), cv::Point(front.x < 0 ? -2 : 6, 10), cv::Point(front.x < 0 ? -2 : 6, -22)});
      else
        place(t, at, segment_colour(i), 0.36, {cv::Point(-1, front.y > 0 ? 0 : -14), cv::Point(-1, front.y > 0 ? 14 : -28)});
    }
    const std::initializer_list<cv::Point> around = {cv::Point(6, 2), cv::Point(6, -14), cv::Point(-2, 2), cv::Point(-2, -14),
                                                     cv::Point(-1, 6), cv::Point(-1, -20)};
    for (const auto& hs : w.humans) {
      const HumanState st = human_at(hs, o.human_time >= 0 ? o.human_time : hs.start_time);
      if (st.present) place("human " + hs.name, P(st.body), {40, 40, 200}, 0.36, around);
    }
    for (const auto& p : w.places) place(p.name, P({p.x, p.y}), {30, 120, 30}, 0.33, around);
    for (const auto& ob : w.objects)
      place(ob.name, P({ob.x, ob.y}), ob.cls == "drink" ? cv::Scalar(0, 90, 200) : cv::Scalar(90, 90, 90), 0.33, around);
    if (!o.title.empty()) label(img, bounded(o.title), {margin, 20}, {0, 0, 0}, 0.5);
  }
  // 1 m scale bar.
  const cv::Point sb(margin, h - 14);
  const int metre = View::to_px(scale);
  cv::line(img, sb, sb + cv::Point(metre, 0), {0, 0, 0}, 2);
  cv::line(img, sb + cv::Point(0, -4), sb + cv::Point(0, 4), {0, 0, 0}, 1);
  cv::line(img, sb + cv::Point(metre, -4), sb + cv::Point(metre, 4), {0, 0, 0}, 1);
  label(img, "1 m", sb + cv::Point(std::min(metre, width) + 6, 4), {0, 0, 0}, 0.36);
  return img;
}

}  // namespace actionpool::sim
