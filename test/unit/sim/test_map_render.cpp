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
