// ComputeWallShots (thesis Fig. 7.13): count, order and geometry of the shots, checked by
// projecting the wall into every shot's camera.
#include <doctest/doctest.h>

#include <cmath>

#include "actionpool/hal/camera_model.hpp"
#include "actionpool/utasks/hal_utasks.hpp"
#include "actionpool/utasks/wall_shots.hpp"
#include "utasks/kinematic_robot.hpp"
#include "utasks/utask_runner.hpp"

using namespace actionpool;

namespace {

// The camera a shot is taken with: at its location, PTU at (pan, tilt).
hal::CameraModel shot_camera(const utasks::WallShot& s, const hal::CameraGeometry& g, double zoom = 1) {
  hal::Image im;
  im.robot_pose = s.location;
  im.ptu_in_robot = g.ptu_in_robot;
  im.camera_height = g.height_above_floor;
  im.pan = s.pan, im.tilt = s.tilt;
  im.width = g.width, im.height = g.height;
  im.hfov = g.hfov(zoom);
  return hal::camera_model(im);
}

bool sees(const hal::CameraModel& cam, const hal::Vec3& p) {
  auto px = cam.project(p);
  return px && (*px)[0] >= -0.5 && (*px)[0] <= cam.width - 0.5 && (*px)[1] >= -0.5 && (*px)[1] <= cam.height - 0.5;
}

// Where the ray through pixel (u, v) meets the wall's plane.
hal::Vec3 on_wall(const hal::CameraModel& cam, const hal::WallPlane& wall, double u, double v) {
  const auto d = cam.ray(u, v);
  const auto n = wall.normal();
  const double t = (n[0] * (wall.centre[0] - cam.position[0]) + n[1] * (wall.centre[1] - cam.position[1])) /
                   (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]);
  return {cam.position[0] + t * d[0], cam.position[1] + t * d[1], cam.position[2] + t * d[2]};
}

// Fraction of the pixels on a line through image `a` whose wall point image `b` also sees.
double shared(const hal::CameraModel& a, const hal::CameraModel& b, const hal::WallPlane& wall, bool horizontal_line) {
  int both = 0, n = 0;
  for (int k = 0; k < 200; ++k) {
    const double f = (k + 0.5) / 200;
    const double u = horizontal_line ? f * a.width - 0.5 : a.cx(), v = horizontal_line ? a.cy() : f * a.height - 0.5;
    ++n;
    both += sees(b, on_wall(a, wall, u, v));
  }
  return static_cast<double>(both) / n;
}

// A 3.6 m x 2.5 m wall facing +y: from 1.5 m, 3 images per column from 4 locations (Fig. 7.13).
hal::WallPlane figure_wall() { return hal::wall_plane_between(4.0, 3.0, 0.4, 3.0, 0.0, 2.5); }

}  // namespace

TEST_CASE("Fig. 7.13: three images from the bottom up at each of four locations, twelve in all") {
  const hal::WallPlane wall = figure_wall();
  CHECK(wall.normal()[1] == doctest::Approx(1.0));  // its front faces +y (seen from there, x = 4 is on the left)
  hal::CameraGeometry cam;                           // 640x480, 45 deg, lens 1 m above the floor
  utasks::WallShotParams p;
  p.distance = 1.5;
  auto result = utasks::compute_wall_shots(wall, p, cam);
  REQUIRE(result.ok());
  const auto& shots = result.value();
  CHECK(shots.columns == 4);
  CHECK(shots.rows == 3);
  REQUIRE(shots.shots.size() == 12);

  for (const auto& s : shots.shots) {
    CAPTURE(s.index);
    CHECK(s.index == s.column * 3 + s.row);
    // The robot stands d in front of the wall, facing it.
    CHECK(s.location.y == doctest::Approx(3.0 + 1.5));
    CHECK(std::abs(std::remainder(s.location.theta + M_PI / 2, 2 * M_PI)) < 1e-9);
    // The centre point is on the wall, above the location, and is the image centre.
    CHECK(s.centre[1] == doctest::Approx(3.0));
    CHECK(s.centre[0] == doctest::Approx(s.location.x));
    CHECK(std::abs(s.pan) < 1e-9);
    const auto px = shot_camera(s, cam).project(s.centre);
    REQUIRE(px);
    CHECK((*px)[0] == doctest::Approx(319.5));
    CHECK((*px)[1] == doctest::Approx(239.5));
  }
  // Order: columns from the wall's left end (x = 4) to its right end, rows from the bottom up.
  for (std::size_t k = 1; k < shots.shots.size(); ++k) {
    const auto &a = shots.shots[k - 1], &b = shots.shots[k];
    if (a.column == b.column) {
      CHECK(b.row == a.row + 1);
      CHECK(b.centre[2] > a.centre[2]);
      CHECK(b.location.x == doctest::Approx(a.location.x));
    } else {
      CHECK(b.column == a.column + 1);
      CHECK(b.row == 0);
      CHECK(b.location.x < a.location.x);
    }
  }
  // The first and last columns and rows are flush with the wall's edges.
  CHECK(sees(shot_camera(shots.shots.front(), cam), wall.point(0.01, wall.height - 0.01)));  // bottom-left
  CHECK(sees(shot_camera(shots.shots[2], cam), wall.point(0.01, 0.01)));                     // top-left
  CHECK(sees(shot_camera(shots.shots.back(), cam), wall.point(wall.width - 0.01, 0.01)));     // top-right

  // Every point of the wall is in some image, and neighbours overlap by at least i and j.
  std::vector<hal::CameraModel> cams;
  for (const auto& s : shots.shots) cams.push_back(shot_camera(s, cam));
  int uncovered = 0;
  for (int a = 0; a <= 60; ++a)
    for (int b = 0; b <= 40; ++b) {
      const auto pt = wall.point(wall.width * a / 60.0, wall.height * b / 40.0);
      bool any = false;
      for (const auto& c : cams) any = any || sees(c, pt);
      uncovered += !any;
    }
  CHECK(uncovered == 0);
  double min_v = 1, min_h = 1;
  for (const auto& s : shots.shots) {
    const auto& c = cams[static_cast<std::size_t>(s.index)];
    if (s.row + 1 < shots.rows) min_v = std::min(min_v, shared(c, cams[static_cast<std::size_t>(s.index + 1)], wall, false));
    if (s.column + 1 < shots.columns)
      min_h = std::min(min_h, shared(c, cams[static_cast<std::size_t>(s.index + shots.rows)], wall, true));
  }
  MESSAGE("smallest vertical overlap " << min_v << ", horizontal " << min_h);
  CHECK(min_v >= 0.2 - 0.01);
  CHECK(min_h >= 0.2 - 0.01);
  CHECK(min_h < 0.6);  // not wastefully many columns
  CHECK(min_v < 0.6);
}

