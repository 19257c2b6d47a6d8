// TakeImage + StitchImages of a rendered wall: the stitched texture must correlate with the
// ground-truth texture (the perspective of each shot compensated), a wrong wall geometry must not,
// and a human in a shot spoils the texture until that shot is re-taken (thesis §7.2.3).
#include <doctest/doctest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "actionpool/sim/camera_view.hpp"
#include "actionpool/utasks/hal_utasks.hpp"
#include "actionpool/utasks/stitching.hpp"
#include "actionpool/utasks/wall_shots.hpp"
#include "utasks/image_compare.hpp"
#include "utasks/kinematic_robot.hpp"
#include "utasks/utask_runner.hpp"

using namespace actionpool;

namespace {

constexpr hal::Id kWall = 12;

struct WallScene {
  hal::VirtualLoop loop;
  test::KinematicRobot robot{loop};
  hal::UTaskRegistry reg;
  hal::WallPlane wall = hal::wall_plane_between(4.0, 3.0, 0.4, 3.0, 0.0, 2.5);
  cv::Mat truth;

  WallScene() {
    utasks::register_hal_utasks(reg);
    truth = sim::generate_wall_texture(77, 576, 400);  // 160 px/m
    const auto c = wall.corners();
    sim::TexturedQuad q;
    for (int i = 0; i < 4; ++i) q.corners[static_cast<std::size_t>(i)] = {c[static_cast<std::size_t>(i)][0], c[static_cast<std::size_t>(i)][1], c[static_cast<std::size_t>(i)][2]};
    q.texture = truth;
    q.id = kWall;
    robot.scene.push_back(q);
    hal::ObjectInfo o;
    o.id = kWall;
    o.name = "wall12";
    o.cls = "wall_segment";
    hal::describe_wall(wall, o);
    robot.put(o);
    robot.geometry.ptu_in_robot = {0.05, 0.0, 0.0};
    robot.set_pose(2.0, 5.5, -M_PI / 2);
  }
  std::unique_ptr<test::UTaskRunner> run(const std::string& node, proto::ValueMap in) {
    auto r = std::make_unique<test::UTaskRunner>(loop, robot, reg.create(node), std::move(in));
    r->start();
    REQUIRE(r->run_to_end(loop.now() + 120));
    if (r->failed()) FAIL(r->error().message);
    return r;
  }
  // The picture-taking Actions of Fig. 7.12: drive to the location, point at the centre, take it.
  void take(const utasks::WallShot& s) {
    run("base_uTaskGoto", {{"x", s.location.x}, {"y", s.location.y}, {"theta", s.location.theta}});
    run("ptu_uTaskTakeImage", {{"handle", "wall12_" + std::to_string(s.index + 1)},
                               {"x", s.centre[0]},
                               {"y", s.centre[1]},
                               {"z", s.centre[2]},
                               {"sigma", 0.002}});
  }
  // Stitch and correlate with the ground truth over the covered part, or over the wall window
  // s in [s0, s1] (metres from the left end), z in [z0, z1] (height) if one is given.
  double stitched_ncc(double* coverage = nullptr, cv::Rect2d window = {}) {
    auto st = run("PS_uTaskStitchImages", {{"wallID", kWall}, {"images", "wall12_*"}});
    if (coverage) *coverage = st->outputs().at("coverage").as_double().value();
    auto tex = robot.images().get(st->outputs().at("handle").as_string());
    REQUIRE(tex);
    const cv::Mat got = test::to_mat(*tex);
    cv::Mat want;
    cv::resize(truth, want, got.size(), 0, 0, cv::INTER_AREA);
    cv::Mat grey;
    cv::cvtColor(got, grey, cv::COLOR_BGR2GRAY);
    cv::Mat mask = grey > 0;
    if (window.area() > 0) {
      const double ppm = got.cols / wall.width;
      cv::Mat w = cv::Mat::zeros(got.size(), CV_8UC1);
      const cv::Rect r(static_cast<int>(window.x * ppm), static_cast<int>((wall.height - window.y - window.height) * ppm),
                       static_cast<int>(window.width * ppm), static_cast<int>(window.height * ppm));
      w(r & cv::Rect(0, 0, got.cols, got.rows)).setTo(255);
      mask &= w;
    }
    return test::ncc(got, want, mask);
  }
};

}  // namespace

