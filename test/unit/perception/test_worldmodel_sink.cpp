// The perception agents writing into the real world model (PostgreSQL, services/worldmodel)
// through WorldModelSink: the robot pose onto object 1, a tracked human as a new "human" object,
// a wall texture as its front picture; refused observations are errors that name the object.
#include <doctest/doctest.h>

#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "actionpool/hal/resource.hpp"
#include "actionpool/perception/human_detector.hpp"
#include "actionpool/perception/pose_forwarder.hpp"
#include "actionpool/perception/texture_writer.hpp"
#include "actionpool/perception/worldmodel_sink.hpp"
#include "pg_cluster.hpp"
#include "synthetic_world.hpp"

using namespace actionpool;
using namespace actionpool::perception;
namespace wm = actionpool::worldmodel;

namespace {
struct Fixture {
  test::PgTestDatabase db{"perception"};
  double clock = 100.0;
  wm::WorldModel model = open();
  wm::WorldModel open() {
    wm::WorldModel::Options o;
    o.clock = [this] { return clock; };
    auto m = wm::WorldModel::open(db.url(), o);
    if (!m.ok()) FAIL("opening the world model: " << m.error().message);
    return std::move(m.value());
  }
};

struct FixedLocalization final : hal::Localization {
  hal::PoseEstimate est;
  hal::PoseEstimate pose() const override { return est; }
};
struct ScriptedLaser final : hal::Laser {
  hal::LaserScan next;
  hal::LaserScan scan() const override { return next; }
};
}  // namespace

TEST_CASE("the pose forwarder updates the robot object") {
  Fixture f;
  WorldModelSink sink(f.model);
  FixedLocalization loc;
  loc.est.stamp = 101;
  loc.est.pose = {2.0, 3.0, 0.5};
  loc.est.covariance = {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.004};
  loc.est.velocity = {0.3, 0.1, 0.05};
  PoseForwarder pose(loc, sink);
  REQUIRE(pose.start(101).ok());
  REQUIRE(pose.step(101).ok());
  CHECK(sink.pending() == 0);  // flushed with the frame
  auto robot = f.model.get(hal::kRobotId);
  REQUIRE(robot.ok());
  // The localisation estimate replaces the stored pose (it is a filter's output, not a raw measurement).
  CHECK(robot->place_var.x == doctest::Approx(0.01));
  CHECK(robot->world.pose.x == doctest::Approx(2.0).epsilon(0.01));
  CHECK(robot->world.pose.y == doctest::Approx(3.0).epsilon(0.01));
  CHECK(robot->speed.x == doctest::Approx(0.3));
  CHECK(robot->time == doctest::Approx(101));
}

TEST_CASE("a tracked human becomes a human object that follows the track") {
  Fixture f;
  WorldModelSink sink(f.model);
  ScriptedLaser laser;
  LaserHumanDetector det(laser, sink);
  REQUIRE(det.start(0).ok());
  std::mt19937 rng(8);
  synth::Scene room;
  room.walls = synth::room(8, 6);
  synth::Walker w{{2.0, 0.5}, {2.0, 5.5}, 1.0, 0.0};
  for (int k = 0; k < 40; ++k) {
    const double t = 100 + k * 0.1;
    synth::Scene scene = room;
    for (const auto& leg : w.legs(t - 100)) scene.circles.push_back(leg);
    laser.next = synth::cast(scene, {0.5, 3.0, 0.0}, t, rng);
    const auto e = det.step(t);
    REQUIRE_MESSAGE(e.ok(), (e.ok() ? std::string() : e.error().message));
  }
  auto humans = f.model.by_class("human");
  REQUIRE(humans.ok());
  REQUIRE(humans->size() == 1);
  const auto& h = humans->front();
  CHECK(h.name.rfind("laser_humans/", 0) == 0);
  CHECK(sink.created() == 1);
  const auto truth = w.centre(3.9);
  CHECK(std::hypot(h.world.pose.x - truth.x(), h.world.pose.y - truth.y()) < 0.2);
  CHECK(h.speed.y > 0.5);
  CHECK(h.existence > 0.8);
  CHECK(h.time == doctest::Approx(103.9));
  // A second sink (a restarted perception process) finds the object by its key.
  WorldModelSink again(f.model);
  ObjectObservation o;
  o.track_key = h.name;
  o.cls = "human";
  o.stamp = 104;
  o.x = truth.x();
  o.y = truth.y();
  o.set_cov(0, 0, 0.01);
  o.set_cov(1, 1, 0.01);
  auto id = again.observe(o);
  REQUIRE(id.ok());
  CHECK(id.value() == h.id);
  CHECK(again.created() == 0);
  CHECK(again.flush().ok());
}

