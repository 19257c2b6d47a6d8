// The devices around the simulator: camera, speaker, the in-memory world model.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "actionpool/hal/wall_plane.hpp"
#include "sim_test_support.hpp"
#include "temp_dir.hpp"

using namespace actionpool;

TEST_CASE("the camera renders the wall segment it looks at, with the PTU state in the image") {
  hal::VirtualLoop loop;
  auto params = simtest::params_for(sim::PlatformKind::Differential, {4.0, 2.0, 0.0});
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), params, loop);
  // lab_south (id 503) runs along y = 0 from x = 7 to 3; face it: pan -90 degrees, tilt down a bit.
  robot.simulator().command_ptu(-M_PI / 2, -0.05, 1.0);
  loop.run_for(2.0);
  const hal::Image img = robot.camera()->capture();
  CHECK(img.width == params.sim.camera.width);
  CHECK(img.height == params.sim.camera.height);
  REQUIRE(img.bgr.size() == static_cast<std::size_t>(img.width * img.height * 3));
  CHECK(img.pan == doctest::Approx(-M_PI / 2));
  CHECK(img.tilt == doctest::Approx(-0.05));
  CHECK(img.hfov == doctest::Approx(params.sim.camera.hfov_wide));
  CHECK(img.camera_height == params.sim.camera.height_above_floor);
  // The textured wall fills the view: a lot of structure, unlike the flat background.
  double mean = 0, var = 0;
  for (auto v : img.bgr) mean += v;
  mean /= static_cast<double>(img.bgr.size());
  for (auto v : img.bgr) var += (v - mean) * (v - mean);
  var /= static_cast<double>(img.bgr.size());
  CHECK(var > 200.0);
  const auto quads = robot.sim_camera().scene();
  bool has_segment = false;
  for (const auto& q : quads) has_segment = has_segment || q.id == 503;
  CHECK(has_segment);
  // Zooming in narrows the field of view.
  robot.simulator().command_ptu(-M_PI / 2, -0.05, 4.0);
  loop.run_for(2.0);
  CHECK(robot.camera()->capture().hfov == doctest::Approx(params.sim.camera.hfov(4.0)));
}

TEST_CASE("the speaker logs every utterance with its time and writes a WAV where espeak-ng exists") {
  hal::VirtualLoop loop;
  const test::TempDir scratch("speech");
  const auto dir = scratch / "speech";
  auto params = simtest::params_for(sim::PlatformKind::Differential, {4.0, 2.0, 0.0});
  params.speech_dir = dir;
  sim::SimRobot robot(simtest::shipped_world("mary_lab.xml"), params, loop);
  loop.run_for(2.5);
  robot.speaker()->say("Hello, human");
  loop.run_for(1.0);
  robot.speaker()->say("Goodbye");
  const auto log = robot.sim_speaker().log();
  REQUIRE(log.size() == 2);
  CHECK(log[0].text == "Hello, human");
  CHECK(log[0].time == doctest::Approx(2.5));
  CHECK(log[1].time == doctest::Approx(3.5));
  if (sim::SimSpeaker::espeak_available()) {
    REQUIRE(robot.sim_speaker().wait_for_files(std::chrono::seconds(60)));  // a bound, not a delay
    for (const auto& said : log) {
      CHECK(said.wav.parent_path() == dir);
      CHECK(said.wav.extension() == ".wav");
      // The file is there and is a RIFF/WAVE file with samples, not just a name.
      REQUIRE(std::filesystem::is_regular_file(said.wav));
      CHECK(std::filesystem::file_size(said.wav) > 44);
      std::ifstream in(said.wav, std::ios::binary);
      char header[12] = {};
      in.read(header, sizeof header);
      CHECK(std::string(header, 4) == "RIFF");
      CHECK(std::string(header + 8, 4) == "WAVE");
    }
    CHECK(log[0].wav != log[1].wav);
  } else {
    CHECK(log[0].wav.empty());
  }
}

TEST_CASE("the in-memory world model holds the world file's objects and the live humans") {
  hal::VirtualLoop loop;
  const auto world = simtest::shipped_world("office.xml");
  sim::SimRobot robot(world, simtest::params_for(sim::PlatformKind::Differential, {1.5, 6.0, 0.0}), loop);
  auto* wm = robot.world();
  const auto walls = wm->by_class("wall_segment");
  CHECK(walls.size() == world.wall_segments.size());
  const auto seg = wm->object(101);
  REQUIRE(seg);
  CHECK(seg->shape == "plane");
  CHECK(seg->size == doctest::Approx(3.0));          // width
  CHECK(seg->shape_ratio == doctest::Approx(2.0 / 3.0));  // height / width (hal/wall_plane.hpp)
  const auto plane = hal::wall_plane(*seg);
  REQUIRE(plane);
  CHECK(plane->normal()[1] == doctest::Approx(1.0));  // corridor_south_west faces north, into the corridor
  CHECK(wm->by_class("place").size() == world.places.size());
  CHECK(wm->by_class("drink").size() == 4);
  CHECK(wm->object(205)->name == "stove");
  CHECK(wm->by_class("human").empty());  // nobody has come in yet
  loop.run_for(6.0);
  const auto humans = wm->by_class("human");
  REQUIRE(humans.size() == 1);
  CHECK(humans[0].name == "alice");
  const auto before = humans[0].pose.x;
  loop.run_for(2.0);
  CHECK(wm->object(301)->pose.x < before);  // walking west
  const auto self = wm->object(hal::kRobotId);
  REQUIRE(self);
  CHECK(self->pose.x == doctest::Approx(1.5).epsilon(0.1));
  // Textures: stored on an existing object; an unknown id or a broken image is an error.
  hal::Image img;
  img.width = 2;
  img.height = 1;
  img.bgr.assign(6, 7);
  CHECK(wm->store_texture(101, img).ok());
  CHECK(robot.sim_world().texture(101)->bgr == img.bgr);
  CHECK(wm->store_texture(999, img).error().message == "world model: no object 999 to store a texture on");
  img.bgr.resize(5);
  CHECK(!wm->store_texture(101, img).ok());
}