TEST_CASE("twelve shots of a wall stitch into its texture (perspective compensated)") {
  WallScene s;
  auto shots = s.run("PS_uTaskComputeWallShots", {{"wallID", kWall}, {"distance", 1.5}});
  REQUIRE(shots->outputs().at("count").as_int() == 12);
  const auto plan = utasks::compute_wall_shots(s.wall, {0.2, 0.2, 1.5, 1}, s.robot.geometry).value();
  for (const auto& shot : plan.shots) s.take(shot);
  CHECK(s.robot.images().handles("wall12_").size() == 12);

  double coverage = 0;
  const double score = s.stitched_ncc(&coverage);
  MESSAGE("stitched vs ground truth NCC " << score << ", coverage " << coverage);
  CHECK(coverage > 0.99);
  CHECK(score >= 0.9);

  SUBCASE("a wall model that is 15 cm off gives a texture that does not match") {
    hal::WallPlane wrong = s.wall;
    wrong.centre[0] += 0.15;
    hal::ObjectInfo o = s.robot.at(kWall);
    hal::describe_wall(wrong, o);
    s.robot.put(o);
    const double bad = s.stitched_ncc();
    MESSAGE("with a 15 cm error in the wall model: NCC " << bad);
    CHECK(bad < 0.5);
  }
  SUBCASE("without perspective compensation (images just tiled) it does not match either") {
    // Each image pasted unwarped where its centre falls: what the homographies are there to fix.
    cv::Mat naive(s.truth.size(), CV_8UC3, cv::Scalar::all(0));
    for (const auto& shot : plan.shots) {
      auto im = s.robot.images().get("wall12_" + std::to_string(shot.index + 1));
      // At the right scale: 160 px/m on the wall over the image's pixels per metre at its centre.
      const double scale = 160.0 / utasks::wall_resolution(s.wall, *im);
      cv::Mat img;
      cv::resize(test::to_mat(*im), img, cv::Size(), scale, scale, cv::INTER_AREA);
      const double sx = (s.wall.width - (shot.location.x - 0.4)) * 160, sz = (2.5 - shot.centre[2]) * 160;
      const cv::Rect r = cv::Rect(static_cast<int>(sx) - img.cols / 2, static_cast<int>(sz) - img.rows / 2, img.cols, img.rows) &
                         cv::Rect(0, 0, naive.cols, naive.rows);
      img(cv::Rect(r.x - (static_cast<int>(sx) - img.cols / 2), r.y - (static_cast<int>(sz) - img.rows / 2), r.width, r.height))
          .copyTo(naive(r));
    }
    const double tiled = test::ncc(naive, s.truth);
    MESSAGE("naively tiled images vs ground truth NCC " << tiled);
    CHECK(tiled < score - 0.3);
  }
}

TEST_CASE("a human in a shot spoils the texture; re-taking that shot restores it") {
  WallScene s;
  const auto plan = utasks::compute_wall_shots(s.wall, {0.2, 0.2, 1.5, 1}, s.robot.geometry).value();
  for (const auto& shot : plan.shots) s.take(shot);
  const double clean = s.stitched_ncc();

  // A human stands between the robot and the wall while shot 5 is taken.
  const auto& spoiled = plan.shots[4];
  sim::TexturedQuad human;
  const double hx = spoiled.location.x, hy = 3.6;
  human.corners = {Eigen::Vector3d(hx + 0.25, hy, 1.75), Eigen::Vector3d(hx - 0.25, hy, 1.75), Eigen::Vector3d(hx - 0.25, hy, 0),
                   Eigen::Vector3d(hx + 0.25, hy, 0)};
  human.texture = sim::generate_silhouette(3, 100, 350);
  // Where the human hides the wall in shot 5: 0.5 m either side of it, from the floor up.
  const cv::Rect2d behind(4.0 - hx - 0.5, 0.0, 1.0, 1.8);
  const double clean_there = s.stitched_ncc(nullptr, behind);
  s.robot.scene.push_back(human);
  s.take(spoiled);
  const double with_human = s.stitched_ncc(), with_human_there = s.stitched_ncc(nullptr, behind);
  // The human leaves; the Take Image Action is re-selected and replaces the spoiled picture.
  s.robot.scene.pop_back();
  s.take(spoiled);
  const double retaken = s.stitched_ncc(), retaken_there = s.stitched_ncc(nullptr, behind);
  MESSAGE("NCC whole wall: clean " << clean << ", with a human in shot 5 " << with_human << ", re-taken " << retaken);
  MESSAGE("NCC behind the human: clean " << clean_there << ", with the human " << with_human_there << ", re-taken "
                                          << retaken_there);
  CHECK(with_human < clean);
  CHECK(with_human_there < clean_there - 0.15);
  CHECK(retaken == doctest::Approx(clean).epsilon(0.002));
  CHECK(retaken_there == doctest::Approx(clean_there).epsilon(0.002));
  CHECK(retaken >= 0.9);
}

