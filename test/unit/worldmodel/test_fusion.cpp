// Observations: the Gaussian product on pose, size and colour; Bayesian existence; the time of
// last evidence; measurements in another frame; refused observations change nothing.
#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <numbers>

#include "wm_fixture.hpp"

using doctest::Approx;

namespace {
wm::Observation at(wm::Id id, double t, double x, double y, double z, double vx, double vy, double vz,
                   wm::Id frame = wm::kWorldId) {
  wm::Observation o;
  o.object = id;
  o.time = t;
  o.position = wm::PositionMeasurement{wm::Gaussian3{{x, y, z}, {vx, 0, 0, 0, vy, 0, 0, 0, vz}}, frame};
  return o;
}

wm::Object prior(WmFixture& f, double var_x, double var_y, double var_z) {
  wm::Object o;
  o.node = wm::kWorldId;
  o.cls = "human";
  o.time = 1000;
  o.existence = 0.5;
  o.place_var = wm::PoseVariance{var_x, var_y, var_z, 0.1, 0.1, 0.1, 0, 0, 0};
  return f.model.create(o).value();
}
}  // namespace

TEST_CASE("Gaussian product, one dimension and three") {
  auto g = wm::fuse(wm::Gaussian1{1, 4}, wm::Gaussian1{3, 4});
  CHECK(g.mean == 2);
  CHECK(g.var == 2);
  g = wm::fuse(wm::Gaussian1{0, 1}, wm::Gaussian1{10, 4});
  CHECK(g.mean == Approx(2));
  CHECK(g.var == Approx(0.8));

  // Correlated prior: the product is (Σ1⁻¹ + Σ2⁻¹)⁻¹ (Σ1⁻¹ μ1 + Σ2⁻¹ μ2).
  wm::Gaussian3 a{{0, 0, 0}, {2, 1, 0, 1, 2, 0, 0, 0, 1}};
  wm::Gaussian3 b{{1, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
  auto p = wm::fuse(a, b);
  // Σ1⁻¹ = 1/3 [[2,-1],[-1,2]]; Σ1⁻¹+I = 1/3 [[5,-1],[-1,5]]; its inverse = 1/8 [[5,1],[1,5]]
  CHECK(p.cov[0] == Approx(5.0 / 8));
  CHECK(p.cov[1] == Approx(1.0 / 8));
  CHECK(p.cov[4] == Approx(5.0 / 8));
  CHECK(p.cov[8] == Approx(0.5));
  CHECK(p.mean[0] == Approx(5.0 / 8));
  CHECK(p.mean[1] == Approx(1.0 / 8));

  auto h = wm::fuse_angle(wm::Gaussian1{3.1, 1}, wm::Gaussian1{-3.1, 1});
  CHECK(std::abs(h.mean) == Approx(std::numbers::pi));  // across ±π, not through 0
  CHECK(h.var == Approx(0.5));
}

TEST_CASE("fusing two observations shrinks the variance as the Gaussian product says") {
  WmFixture f("fusion_two");
  auto h = prior(f, 1, 1, 1);
  auto r1 = f.model.observe(at(h.id, 1001, 2, 4, 0, 1, 3, 1));
  REQUIRE_MESSAGE(r1.ok(), r1.error().message);
  CHECK(r1->place.x == 1);       // (0·1 + 2·1) / 2
  CHECK(r1->place_var.x == 0.5);  // 1·1 / 2
  CHECK(r1->place.y == 1);       // (0·3 + 4·1) / 4
  CHECK(r1->place_var.y == 0.75);
  CHECK(r1->place_var.z == 0.5);
  CHECK(r1->time == 1001);
  CHECK(r1->world.pose.x == 1);

  auto r2 = f.model.observe(at(h.id, 1002, 2, 2, 0, 0.5, 0.75, 0.5));
  REQUIRE(r2.ok());
  CHECK(r2->place.x == 1.5);
  CHECK(r2->place_var.x == 0.25);
  CHECK(r2->place.y == 1.5);
  CHECK(r2->place_var.y == 0.375);
  CHECK(r2->place_var.z == 0.25);
  CHECK(r2->version == 3);
  CHECK(r2->time == 1002);
}

TEST_CASE("size, colour and heading fuse too; velocity is replaced") {
  WmFixture f("fusion_more");
  auto h = prior(f, 1, 1, 1);
  REQUIRE(f.model.update(h.id, [](wm::Object& o) {
    o.size = 0.4; o.size_var = 0.01; o.colour = 0.2; o.colour_var = 0.04; o.place_var.g = 0.5;
  }).ok());
  wm::Observation o;
  o.object = h.id;
  o.time = 1001;
  o.size = wm::Gaussian1{0.6, 0.01};
  o.colour = wm::Gaussian1{0.4, 0.04};
  o.heading = wm::Gaussian1{1.0, 0.5};
  o.velocity = wm::Velocity{0.3, -0.1, 0, 0};
  auto r = f.model.observe(o).value();
  CHECK(r.size == Approx(0.5));
  CHECK(r.size_var == Approx(0.005));
  CHECK(r.colour == Approx(0.3));
  CHECK(r.colour_var == Approx(0.02));
  CHECK(r.place.g == Approx(0.5));
  CHECK(r.place_var.g == Approx(0.25));
  CHECK(r.speed.x == 0.3);
  CHECK(r.speed.y == -0.1);
}

TEST_CASE("a measurement in the robot's frame is turned into the parent's frame first") {
  WmFixture f("fusion_frame");
  REQUIRE(f.model.update(wm::kRobotId, [](wm::Object& r) {
    r.place = wm::Pose{10, 0, 0, 0, 0, std::numbers::pi / 2};
    r.place_var = wm::PoseVariance{0, 0, 0, 0, 0, 0, 0, 0, 0};
  }).ok());
  auto h = prior(f, 4, 4, 4);
  // 1 m ahead of the robot, which faces +y: world (10, 1); the robot's x variance becomes world y.
  auto r = f.model.observe(at(h.id, 1001, 1, 0, 0, 1, 0.25, 1, wm::kRobotId));
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CHECK(r->place.x == Approx(10.0 * 4 / (4 + 0.25)).epsilon(1e-12));
  CHECK(r->place_var.x == Approx(4 * 0.25 / 4.25).epsilon(1e-12));
  CHECK(r->place.y == Approx(1.0 * 4 / (4 + 1)).epsilon(1e-12));
  CHECK(r->place_var.y == Approx(4 * 1 / 5.0).epsilon(1e-12));
}

TEST_CASE("the stored estimate is brought to the observation's time before fusing") {
  actionpool::test::PgTestDatabase db("fusion_predict");
  double now = 1000;
  wm::WorldModel::Options opt;
  opt.clock = [&] { return now; };
  opt.process_noise = 0.1;
  auto m = wm::WorldModel::open(db.url(), opt).value();
  wm::Object o;
  o.node = 0;
  o.time = 1000;
  o.place_var = wm::PoseVariance{1, 1, 1, 1, 1, 1, 0, 0, 0};
  o.speed = wm::Velocity{1, 0, 0, 0};
  auto h = m.create(o).value();
  auto r = m.observe(at(h.id, 1002, 2, 0, 0, 1.2, 1.2, 1.2)).value();
  // predicted: x = 2, var = 1 + 0.1·2 = 1.2; measured 2 with 1.2
  CHECK(r.place.x == Approx(2));
  CHECK(r.place_var.x == Approx(0.6));
  CHECK(r.place_var.y == Approx(1.2 * 1.2 / 2.4));
}

TEST_CASE("existence rises with detections and falls with misses (Bayes, Pd and Pfa)") {
  WmFixture f("fusion_existence");
  auto h = prior(f, 1, 1, 1);
  wm::ExistenceModel s{0.9, 0.1};
  double expected = 0.5, last = 0.5;
  for (int i = 0; i < 3; ++i) {
    wm::Observation o;
    o.object = h.id;
    o.time = 1001 + i;
    o.sensor = s;
    auto r = f.model.observe(o).value();
    expected = 0.9 * expected / (0.9 * expected + 0.1 * (1 - expected));
    CHECK(r.existence == Approx(expected).epsilon(1e-12));
    CHECK(r.existence > last);
    CHECK(r.time == 1001 + i);
    last = r.existence;
  }
  CHECK(last == Approx(0.9986301369863014));
  for (int i = 0; i < 3; ++i) {
    wm::Observation o;
    o.object = h.id;
    o.time = 1010 + i;
    o.detected = false;
    o.sensor = s;
    auto r = f.model.observe(o).value();
    expected = 0.1 * expected / (0.1 * expected + 0.9 * (1 - expected));
    CHECK(r.existence == Approx(expected).epsilon(1e-12));
    CHECK(r.existence < last);
    CHECK(r.time == 1003);  // a miss is no evidence of where it is
    last = r.existence;
  }
  CHECK(wm::update_existence(0.999, true, s) == Approx(0.999));  // clamped: can always come down again
}

TEST_CASE("refused observations change nothing; in a batch the others are applied") {
  WmFixture f("fusion_bad");
  auto h = prior(f, 1, 1, 1);
  const std::string before = f.fingerprint();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto refused = [&](wm::Observation o, const std::string& words) {
    auto r = f.model.observe(o);
    REQUIRE(!r.ok());
    CHECK(r.error().code == wm::ErrorCode::InvalidArgument);
    CHECK_MESSAGE(r.error().message.find(words) != std::string::npos, r.error().message);
    CHECK(f.fingerprint() == before);
  };
  refused(at(987654, 1001, 1, 1, 1, 1, 1, 1), "object 987654: the object does not exist");
  refused(at(h.id, 1001, nan, 1, 1, 1, 1, 1), "position is not a finite number");
  refused(at(h.id, 1001, 1, 1, 1, -1, 1, 1), "not symmetric positive semi-definite");
  refused(at(h.id, 1001, 1, 1, 1, 1, 1, 1, 5555), "frame 5555 does not exist");
  refused(at(h.id, 1001, 1, 1, 1, 1, 1, 1, h.id), "own frame");
  refused(at(0, 1001, 1, 1, 1, 1, 1, 1), "world (id 0)");
  auto bad_sensor = at(h.id, 1001, 1, 1, 1, 1, 1, 1);
  bad_sensor.sensor = wm::ExistenceModel{0.2, 0.3};
  refused(bad_sensor, "p_detect must exceed p_false_alarm");
  auto miss_with_data = at(h.id, 1001, 1, 1, 1, 1, 1, 1);
  miss_with_data.detected = false;
  refused(miss_with_data, "carries no measurement");
  auto bad_size = at(h.id, 1001, 1, 1, 1, 1, 1, 1);
  bad_size.size = wm::Gaussian1{-1, 0.1};
  refused(bad_size, "size is negative");

  std::vector<wm::Observation> batch{at(h.id, 1001, 2, 0, 0, 1, 1, 1), at(424242, 1001, 0, 0, 0, 1, 1, 1),
                                     at(h.id, 1001, nan, 0, 0, 1, 1, 1)};
  auto r = f.model.observe(batch, false).value();
  CHECK(r.applied == 1);
  REQUIRE(r.rejected.size() == 2);
  CHECK(r.rejected[0].first == 1);
  CHECK(r.rejected[1].first == 2);
  CHECK(f.model.get(h.id)->place.x == 1);
}

TEST_CASE("hue fuses on its circle: 0.95 and 0.05 give red (0.0), not cyan (0.5)") {
  auto g = wm::fuse_hue(wm::Gaussian1{0.95, 0.01}, wm::Gaussian1{0.05, 0.01});
  double d = std::abs(std::remainder(g.mean, 1.0));
  CHECK(d < 1e-12);
  CHECK(g.mean >= 0);
  CHECK(g.mean < 1);
  CHECK(g.var == Approx(0.005));
  auto h = wm::fuse_hue(wm::Gaussian1{0.9, 0.01}, wm::Gaussian1{0.2, 0.03});  // 0.9 + 0.25 · 0.3
  CHECK(h.mean == Approx(0.975).epsilon(1e-12));

  WmFixture f("fusion_hue");
  auto o = prior(f, 1, 1, 1);
  REQUIRE(f.model.update(o.id, [](wm::Object& x) { x.colour = 0.95; x.colour_var = 0.01; }).ok());
  wm::Observation obs;
  obs.object = o.id;
  obs.time = 1001;
  obs.colour = wm::Gaussian1{0.05, 0.01};
  auto r = f.model.observe(obs).value();
  CHECK(std::abs(std::remainder(r.colour, 1.0)) < 1e-12);
}

TEST_CASE("a heading measured in a rolled and pitched frame is the yaw of the full rotation") {
  WmFixture f("fusion_heading3d");
  wm::Object frame;
  frame.node = wm::kWorldId;
  frame.place = wm::Pose{0, 0, 0, 0.3, 0.2, 0.4};
  frame.place_var = wm::PoseVariance{0, 0, 0, 0, 0, 0, 0, 0, 0};
  frame = f.model.create(frame).value();
  wm::Object o;
  o.node = wm::kWorldId;
  o.time = 1000;
  o.place_var = wm::PoseVariance{1, 1, 1, 0.1, 0.1, 99.9, 0, 0, 0};  // heading unknown
  o = f.model.create(o).value();
  wm::Observation obs = at(o.id, 1001, 1, 0, 0, 0.01, 0.01, 0.01, frame.id);
  obs.heading = wm::Gaussian1{1.2, 0.01};
  auto r = f.model.observe(obs).value();
  auto yaw_of = [](double h) {
    Eigen::Matrix3d rw = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(h, Eigen::Vector3d::UnitZ()))
                             .toRotationMatrix();
    return std::atan2(rw(1, 0), rw(0, 0));
  };
  const double yaw = yaw_of(1.2);
  const double slope = (yaw_of(1.2 + 1e-6) - yaw_of(1.2 - 1e-6)) / 2e-6;  // dg/dh
  const double var_m = 0.01 * slope * slope;
  CHECK(std::abs(yaw - 1.6) > 0.01);  // the planar sum would be 0.4 + 1.2
  CHECK(r.place.g == Approx(yaw * 99.9 / (99.9 + var_m)).epsilon(1e-8));  // Kalman from 0, var 99.9
  CHECK(r.place_var.g == Approx(99.9 * var_m / (99.9 + var_m)).epsilon(1e-6));
}
