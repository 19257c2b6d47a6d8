// Object pictures (textures): JPEG and PNG by magic bytes, a size limit, round trip; anything
// else is refused and changes nothing. Also the hal::WorldAccess adapter over the world model.
#include <cmath>
#include <numbers>

#include "actionpool/worldmodel/world_access.hpp"
#include "wm_fixture.hpp"

namespace hal = actionpool::hal;

namespace {
hal::Image gradient(int w, int h) {
  hal::Image img;
  img.width = w;
  img.height = h;
  img.bgr.resize(static_cast<std::size_t>(w * h * 3));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto* p = &img.bgr[static_cast<std::size_t>((y * w + x) * 3)];
      p[0] = static_cast<std::uint8_t>(x * 255 / w);
      p[1] = static_cast<std::uint8_t>(y * 255 / h);
      p[2] = static_cast<std::uint8_t>((x ^ y) & 0xFF);
    }
  return img;
}

const std::vector<std::uint8_t> kPng = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
}  // namespace

TEST_CASE("front and back pictures round-trip; the flags and the version follow") {
  WmFixture f("pic_roundtrip");
  auto wall = f.make("wall", 0, 1, 1);
  auto jpeg = wm::encode_jpeg(gradient(64, 48)).value();
  CHECK(wm::detect_picture_format(jpeg) == wm::PictureFormat::Jpeg);
  REQUIRE(f.model.set_picture(wall.id, wm::PictureSide::Front, jpeg).ok());
  REQUIRE(f.model.set_picture(wall.id, wm::PictureSide::Back, kPng).ok());
  auto o = f.model.get(wall.id).value();
  CHECK(o.has_pic_front);
  CHECK(o.has_pic_back);
  CHECK(o.version == 3);
  auto front = f.model.picture(wall.id, wm::PictureSide::Front).value();
  CHECK(front.format == wm::PictureFormat::Jpeg);
  CHECK(front.bytes == jpeg);
  auto back = f.model.picture(wall.id, wm::PictureSide::Back).value();
  CHECK(back.format == wm::PictureFormat::Png);
  CHECK(back.bytes == kPng);

  REQUIRE(f.model.clear_picture(wall.id, wm::PictureSide::Back).ok());
  auto none = f.model.picture(wall.id, wm::PictureSide::Back);
  REQUIRE(!none.ok());
  CHECK(none.error().code == wm::ErrorCode::NotFound);
  CHECK(none.error().message == "object " + std::to_string(wall.id) + " has no pic_back");
}

TEST_CASE("oversized, empty and non-image pictures and unknown ids are refused and change nothing") {
  WmFixture f("pic_bad");
  auto wall = f.make("wall", 0, 1, 1);
  REQUIRE(f.model.set_picture(wall.id, wm::PictureSide::Front, kPng).ok());
  const std::string before = f.fingerprint();
  auto refused = [&](wm::Id id, const std::vector<std::uint8_t>& bytes, wm::ErrorCode code, const std::string& words) {
    auto e = f.model.set_picture(id, wm::PictureSide::Front, bytes);
    REQUIRE(!e.ok());
    CHECK(e.error().code == code);
    CHECK_MESSAGE(e.error().message.find(words) != std::string::npos, e.error().message);
    CHECK(f.fingerprint() == before);
  };
  std::vector<std::uint8_t> big(wm::kMaxPictureBytes + 1, 0);
  big[0] = 0xFF; big[1] = 0xD8; big[2] = 0xFF;
  refused(wall.id, big, wm::ErrorCode::InvalidArgument, "more than the limit of 1048576");
  refused(wall.id, {'G', 'I', 'F', '8', '9', 'a'}, wm::ErrorCode::InvalidArgument, "neither JPEG nor PNG");
  refused(wall.id, {}, wm::ErrorCode::InvalidArgument, "picture is empty");
  refused(424242, kPng, wm::ErrorCode::NotFound, "object 424242 does not exist");
  CHECK(!f.model.picture(424242, wm::PictureSide::Front).ok());
  CHECK(f.model.picture(wall.id, wm::PictureSide::Front)->bytes == kPng);
}

TEST_CASE("hal::WorldAccess: world-frame objects extrapolated to now, camera images stored as textures") {
  actionpool::test::PgTestDatabase db("pic_access");
  double now = 1000;
  wm::WorldModel::Options opt;
  opt.clock = [&] { return now; };
  auto access = wm::WorldModelAccess::open(db.url(), opt).value();
  auto m = wm::WorldModel::open(db.url(), opt).value();
  REQUIRE(m.update(wm::kRobotId, [](wm::Object& r) { r.place = wm::Pose{1, 2, 0, 0, 0, std::numbers::pi / 2}; }).ok());
  wm::Object h;
  h.node = 0;
  h.cls = "human";
  h.name = "alice";
  h.place = wm::Pose{4, 0, 0, 0, 0, 0};
  h.place_var = wm::PoseVariance{0.1, 0.2, 0.3, 0, 0, 0, 0, 0, 0};
  h.speed = wm::Velocity{0.5, 0, 0, 0};
  h.time = 1000;
  auto alice = m.create(h).value();
  wm::Object t;
  t.node = wm::kRobotId;
  t.place = wm::Pose{1, 0, 0.5, 0, 0, 0};
  t.shape = "box";
  auto tray = m.create(t).value();

  now = 1002;
  auto a = access->object(alice.id);
  REQUIRE(a);
  CHECK(a->name == "alice");
  CHECK(a->cls == "human");
  CHECK(a->pose.x == doctest::Approx(5));  // 4 + 0.5 m/s · 2 s
  CHECK(a->pose.var_y == doctest::Approx(0.2));
  CHECK(a->pose.stamp == 1000);
  auto tr = access->locate(tray.id);  // through the robot: world (1, 3, 0.5)
  REQUIRE(tr);
  CHECK(tr->x == doctest::Approx(1));
  CHECK(tr->y == doctest::Approx(3));
  CHECK(tr->yaw == doctest::Approx(std::numbers::pi / 2));
  CHECK(!access->object(777777));
  auto humans = access->by_class("human");
  REQUIRE(humans.size() == 1);
  CHECK(humans[0].id == alice.id);

  auto img = gradient(320, 240);
  CHECK(access->store_texture(alice.id, img, true).ok());
  auto pic = m.picture(alice.id, wm::PictureSide::Front).value();
  CHECK(pic.format == wm::PictureFormat::Jpeg);
  CHECK(pic.bytes.size() > 100);
  auto missing = access->store_texture(777777, img, true);
  REQUIRE(!missing.ok());
  CHECK(missing.error().message.find("object 777777 does not exist") != std::string::npos);
  hal::Image broken = img;
  broken.bgr.resize(10);
  auto bad = access->store_texture(alice.id, broken, false);
  REQUIRE(!bad.ok());
  CHECK(bad.error().message.find("320x240 but has 10 bytes") != std::string::npos);
  CHECK(!m.picture(alice.id, wm::PictureSide::Back).ok());

  // A big noisy image still fits: quality and size come down until it does.
  hal::Image noisy = gradient(1600, 1200);
  std::uint32_t s = 1;
  for (auto& b : noisy.bgr) b = static_cast<std::uint8_t>((s = s * 1664525u + 1013904223u) >> 24);
  auto fitted = wm::encode_jpeg(noisy, 100000).value();
  CHECK(fitted.size() <= 100000);
}
