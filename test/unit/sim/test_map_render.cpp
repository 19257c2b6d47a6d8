// The top-view map picture (`actionpool sim render`).
#include <opencv2/imgproc.hpp>

#include "actionpool/sim/map_render.hpp"
#include "sim_test_support.hpp"

using namespace actionpool;

TEST_CASE("the map shows walls, coloured wall segments, places and the robot") {
  const auto world = simtest::shipped_world("office.xml");
  sim::MapRenderOptions opt;
  opt.width_px = 900;
  const cv::Mat plain = sim::render_map(world, opt);
  CHECK(plain.cols == 900);
  CHECK(plain.rows > 400);
  CHECK(plain.rows < 600);  // 24 m x 12 m keeps its aspect ratio
  CHECK(plain.type() == CV_8UC3);
  // Dark wall pixels and the first wall segment's red (BGR 40, 40, 220) are there.
  cv::Mat dark, red;
  cv::inRange(plain, cv::Scalar(0, 0, 0), cv::Scalar(60, 60, 60), dark);
  cv::inRange(plain, cv::Scalar(30, 30, 200), cv::Scalar(50, 50, 235), red);
  CHECK(cv::countNonZero(dark) > 3000);
  CHECK(cv::countNonZero(red) > 200);
  // Adding the robot changes the picture where it stands.
  opt.robot = hal::Pose2{12.0, 6.0, 0.0};
  const cv::Mat with = sim::render_map(world, opt);
  cv::Mat diff;
  cv::absdiff(plain, with, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  CHECK(cv::countNonZero(diff) > 100);
}

namespace {
sim::World building(double width_m, double height_m) {
  sim::World w;
  const sim::Vec2 a{0, 0}, b{width_m, 0}, c{width_m, height_m}, d{0, height_m};
  w.walls = {{a, b, 2.5}, {b, c, 2.5}, {c, d, 2.5}, {d, a, 2.5}};
  return w;
}
}  // namespace

TEST_CASE("any valid world renders in bounded memory, never with a thickness OpenCV refuses") {
  // A 1 mm wide building asked for 2.2 GB and failed OpenCV's thickness assertion; 1 m x 10 km for 22 GB.
  for (auto [wm, hm] : {std::pair{0.001, 0.001}, {0.001, 2.0}, {1.0, 10000.0}, {10000.0, 1.0}, {1e-9, 1e300}}) {
    CAPTURE(wm);
    CAPTURE(hm);
    const cv::Mat img = sim::render_map(building(wm, hm));
    CHECK(img.cols == 900);
    CHECK(img.rows <= sim::kMaxMapSidePx);
    CHECK(img.rows > 0);
  }
  sim::MapRenderOptions wide;
  wide.width_px = 1 << 30;  // the library clamps what the command line already refuses
  CHECK(sim::render_map(building(1, 1), wide).cols == sim::kMaxMapSidePx);
}

TEST_CASE("labels are bounded: a 10 MB place name draws as its first characters") {
  sim::World w = building(4, 3);
  const std::string shown = std::string(sim::kMaxMapLabelChars, 'p');
  w.places.push_back({2, shown + std::string(10u * 1024u * 1024u, 'q'), 2.0, 1.5, 0.0});
  const cv::Mat huge = sim::render_map(w);
  w.places.back().name = shown + "...";
  const cv::Mat cut = sim::render_map(w);
  REQUIRE(huge.size() == cut.size());
  cv::Mat diff;
  cv::absdiff(huge, cut, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  CHECK(cv::countNonZero(diff) == 0);
}
