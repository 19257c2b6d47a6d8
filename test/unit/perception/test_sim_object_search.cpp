// SIFT object search on frames from the simulator's camera renderer (hal/sim SimCamera): the PTU
// is pointed near the object, the agent finds it and places it in the world; the error includes
// the simulator's localisation error (the frame carries the robot's estimate, not the truth).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "actionpool/hal/camera_model.hpp"
#include "actionpool/hal/event_loop.hpp"
#include "actionpool/perception/attention_controller.hpp"
#include "actionpool/perception/object_search_agent.hpp"
#include "actionpool/perception/recording_sink.hpp"
#include "actionpool/sim/camera_view.hpp"
#include "actionpool/sim/sim_camera.hpp"
#include "actionpool/sim/simulator.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {

constexpr double kPxPerM = 400;  // texture resolution of the test camera (object pictures at 2x)

sim::World poster_world() {
  sim::World w;
  w.name = "object search room";
  w.walls = {{{0, 0}, {9, 0}}, {{9, 0}, {9, 6}}, {{9, 6}, {0, 6}}, {{0, 6}, {0, 0}}};
  sim::WorldObject o;
  o.id = 20;
  o.name = "poster";
  o.x = 6.0;
  o.y = 3.0;
  o.z = 0.85;
  o.yaw = std::numbers::pi;  // its picture faces -x, towards the robot's side of the room
  o.width = 0.4;
  o.depth = 0.02;
  o.height = 0.3;
  o.picture_seed = 7;
  w.objects.push_back(o);
  return w;
}

ObjectModel poster_model() {
  const cv::Mat pic = sim::generate_object_picture(7, static_cast<int>(std::lround(0.4 * 2 * kPxPerM)),
                                                   static_cast<int>(std::lround(0.3 * 2 * kPxPerM)));
  ObjectModelSpec spec;
  spec.object_id = 20;
  spec.name = "poster";
  spec.width_m = 0.4;
  spec.picture.width = pic.cols;
  spec.picture.height = pic.rows;
  spec.picture.bgr.assign(pic.data, pic.data + pic.total() * 3);
  auto r = ObjectModel::build(spec);
  REQUIRE(r.ok());
  return r.value();
}

}  // namespace

TEST_CASE("the object search agent finds the simulated object and places it") {
  const ObjectModel model = poster_model();
  struct Case {
    hal::Pose2 robot;
    double pan_offset, zoom;
  };
  const std::vector<Case> cases{{{4.3, 3.0, 0.0}, 0.05, 1},  {{3.5, 2.2, 0.3}, -0.08, 1}, {{3.0, 4.0, -0.5}, 0.1, 1},
                                {{2.5, 3.3, 0.0}, 0.0, 1},    {{1.5, 2.5, 0.2}, 0.03, 2},  {{4.0, 1.5, 1.2}, -0.05, 1}};
  const Eigen::Vector3d truth(6.0 - 0.01, 3.0, 0.85 + 0.15);  // the centre of the front face
  double sum = 0, worst = 0;
  int found = 0;
  for (const auto& c : cases) {
    hal::VirtualLoop loop;
    sim::SimParams params;
    params.seed = 5;
    params.start = c.robot;
    sim::Simulator sim(poster_world(), params, loop);
    sim::SimCamera camera(sim, kPxPerM);
    sim.start();
    const auto cam = sim.camera_truth();
    const double dx = truth.x() - cam.x, dy = truth.y() - cam.y;
    const double pan = std::atan2(dy, dx) - c.robot.theta + c.pan_offset;
    const double tilt = std::atan2(truth.z() - cam.z, std::hypot(dx, dy));
    sim.command_ptu(pan, tilt, c.zoom);
    loop.run_for(4.0);  // the PTU turns at its rate limits

    RecordingSink sink;
    ObjectSearchAgent agent(camera, sink, {model});
    AttentionController attention(loop);
    REQUIRE(attention.add(agent).ok());
    REQUIRE(attention.demand("object_search", "Action search_for_object").ok());
    loop.run_for(0.01);
    REQUIRE(attention.release("object_search", "Action search_for_object").ok());
    CAPTURE(c.robot.x);
    CAPTURE(c.robot.y);
    REQUIRE(agent.last_results().size() == 1);
    if (const auto* miss = std::get_if<SearchMiss>(&agent.last_results()[0])) {
      FAIL_CHECK("not found: " << miss->reason);
      continue;
    }
    const auto& s = std::get<ObjectSighting>(agent.last_results()[0]);
    REQUIRE(sink.observations().size() == 1);
    const auto& o = sink.observations()[0];
    CHECK(o.object_id == 20);
    const double err = (Eigen::Vector3d(o.x, o.y, o.z) - truth).norm();
    const double dist = std::hypot(dx, dy);
    const double sd = std::sqrt(o.var(0) + o.var(1) + o.var(2));
    MESSAGE("sim camera: distance=" << dist << " zoom=" << c.zoom << " inliers=" << s.inliers << " error_m=" << err
                                    << " stated_sd_m=" << sd);
    CHECK(err < 0.1 * dist + 0.05);  // 10% of the distance, plus the localisation error
    ++found;
    sum += err;
    worst = std::max(worst, err);
  }
  MESSAGE("sim camera object search: found=" << found << "/" << cases.size() << " mean_error_m=" << sum / std::max(1, found)
                                             << " max_error_m=" << worst);
  CHECK(found == static_cast<int>(cases.size()));
}

TEST_CASE("looking away from the object gives no observation") {
  hal::VirtualLoop loop;
  sim::SimParams params;
  params.start = {3.0, 3.0, 0.0};
  sim::Simulator sim(poster_world(), params, loop);
  sim::SimCamera camera(sim, kPxPerM);
  sim.start();
  sim.command_ptu(std::numbers::pi / 2, 0, 1);  // the left wall
  loop.run_for(3.0);
  RecordingSink sink;
  ObjectSearchAgent agent(camera, sink, {poster_model()});
  REQUIRE(agent.start(loop.now()).ok());
  REQUIRE(agent.step(loop.now()).ok());
  CHECK(sink.observations().empty());
  REQUIRE(std::holds_alternative<SearchMiss>(agent.last_results().at(0)));
}