TEST_CASE("StitchImages errors name the missing image and the wall") {
  WallScene s;
  auto r = std::make_unique<test::UTaskRunner>(s.loop, s.robot, s.reg.create("PS_uTaskStitchImages"),
                                               proto::ValueMap{{"wallID", kWall}, {"images", "a, b"}});
  r->start();
  REQUIRE(r->failed());
  CHECK(r->error().severity == proto::Severity::Recoverable);
  CHECK(r->error().message.find("'a'") != std::string::npos);
  auto none = std::make_unique<test::UTaskRunner>(s.loop, s.robot, s.reg.create("PS_uTaskStitchImages"),
                                                  proto::ValueMap{{"wallID", kWall}, {"images", "nothing_*"}});
  none->start();
  REQUIRE(none->failed());
  CHECK(none->error().message.find("names no stored image") != std::string::npos);
  // An image looking away from the wall is not used.
  s.robot.set_pose(2.0, 5.5, M_PI / 2);
  s.run("ptu_uTaskTakeImage", {{"handle", "away"}});
  auto away = std::make_unique<test::UTaskRunner>(s.loop, s.robot, s.reg.create("PS_uTaskStitchImages"),
                                                  proto::ValueMap{{"wallID", kWall}, {"images", "away"}});
  away->start();
  REQUIRE(away->run_to_end(s.loop.now() + 10));
  REQUIRE(away->failed());
  CHECK(away->error().message.find("sees the wall") != std::string::npos);
}

TEST_CASE("StitchImages works one image per step and can be aborted between images") {
  WallScene s;
  const auto plan = utasks::compute_wall_shots(s.wall, {0.2, 0.2, 1.5, 1}, s.robot.geometry).value();
  for (const auto& shot : plan.shots) s.take(shot);
  test::UTaskRunner r(s.loop, s.robot, s.reg.create("PS_uTaskStitchImages"), {{"wallID", kWall}, {"images", "wall12_*"}, {"handle", "t"}});
  r.start();
  REQUIRE(r.running());
  for (int i = 0; i < 100 && r.steps() < 2; ++i) s.loop.run_one();
  CHECK(r.steps() == 2);
  CHECK(r.running());
  r.abort();
  s.loop.run_for(1.0);
  CHECK_FALSE(s.robot.images().get("t"));
}

TEST_CASE("optional overlap registration: exact poses need no correction, a displaced shot is pulled back") {
  WallScene s;
  const auto plan = utasks::compute_wall_shots(s.wall, {0.2, 0.2, 1.5, 1}, s.robot.geometry).value();
  for (const auto& shot : plan.shots) s.take(shot);
  std::vector<hal::Image> images;
  for (int k = 1; k <= 12; ++k) images.push_back(*s.robot.images().get("wall12_" + std::to_string(k)));
  utasks::StitchParams p;
  p.register_overlaps = true;
  p.pixels_per_metre = 160;
  {
    utasks::WallStitcher st(s.wall, 160, p);
    for (const auto& im : images) st.add(im);
    for (const auto& c : st.corrections()) CHECK(std::hypot(c[0], c[1]) < 1.5);
  }
  // The robot believed it stood 4 cm further left when it took shot 2 (same column as shot 1).
  images[1].robot_pose.x += 0.04;
  utasks::WallStitcher st(s.wall, 160, p);
  for (const auto& im : images) st.add(im);
  MESSAGE("correction for the displaced shot: " << st.corrections()[1][0] << " px (4 cm = 6.4 px)");
  CHECK(std::abs(std::abs(st.corrections()[1][0]) - 6.4) < 1.0);
}