TEST_CASE("more distance or zoom changes the number of shots; bad parameters are named") {
  const hal::WallPlane wall = figure_wall();
  hal::CameraGeometry cam;
  utasks::WallShotParams p;
  p.distance = 4.0;
  auto far = utasks::compute_wall_shots(wall, p, cam).value();
  CHECK(far.shots.size() < 12);
  p.distance = 1.5;
  p.zoom = 2;
  auto zoomed = utasks::compute_wall_shots(wall, p, cam).value();
  CHECK(zoomed.shots.size() > 12);
  p.zoom = 1;
  p.overlap_h = 0.5;
  CHECK(utasks::compute_wall_shots(wall, p, cam).value().columns > 4);

  p.overlap_h = 0.95;
  auto bad = utasks::compute_wall_shots(wall, p, cam);
  REQUIRE(!bad.ok());
  CHECK(bad.error().message.find("overlapH") != std::string::npos);
  p.overlap_h = 0.2;
  p.distance = -1;
  CHECK(utasks::compute_wall_shots(wall, p, cam).error().message.find("distance") != std::string::npos);
}

TEST_CASE("the ComputeWallShots uTask reads the wall from the world model and returns indexed shots") {
  hal::VirtualLoop loop;
  test::KinematicRobot robot(loop);
  hal::ObjectInfo w;
  w.id = 12;
  w.name = "wall12";
  w.cls = "wall_segment";
  hal::describe_wall(figure_wall(), w);
  robot.put(w);
  hal::UTaskRegistry reg;
  utasks::register_hal_utasks(reg);
  test::UTaskRunner r(loop, robot, reg.create("PS_uTaskComputeWallShots"), {{"wallID", 12}, {"distance", 1.5}});
  r.start();
  REQUIRE(r.done());
  CHECK(r.outputs().at("count").as_int() == 12);
  CHECK(r.outputs().at("columns").as_int() == 4);
  CHECK(r.outputs().at("rows").as_int() == 3);
  const auto expect = utasks::compute_wall_shots(figure_wall(), {0.2, 0.2, 1.5, 1}, robot.geometry).value();
  CHECK(r.outputs().at("shot1_x").as_double().value() == doctest::Approx(expect.shots[0].location.x));
  CHECK(r.outputs().at("shot12_cz").as_double().value() == doctest::Approx(expect.shots[11].centre[2]));
  CHECK_FALSE(r.outputs().contains("shot13_x"));
  CHECK(r.outputs().at("shots").as_string() == expect.to_text());

  test::UTaskRunner unknown(loop, robot, reg.create("PS_uTaskComputeWallShots"), {{"wallID", 99}});
  unknown.start();
  REQUIRE(unknown.failed());
  CHECK(unknown.error().severity == proto::Severity::Recoverable);
  CHECK(unknown.error().message.find("99") != std::string::npos);
  hal::ObjectInfo ball;
  ball.id = 13;
  ball.shape = "ball";
  ball.size = 0.1;
  robot.put(ball);
  test::UTaskRunner not_plane(loop, robot, reg.create("PS_uTaskComputeWallShots"), {{"wallID", 13}});
  not_plane.start();
  REQUIRE(not_plane.failed());
  CHECK(not_plane.error().message.find("not a plane") != std::string::npos);
}
