// Camera object search (thesis Ch. 7.1.2) on synthetic renders: SIFT reference from several views,
// ratio test + RANSAC, distance from the feature scale ratio, bearing from the image centre, PTU
// and robot pose. Renders are our own (synthetic_camera.hpp) through hal::camera_model.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "actionpool/perception/object_search.hpp"
#include "actionpool/perception/object_search_agent.hpp"
#include "actionpool/perception/recording_sink.hpp"
#include "synthetic_camera.hpp"

using namespace actionpool;
using namespace actionpool::perception;

namespace {

constexpr double kWidth = 0.4;  // the object picture is 40 cm wide

const ObjectModel& model() {
  static const ObjectModel m = [] {
    ObjectModelSpec spec;
    spec.object_id = 42;
    spec.name = "poster";
    spec.picture = synth::to_hal(synth::textured_picture(5));
    spec.width_m = kWidth;
    auto r = ObjectModel::build(spec);
    REQUIRE(r.ok());
    return r.value();
  }();
  return m;
}

hal::Image camera_frame(hal::Pose2 robot, double pan, double tilt, double hfov = 45 * std::numbers::pi / 180) {
  hal::Image f;
  f.width = 640;
  f.height = 480;
  f.robot_pose = robot;
  f.pan = pan;
  f.tilt = tilt;
  f.hfov = hfov;
  f.camera_height = 1.0;
  f.ptu_in_robot = {0.1, 0.0, 0.0};
  f.stamp = 3.0;
  return f;
}

struct Case {
  double distance, bearing_offset, slant, pan;
};

}  // namespace

TEST_CASE("the reference keeps features that are stable over several views") {
  const auto& m = model();
  CHECK(m.views() == 7);  // frontal + 2 scales + 2 rotations + 2 slants
  CHECK(m.reference_points() >= 30);
  CHECK(m.descriptors() > m.reference_points());  // view alternatives
  CHECK(m.height_m() == doctest::Approx(0.3));
  MESSAGE("reference: points=" << m.reference_points() << " descriptors=" << m.descriptors());
}

TEST_CASE("bad reference pictures are refused with the reason") {
  ObjectModelSpec spec;
  spec.name = "blank";
  spec.width_m = 0.3;
  auto r = ObjectModel::build(spec);
  REQUIRE(!r.ok());
  CHECK(r.error().message == "object model 'blank': image is 0x0");
  spec.picture = synth::to_hal(cv::Mat(100, 100, CV_8UC3, cv::Scalar(128, 128, 128)));
  r = ObjectModel::build(spec);
  REQUIRE(!r.ok());
  CHECK(r.error().message.find("it needs texture") != std::string::npos);
  spec.picture = synth::to_hal(synth::textured_picture(1));
  spec.width_m = -1;
  r = ObjectModel::build(spec);
  REQUIRE(!r.ok());
  CHECK(r.error().message.find("width_m must be > 0") != std::string::npos);
  spec.width_m = 0.3;
  spec.picture.bgr.pop_back();
  r = ObjectModel::build(spec);
  REQUIRE(!r.ok());
  CHECK(r.error().message.find("not width*height*3") != std::string::npos);
}

TEST_CASE("the object is found and placed from scale ratio and bearing") {
  const cv::Mat picture = synth::textured_picture(5);
  const hal::Pose2 robot{1.0, 2.0, 0.4};
  const std::vector<Case> cases{{1.5, 0.0, 0.0, 0.0},  {2.0, 0.1, 0.3, 0.0},    {2.5, -0.15, -0.4, 0.3},
                                {3.0, 0.05, 0.5, -0.5}, {3.5, 0.0, 0.0, 1.2},   {2.0, 0.2, -0.6, 2.0}};
  double worst = 0, sum = 0, worst_rel_depth = 0;
  int n = 0;
  for (const auto& c : cases) {
    CAPTURE(c.distance);
    CAPTURE(c.slant);
    // The object sits at `distance` from the camera, a little off the optical axis, facing back
    // towards the camera turned by `slant`.
    auto frame = camera_frame(robot, c.pan, 0.0);
    const auto cam = hal::camera_model(frame);
    const double dir = cam.yaw + c.bearing_offset;
    const double ox = cam.position[0] + c.distance * std::cos(dir), oy = cam.position[1] + c.distance * std::sin(dir);
    const double oz = 1.1;
    synth::render_picture(frame, picture, kWidth, ox, oy, oz, dir + std::numbers::pi + c.slant);
    auto feats = ImageFeatures::extract(frame);
    REQUIRE(feats.ok());
    const auto res = find_object(model(), feats.value(), frame);
    if (const auto* miss = std::get_if<SearchMiss>(&res)) FAIL_CHECK("not found: " << miss->reason);
    REQUIRE(std::holds_alternative<ObjectSighting>(res));
    const auto& s = std::get<ObjectSighting>(res);
    const double err = std::hypot(s.x - ox, s.y - oy, s.z - oz);
    MESSAGE("distance=" << c.distance << " slant=" << c.slant << " inliers=" << s.inliers << " depth=" << s.depth
                        << " error_m=" << err << " sd_m=" << std::sqrt(s.covariance[0] + s.covariance[4] + s.covariance[8]));
    CHECK(err < 0.1 * c.distance);
    // The stated uncertainty covers the error (3 sigma).
    CHECK(err < 3 * std::sqrt(s.covariance[0] + s.covariance[4] + s.covariance[8]) + 0.02);
    CHECK(std::abs(std::remainder(s.bearing - dir, 2 * std::numbers::pi)) < 0.02);
    worst = std::max(worst, err);
    worst_rel_depth = std::max(worst_rel_depth, std::abs(s.depth * 1.0 - c.distance * std::cos(c.bearing_offset)) / c.distance);
    sum += err;
    ++n;
  }
  MESSAGE("synthetic renders: mean_error_m=" << sum / n << " max_error_m=" << worst << " max_rel_depth_error=" << worst_rel_depth);
}

