// Both shipped robots (Rolloottori in the office, MARY in her lab) drive, look and photograph in the
// simulator through the same uTasks an aPlan uses: the shipped PhotographObject Action is loaded
// from tasks/actions, its aPlan runs in the interpreter on the robot that the robot config's
// driver builds, and the outcome is read from the simulator's ground truth.
#include <doctest/doctest.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "actionpool/engine/interpreter.hpp"
#include "actionpool/hal/driver.hpp"
#include "actionpool/proto/robot_config.hpp"
#include "actionpool/proto/xml.hpp"
#include "actionpool/sim/sim_robot.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "actionpool/utasks/hal_utasks.hpp"

using namespace actionpool;

namespace {

const std::string kRoot = ACTIONPOOL_SOURCE_DIR;

struct Case {
  std::string robot_file;
  std::string place;  // where to stand
  long object;        // what to photograph
};

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

TEST_CASE("PhotographObject runs on both platforms: drive, point the camera, take a picture, speak") {
  const Case cases[] = {{"tasks/robots/rolloottori.xml", "stove_front", 205},
                        {"tasks/robots/mary.xml", "shelf_view", 602}};
  auto action = proto::load_action(kRoot + "/tasks/actions/PhotographObject.xml");
  INFO(action.diagnostics.str());
  REQUIRE(action);

  for (const auto& c : cases) {
    CAPTURE(c.robot_file);
    auto config = proto::load_robot_config(kRoot + "/" + c.robot_file);
    INFO(config.diagnostics.str());
    REQUIRE(config);
    hal::VirtualLoop loop;
    hal::DriverRegistry drivers;
    sim::register_driver(drivers);
    auto made = drivers.create(*config.value, loop);
    REQUIRE(made.ok());
    auto robot = std::move(made.value());
    auto* sim_robot = dynamic_cast<sim::SimRobot*>(robot.get());
    REQUIRE(sim_robot != nullptr);

    const auto& world = sim_robot->simulator().world();
    const sim::Place* place = nullptr;
    for (const auto& p : world.places) if (p.name == c.place) place = &p;
    REQUIRE(place != nullptr);
    const sim::WorldObject* object = nullptr;
    for (const auto& o : world.objects) if (o.id == c.object) object = &o;
    REQUIRE(object != nullptr);

    hal::UTaskRegistry registry;
    utasks::register_basic_utasks(registry);
    utasks::register_hal_utasks(registry);
    engine::Interpreter interpreter(loop, *robot, registry);
    proto::ValueMap params{{"var_x", place->x},
                           {"var_y", place->y},
                           {"var_theta", place->theta},
                           {"var_objectID", static_cast<std::int64_t>(c.object)},
                           {"var_handle", "photo_" + c.place},
                           {"var_text", std::string("I took a picture of the ") + object->name}};
    std::optional<engine::PlanResult> result;
    auto run = interpreter.start(action.value->plan, params, [&](engine::PlanResult r) { result = std::move(r); });
    REQUIRE(loop.run_until_true([&] { return result.has_value(); }, 600.0));
    INFO((result->error ? result->error->source + ": " + result->error->message : std::string("ok")));
    REQUIRE_FALSE(result->error);

    // the base is where the Action asked for (ground truth, not the robot's own estimate)
    const auto pose = sim_robot->simulator().true_pose();
    MESSAGE(c.robot_file << ": reached (" << pose.x << ", " << pose.y << ", " << pose.theta << ") at t=" << loop.now());
    CHECK(std::hypot(pose.x - place->x, pose.y - place->y) < 0.3);
    CHECK(std::abs(wrap(pose.theta - place->theta)) < 0.35);

    // the camera points at the object: PTU pan = bearing to the object in the robot frame
    const double bearing = wrap(std::atan2(object->y - pose.y, object->x - pose.x) - pose.theta);
    CHECK(std::abs(wrap(sim_robot->simulator().ptu().pan - bearing)) < 0.15);

    // a real picture is in the image store, taken during this run
    auto image = robot->images().get("photo_" + c.place);
    REQUIRE(image != nullptr);
    REQUIRE(image->width > 0);
    cv::Mat m(image->height, image->width, CV_8UC3, const_cast<std::uint8_t*>(image->bgr.data()));
    cv::Scalar mean, stddev;
    cv::meanStdDev(m, mean, stddev);
    CHECK(stddev[0] + stddev[1] + stddev[2] > 15.0);  // structure, not a blank frame
    const double stamp = result->returns.at("var_stamp").as_double().value();
    CHECK(stamp > 0.0);
    CHECK(stamp <= loop.now());

    // and said so
    auto said = sim_robot->sim_speaker().log();
    REQUIRE_FALSE(said.empty());
    CHECK(said.back().text == std::string("I took a picture of the ") + object->name);
  }
}
