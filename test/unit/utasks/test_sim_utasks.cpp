// The HAL uTasks on the simulated robot (SimRobot in the shipped office world): Goto, PtuLookAt,
// TrackHuman, and the whole texture-mapping chain of thesis §7.2.2 — ComputeWallShots, one Goto +
// TakeImage per shot, StitchImages, StoreTexture — compared with the wall's ground-truth texture.
#include <doctest/doctest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "actionpool/sim/sim_robot.hpp"
#include "actionpool/utasks/hal_utasks.hpp"
#include "actionpool/utasks/wall_shots.hpp"
#include "utasks/image_compare.hpp"
#include "utasks/utask_runner.hpp"

using namespace actionpool;

namespace {

// corridor_north_west: 3.5 m x 2 m (0.3 .. 2.3 m), facing the 2 m wide corridor. From 1.6 m the top
// row needs 0.39 rad of tilt, inside the PTU's +0.44 limit (from 1.4 m it would not be).
constexpr hal::Id kWall = 103;

sim::World office(bool with_humans) {
  auto w = sim::load_world(std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/worlds/office.xml");
  INFO(w.diagnostics.str());
  REQUIRE(w.value.has_value());
  sim::World world = std::move(*w.value);
  if (!with_humans) world.humans.clear();
  return world;
}

struct SimFixture {
  hal::VirtualLoop loop;
  std::unique_ptr<sim::SimRobot> robot;
  hal::UTaskRegistry reg;

  explicit SimFixture(bool with_humans = false, bool localisation_noise = true, hal::Pose2 start = {5.5, 6.0, 0.0}) {
    sim::SimRobotParams p;
    p.sim.platform = sim::PlatformParams::rolloottori();
    p.sim.start = start;
    p.speech_to_stderr = false;
    if (!localisation_noise) {
      p.sim.platform.loc_sigma_xy = 0;
      p.sim.platform.loc_sigma_theta = 0;
    }
    robot = std::make_unique<sim::SimRobot>(office(with_humans), p, loop);
    utasks::register_hal_utasks(reg);
  }
  std::unique_ptr<test::UTaskRunner> start(const std::string& node, proto::ValueMap in) {
    auto task = reg.create(node);
    REQUIRE(task);
    auto r = std::make_unique<test::UTaskRunner>(loop, *robot, std::move(task), std::move(in));
    r->start();
    return r;
  }
  std::unique_ptr<test::UTaskRunner> run(const std::string& node, proto::ValueMap in, double limit = 120) {
    auto r = start(node, std::move(in));
    REQUIRE(r->run_to_end(loop.now() + limit));
    if (r->failed()) FAIL(node << ": " << r->error().message);
    REQUIRE(r->done());
    return r;
  }
};

// Texture-map wall 103 as the thesis' Task does; returns the NCC of the stitched texture with the
// ground truth and the coverage.
std::pair<double, double> texture_map(SimFixture& f) {
  auto shots = f.run("PS_uTaskComputeWallShots", {{"wallID", kWall}, {"distance", 1.6}});
  const auto n = shots->outputs().at("count").as_int().value();
  CHECK(n == 12);
  for (std::int64_t k = 1; k <= n; ++k) {
    const std::string s = "shot" + std::to_string(k) + "_";
    auto get = [&](const char* name) { return shots->outputs().at(s + name); };
    f.run("base_uTaskGoto", {{"x", get("x")}, {"y", get("y")}, {"theta", get("theta")}, {"sigmaTheta", 0.1}});
    f.run("ptu_uTaskTakeImage",
          {{"handle", "w103_" + std::to_string(k)}, {"x", get("cx")}, {"y", get("cy")}, {"z", get("cz")}, {"settle", 0.2}});
  }
  auto st = f.run("PS_uTaskStitchImages", {{"wallID", kWall}, {"images", "w103_*"}});
  auto tex = f.robot->images().get(st->outputs().at("handle").as_string());
  REQUIRE(tex);
  const cv::Mat got = test::to_mat(*tex);
  cv::Mat want;
  cv::resize(f.robot->sim_camera().wall_texture(kWall), want, got.size(), 0, 0, cv::INTER_AREA);
  cv::Mat grey;
  cv::cvtColor(got, grey, cv::COLOR_BGR2GRAY);
  f.run("PS_uTaskStoreTexture", {{"objectID", kWall}, {"handle", st->outputs().at("handle").as_string()}});
  return {test::ncc(got, want, grey > 0), st->outputs().at("coverage").as_double().value()};
}

}  // namespace

TEST_CASE("on the simulator: Goto reaches a location through the roadmap") {
  SimFixture f;
  auto r = f.run("PS_uTaskGoto", {{"x", 10.0}, {"y", 6.0}, {"theta", 0.0}, {"sigmaXY", 0.15}}, 200);
  const auto truth = f.robot->simulator().true_pose();
  CHECK(std::hypot(truth.x - 10.0, truth.y - 6.0) < 0.25);
  CHECK(std::hypot(r->outputs().at("x").as_double().value() - 10.0, r->outputs().at("y").as_double().value() - 6.0) < 0.2);
  CHECK(f.robot->simulator().collisions() == 0);
}

TEST_CASE("on the simulator: PtuLookAt points the camera at an object") {
  SimFixture f(false, true, {20.5, 6.0, 0.0});
  f.run("ptu_uTaskPtuLookAt", {{"objectID", 206}});  // the water point at (22, 6.8)
  const auto pose = f.robot->sim_camera().pose();
  const double bearing = std::atan2(6.8 - pose.position.y(), 22.0 - pose.position.x());
  CHECK(std::abs(std::remainder(pose.yaw - bearing, 2 * M_PI)) < 0.06);
  // The object's picture is in the middle of the frame.
  hal::Image im = f.robot->camera()->capture();
  const auto px = hal::camera_model(im).project({22.0, 6.8, 0.55});
  REQUIRE(px);
  CHECK(std::abs((*px)[0] - 319.5) < 30);
}

TEST_CASE("on the simulator: texture mapping wall segment 103 reproduces its ground-truth texture") {
  SUBCASE("exact localisation: only the rendering and the stitching differ") {
    SimFixture f(false, false);
    const auto [score, coverage] = texture_map(f);
    MESSAGE("SimRobot, no localisation noise: stitched NCC " << score << ", coverage " << coverage);
    CHECK(coverage > 0.99);
    CHECK(score >= 0.9);
    CHECK(f.robot->sim_world().texture(kWall));
  }
  SUBCASE("with the simulator's localisation error (the robot's own pose estimate is used)") {
    SimFixture f(false, true);
    const auto [score, coverage] = texture_map(f);
    // Each shot is placed by the robot's own pose estimate (sigma 3 cm, 0.02 rad here), so shots
    // are misregistered by a few centimetres: the texture is blurred, not wrong (compare the 0.44 of
    // a 15 cm wall-model error in test_stitching). Feature-based registration would recover this.
    MESSAGE("SimRobot, default localisation noise: stitched NCC " << score << ", coverage " << coverage);
    CHECK(coverage > 0.95);
    CHECK(score >= 0.55);
  }
}

TEST_CASE("on the simulator: TrackHuman follows a scripted human walking down the corridor") {
  SimFixture f(true, true, {10.0, 5.4, M_PI / 2});
  f.loop.run_until(8.0);  // alice starts at t = 5 at the east end and walks west
  auto t = f.start("ptu_uTaskTrackHuman", {{"objectID", 301}, {"duration", 7.5}});
  double worst = 0;
  for (int i = 0; i < 70; ++i) {
    f.loop.run_for(0.1);
    if (i < 20) continue;
    const auto h = f.robot->world()->object(301);
    REQUIRE(h);
    const auto pose = f.robot->sim_camera().pose();
    const double bearing = std::atan2(h->pose.y - pose.position.y(), h->pose.x - pose.position.x());
    worst = std::max(worst, std::abs(std::remainder(pose.yaw - bearing, 2 * M_PI)));
  }
  MESSAGE("worst bearing error while tracking: " << worst << " rad");
  CHECK(worst < 0.2);
  REQUIRE(t->run_to_end(f.loop.now() + 5));
  CHECK(t->done());
}