TEST_CASE("a stitched wall image becomes the wall's front picture") {
  Fixture f;
  wm::Object wall;
  wall.name = "wall_a";
  wall.cls = "wall_segment";
  wall.node = wm::kWorldId;
  wall.shape = "plane";
  auto created = f.model.create(wall);
  REQUIRE(created.ok());
  WorldModelSink sink(f.model);
  TextureWriter writer(sink);
  cv::Mat img(300, 600, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));  // incompressible: exercises the size limit
  cv::Mat big;
  cv::resize(img, big, cv::Size(2400, 1200), 0, 0, cv::INTER_NEAREST);
  hal::Image stitched;
  stitched.width = big.cols;
  stitched.height = big.rows;
  stitched.bgr.assign(big.data, big.data + big.total() * 3);
  REQUIRE(writer.submit({created->id, true, stitched, 4.0, 2.0}).ok());
  REQUIRE(writer.start(0).ok());
  const auto e = writer.step(0);
  REQUIRE_MESSAGE(e.ok(), (e.ok() ? std::string() : e.error().message));
  CHECK(writer.written() == 1);
  auto pic = f.model.picture(created->id, wm::PictureSide::Front);
  REQUIRE(pic.ok());
  CHECK(pic->format == wm::PictureFormat::Jpeg);
  CHECK(pic->bytes.size() <= wm::kMaxPictureBytes);
  const cv::Mat decoded = cv::imdecode(pic->bytes, cv::IMREAD_COLOR);
  REQUIRE_FALSE(decoded.empty());
  CHECK(decoded.cols == 2 * decoded.rows);  // the wall's 4 m x 2 m
}

TEST_CASE("refused observations are errors naming the object; the rest is applied") {
  Fixture f;
  wm::Object cup;
  cup.name = "cup";
  cup.node = wm::kWorldId;  // pose unknown: variances 99.9
  auto created = f.model.create(cup);
  REQUIRE(created.ok());
  WorldModelSink sink(f.model);
  ObjectObservation bad;
  bad.object_id = 999;
  bad.cls = "object";
  bad.stamp = 100;
  bad.set_cov(0, 0, 0.1);
  bad.set_cov(1, 1, 0.1);
  ObjectObservation good = bad;
  good.object_id = created->id;
  good.x = 1.5;
  REQUIRE(sink.observe(bad).ok());
  REQUIRE(sink.observe(good).ok());
  const auto e = sink.flush();
  REQUIRE(!e.ok());
  CHECK(e.error().message.find("1 of 2 observations refused; first (object 999)") == 0);
  auto stored = f.model.get(created->id);
  REQUIRE(stored.ok());
  CHECK(stored->world.pose.x == doctest::Approx(1.5).epsilon(0.01));  // fused: the measurement dominates

  ObjectObservation nan = good;
  nan.x = std::nan("");
  auto r = sink.observe(nan);
  REQUIRE(!r.ok());
  CHECK(r.error().message == "observation of object " + std::to_string(created->id) + " has a non-finite value");
  ObjectObservation miss;
  miss.track_key = "laser_humans/77";
  miss.cls = "human";
  miss.evidence = Evidence::Missed;
  r = sink.observe(miss);
  REQUIRE(!r.ok());
  CHECK(r.error().message == "a miss for track 'laser_humans/77', which the world model has no object for");
  CHECK(sink.pending() == 0);
}

TEST_CASE("a human out of view keeps its last sighting as time while its estimate coasts") {
  // Issue 14, point 11: the tracker's coasting estimate, uncertainty grown, no existence evidence.
  Fixture f;
  WorldModelSink sink(f.model);
  ObjectObservation o;
  o.track_key = "laser_humans/77";
  o.cls = "human";
  o.stamp = 100;
  o.x = 2;
  o.y = 1;
  o.set_cov(0, 0, 0.01);
  o.set_cov(1, 1, 0.01);
  o.existence = 0.9;
  o.filtered = true;
  REQUIRE(sink.observe(o).ok());
  REQUIRE(sink.flush().ok());
  o.stamp = 102;
  o.x = 3;
  o.set_cov(0, 0, 0.6);
  o.set_cov(1, 1, 0.6);
  o.evidence = Evidence::OutOfView;
  REQUIRE(sink.observe(o).ok());
  REQUIRE(sink.flush().ok());
  auto h = f.model.by_name("laser_humans/77").value();
  REQUIRE(h.size() == 1);
  CHECK(h[0].time == doctest::Approx(100));    // last seen
  CHECK(h[0].place.x == doctest::Approx(3));   // where it is believed to be now
  CHECK(h[0].place_var.x == doctest::Approx(0.6));
  CHECK(h[0].existence == doctest::Approx(0.9));
}