TEST_CASE("a frame without the object is a miss with a reason") {
  auto frame = camera_frame({0, 0, 0}, 0, 0);
  synth::render_picture(frame, synth::textured_picture(77), kWidth, 2.0, 0.0, 1.0, std::numbers::pi);
  auto feats = ImageFeatures::extract(frame);
  REQUIRE(feats.ok());
  CHECK(feats.value().size() > 20);
  const auto res = find_object(model(), feats.value(), frame);
  REQUIRE(std::holds_alternative<SearchMiss>(res));
  CHECK_FALSE(std::get<SearchMiss>(res).reason.empty());
  hal::Image broken = frame;
  broken.bgr.resize(10);
  auto bad = ImageFeatures::extract(broken);
  REQUIRE(!bad.ok());
  CHECK(bad.error().message.find("camera frame:") == 0);
}

TEST_CASE("the search agent writes the sighting as an observation of the model's object") {
  struct ScriptedCamera final : hal::Camera {
    hal::Image frame;
    hal::Image capture() override { return frame; }
  } camera;
  camera.frame = camera_frame({0.5, -1.0, 1.0}, -0.3, 0.05);
  const auto cam = hal::camera_model(camera.frame);
  const double ox = cam.position[0] + 2.2 * std::cos(cam.yaw), oy = cam.position[1] + 2.2 * std::sin(cam.yaw);
  synth::render_picture(camera.frame, synth::textured_picture(5), kWidth, ox, oy, 1.1, cam.yaw + std::numbers::pi);
  RecordingSink sink;
  ObjectSearchAgent agent(camera, sink, {model()});
  REQUIRE(agent.start(0).ok());
  REQUIRE(agent.step(0).ok());
  REQUIRE(sink.observations().size() == 1);
  const auto& o = sink.observations()[0];
  CHECK(o.object_id == 42);
  CHECK(o.cls == "object");
  CHECK(o.name == "poster");
  CHECK(o.stamp == 3.0);
  CHECK(std::hypot(o.x - ox, o.y - oy) < 0.2);
  CHECK(o.var(0) > 0);
  CHECK(o.existence > 0.9);
  CHECK(sink.flushes() == 1);
}

TEST_CASE("an object the world model puts in the frame but that is not found is reported missed") {
  struct MapLocator final : hal::ObjectLocator {
    std::optional<hal::ObjectPose> pose;
    std::optional<hal::ObjectPose> locate(proto::Id id) const override { return id == 42 ? pose : std::nullopt; }
  } locator;
  struct ScriptedCamera final : hal::Camera {
    hal::Image frame;
    hal::Image capture() override { return frame; }
  } camera;
  camera.frame = camera_frame({0.0, 0.0, 0.0}, 0.0, 0.0);
  synth::render_picture(camera.frame, synth::textured_picture(77), kWidth, 2.0, 0.0, 1.0, std::numbers::pi);  // another picture
  RecordingSink sink;
  ObjectSearchAgent agent(camera, sink, {model()}, SearchParams{}, 0.5, &locator);
  REQUIRE(agent.start(0).ok());

  locator.pose = hal::ObjectPose{2.5, 0.2, 1.0};  // in front of the camera, ~120 px wide
  REQUIRE(agent.step(0).ok());
  REQUIRE(sink.observations().size() == 1);
  CHECK(sink.observations()[0].evidence == Evidence::Missed);
  CHECK(sink.observations()[0].object_id == 42);
  CHECK(sink.observations()[0].p_detect == doctest::Approx(0.6));

  for (const auto& elsewhere : {hal::ObjectPose{-2.0, 0.0, 1.0},    // behind the camera
                                hal::ObjectPose{1.0, 3.0, 1.0},     // outside the field of view
                                hal::ObjectPose{12.0, 0.0, 1.0}}) {  // too far to be found (26 px)
    sink.clear();
    locator.pose = elsewhere;
    REQUIRE(agent.step(1).ok());
    CHECK(sink.observations().empty());
  }
  sink.clear();
  locator.pose.reset();  // unknown to the world model
  REQUIRE(agent.step(2).ok());
  CHECK(sink.observations().empty());
}
