// libFuzzer target for what the world model takes in without a database: an object (as an
// operator or a world file gives it) and an observation (as a perception agent sends it), built
// field by field from the fuzzer's bytes. validate() must refuse or accept without a sanitizer
// report; an accepted object must export as well-formed X3D with finite numbers, and an accepted
// observation must fuse into finite estimates.
#include <pugixml.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "actionpool/worldmodel/observation.hpp"
#include "actionpool/worldmodel/x3d.hpp"

namespace {

namespace wm = actionpool::worldmodel;

// Hands out the input as doubles, integers and strings until it runs out (then zeros).
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  double number() {
    double v = 0;
    take(&v, sizeof v);
    return v;
  }
  std::int64_t integer() {
    std::int64_t v = 0;
    take(&v, sizeof v);
    return v;
  }
  bool flag() { return (byte() & 1) != 0; }
  std::uint8_t byte() {
    std::uint8_t v = 0;
    take(&v, 1);
    return v;
  }
  std::string text() {
    const std::size_t n = byte() % 40;
    std::string s;
    for (std::size_t i = 0; i < n && p_ < end_; ++i) s += static_cast<char>(*p_++);
    return s;
  }

 private:
  void take(void* out, std::size_t n) {
    const std::size_t k = std::min<std::size_t>(n, static_cast<std::size_t>(end_ - p_));
    std::memcpy(out, p_, k);
    p_ += k;
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

// Small values often: the fuzzer then reaches the accepted paths, not only the refusals.
double value(Bytes& b) {
  const std::uint8_t mode = b.byte() % 4;
  if (mode == 0) return static_cast<double>(static_cast<std::int8_t>(b.byte())) / 8.0;
  if (mode == 1) return b.byte() / 255.0;
  return b.number();
}

wm::Object object(Bytes& b) {
  wm::Object o;
  o.id = b.flag() ? b.integer() : 2 + b.byte();
  o.name = b.text();
  o.cls = b.flag() ? b.text() : "object";
  o.node = b.flag() ? 0 : b.integer();
  o.place = wm::Pose{value(b), value(b), value(b), value(b), value(b), value(b)};
  o.place_var = wm::PoseVariance{std::fabs(value(b)), std::fabs(value(b)), std::fabs(value(b)), std::fabs(value(b)),
                                 std::fabs(value(b)), std::fabs(value(b)), value(b) / 16, value(b) / 16, value(b) / 16};
  static const char* shapes[] = {"cube", "box", "ball", "cone", "plane", "cylinder", "blob"};
  o.shape = shapes[b.byte() % 7];
  o.size = value(b);
  o.shape_ratio = value(b);
  if (b.flag()) o.weight = value(b);
  o.colour = value(b);
  o.speed = wm::Velocity{value(b), value(b), value(b), value(b)};
  o.time = value(b);
  for (int i = b.byte() % 3; i > 0; --i) o.associations.push_back(b.text());
  o.existence = value(b);
  return o;
}

wm::Observation observation(Bytes& b) {
  wm::Observation o;
  o.object = b.flag() ? b.integer() : 2;
  o.time = value(b);
  o.detected = b.flag();
  o.sensor = wm::ExistenceModel{value(b), value(b)};
  if (b.flag()) {
    wm::Gaussian3 g{{value(b), value(b), value(b)}, {}};
    const double v = std::fabs(value(b));
    g.cov = {v, 0, 0, 0, v, 0, 0, 0, v};
    o.position = wm::PositionMeasurement{g, b.flag() ? wm::kWorldId : b.integer()};
  }
  if (b.flag()) o.heading = wm::Gaussian1{value(b), std::fabs(value(b))};
  if (b.flag()) o.size = wm::Gaussian1{value(b), std::fabs(value(b))};
  if (b.flag()) o.velocity = wm::Velocity{value(b), value(b), value(b), value(b)};
  return o;
}

bool finite(const wm::Gaussian3& g) {
  for (double v : g.mean)
    if (!std::isfinite(v)) return false;
  for (double v : g.cov)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const wm::Object o = object(b);
  if (wm::validate(o).ok()) {
    wm::Snapshot snap;
    wm::Object world;
    world.id = wm::kWorldId;
    world.name = "world";
    snap.objects.push_back(world);
    wm::Object placed = o;
    placed.node = wm::kWorldId;
    placed.world.pose = placed.place;
    snap.objects.push_back(placed);
    const auto doc = wm::to_x3d(snap);
    pugi::xml_document parsed;
    if (!parsed.load_buffer(doc.xml.data(), doc.xml.size())) std::abort();  // well-formed X3D
  }
  const wm::Observation obs = observation(b);
  if (wm::validate(obs).ok() && obs.position) {
    const wm::Gaussian3 prior{{value(b), value(b), value(b)}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
    if (std::fabs(prior.mean[0]) <= wm::kMaxCoordinate && std::fabs(prior.mean[1]) <= wm::kMaxCoordinate &&
        std::fabs(prior.mean[2]) <= wm::kMaxCoordinate && !finite(wm::fuse(prior, obs.position->position)))
      std::abort();  // an accepted measurement fuses into a finite estimate
    const double p = wm::update_existence(0.5, obs.detected, obs.sensor, 1e-3);
    if (!(p >= 1e-3 && p <= 1 - 1e-3)) std::abort();
  }
  return 0;
}
