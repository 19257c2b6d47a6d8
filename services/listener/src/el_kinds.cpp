#include <algorithm>
#include <charconv>
#include <cmath>

#include "actionpool/listener/el_kind.hpp"

namespace actionpool::listener {

namespace {

using wire::wm::ObjectRecord;

constexpr std::string_view kHumanAgent = "laser_human_detector";
constexpr std::string_view kPoseAgent = "pose_forwarder";
constexpr std::string_view kSearchAgent = "object_search";

proto::Error el_error(const ElContext& c, std::string message) {
  return proto::Error{std::move(message), proto::Severity::Recoverable, "EL " + c.spec.kind, proto::ErrorCode::NotFound};
}

wire::wm::Place world_pose(const ObjectRecord& o) {
  if (o.world) return o.world->pose;
  return o.place;  // a replica object without a world pose is under the world frame
}

double distance(const ObjectRecord& a, const ObjectRecord& b) {
  const auto p = world_pose(a), q = world_pose(b);
  return std::hypot(p.x - q.x, p.y - q.y);
}

bool is_human(const ObjectRecord& o) { return o.cls == "human" && o.existence >= 0.5; }

proto::Result<const ObjectRecord*> object(const ElContext& c, Id id) {
  auto it = c.world.find(id);
  if (it == c.world.end()) return el_error(c, "no object " + std::to_string(id) + " in the world model");
  return &it->second;
}

// The EL's object, or `fallback` when it names none.
proto::Result<const ObjectRecord*> subject(const ElContext& c, Id fallback) {
  return object(c, c.spec.object.value_or(fallback));
}

const ObjectRecord* nearest_human(const ElContext& c, const ObjectRecord& to) {
  const ObjectRecord* best = nullptr;
  double d = kFar;
  for (const auto& [id, o] : c.world)
    if (is_human(o) && id != to.id && distance(o, to) < d) {
      d = distance(o, to);
      best = &o;
    }
  return best;
}

// The EL's human: its object, else the nearest human to the robot (nullptr: nobody).
proto::Result<const ObjectRecord*> the_human(const ElContext& c) {
  if (c.spec.object) return object(c, *c.spec.object);
  auto robot = object(c, 1);
  if (!robot.ok()) return robot.error();
  return nearest_human(c, *robot.value());
}

const std::vector<std::string> kHumanDemands{std::string(kHumanAgent), std::string(kPoseAgent)};

class HumanTooClose final : public ElKind {
 public:
  proto::Result<double> evaluate(const ElContext& c) override {
    auto to = subject(c, 1);
    if (!to.ok()) return to.error();
    const ObjectRecord* h = nearest_human(c, *to.value());
    return h ? distance(*h, *to.value()) : kFar;
  }
  std::vector<std::string> demands() const override { return kHumanDemands; }
};

class HumanTooFar final : public ElKind {
 public:
  proto::Result<double> evaluate(const ElContext& c) override {
    auto robot = object(c, 1);
    if (!robot.ok()) return robot.error();
    auto h = the_human(c);
    if (!h.ok()) return h.error();
    return h.value() ? distance(*h.value(), *robot.value()) : kFar;
  }
  std::vector<std::string> demands() const override { return kHumanDemands; }
};

class HumanStopped final : public ElKind {
 public:
  proto::Result<double> evaluate(const ElContext& c) override {
    auto h = the_human(c);
    if (!h.ok()) return h.error();
    if (!h.value()) return el_error(c, "no human in the world model");
    return std::hypot(h.value()->speed.x, h.value()->speed.y);
  }
  std::vector<std::string> demands() const override { return kHumanDemands; }
};

class HumanEntered final : public ElKind {
 public:
  proto::Result<double> evaluate(const ElContext& c) override {
    const ObjectRecord* place = nullptr;
    if (c.spec.object) {
      auto p = object(c, *c.spec.object);
      if (!p.ok()) return p.error();
      place = p.value();
    }
    double n = 0;
    for (const auto& [id, o] : c.world)
      if (is_human(o) && (!place || distance(o, *place) <= 1.5 * place->size)) n += 1;
    return n;
  }
  std::vector<std::string> demands() const override { return kHumanDemands; }
};

class ObjectFound final : public ElKind {
 public:
  proto::Result<double> evaluate(const ElContext& c) override {
    if (!c.spec.object) return 0.0;
    auto it = c.world.find(*c.spec.object);
    return it == c.world.end() ? 0.0 : it->second.existence;
  }
  std::vector<std::string> demands() const override { return {std::string(kSearchAgent)}; }
};

// Thesis Appendix B's test_EL.py: "randomly cause an event".
class TestEl final : public ElKind {
 public:
  proto::Result<double> evaluate(const ElContext& c) override {
    return std::uniform_real_distribution<double>(0.0, 1.0)(c.random);
  }
  bool world_driven() const override { return false; }
  std::optional<double> default_period() const override { return 1.0; }
};

class Timer final : public ElKind {
 public:
  proto::Result<double> evaluate(const ElContext& c) override { return c.now - c.started; }
  bool world_driven() const override { return false; }
  std::optional<double> default_period() const override { return 1.0; }
  std::optional<double> next_due(const ElContext& c) const override {
    const double at = c.started + c.spec.threshold;
    return at > c.now ? std::optional<double>(at) : std::nullopt;
  }
};

class WmAttribute final : public ElKind {
 public:
  explicit WmAttribute(std::string attribute) : attribute_(std::move(attribute)) {}
  proto::Result<double> evaluate(const ElContext& c) override {
    auto o = subject(c, 1);
    if (!o.ok()) return o.error();
    const ObjectRecord& r = *o.value();
    const auto p = world_pose(r);
    if (attribute_ == "x") return p.x;
    if (attribute_ == "y") return p.y;
    if (attribute_ == "z") return p.z;
    if (attribute_ == "g") return p.g;
    if (attribute_ == "speed") return std::hypot(r.speed.x, r.speed.y);
    if (attribute_ == "existence") return r.existence;
    if (attribute_ == "size") return r.size;
    return r.colour;  // "colour": make_el_kind admits nothing else
  }
  static bool known(std::string_view a) {
    for (std::string_view k : {"x", "y", "z", "g", "speed", "existence", "size", "colour"})
      if (a == k) return true;
    return false;
  }

 private:
  std::string attribute_;
};

class WmDistance final : public ElKind {
 public:
  explicit WmDistance(Id other) : other_(other) {}
  proto::Result<double> evaluate(const ElContext& c) override {
    auto a = subject(c, 1);
    if (!a.ok()) return a.error();
    auto b = object(c, other_);
    if (!b.ok()) return b.error();
    return distance(*a.value(), *b.value());
  }

 private:
  Id other_;
};

constexpr std::string_view kAttributePrefix = "wm_attribute_";
constexpr std::string_view kDistancePrefix = "wm_distance_";

}  // namespace

std::vector<std::string> el_kind_names() {
  return {"human_too_close", "human_too_far", "human_stopped", "human_entered", "object_found",
          "test_EL", "timer", std::string(kAttributePrefix) + "<x|y|z|g|speed|existence|size|colour>",
          std::string(kDistancePrefix) + "<object id>"};
}

proto::Result<std::unique_ptr<ElKind>> make_el_kind(std::string_view name) {
  if (name == "human_too_close") return std::unique_ptr<ElKind>(new HumanTooClose);
  if (name == "human_too_far") return std::unique_ptr<ElKind>(new HumanTooFar);
  if (name == "human_stopped") return std::unique_ptr<ElKind>(new HumanStopped);
  if (name == "human_entered") return std::unique_ptr<ElKind>(new HumanEntered);
  if (name == "object_found") return std::unique_ptr<ElKind>(new ObjectFound);
  if (name == "test_EL") return std::unique_ptr<ElKind>(new TestEl);
  if (name == "timer") return std::unique_ptr<ElKind>(new Timer);
  if (name.rfind(kAttributePrefix, 0) == 0 && WmAttribute::known(name.substr(kAttributePrefix.size())))
    return std::unique_ptr<ElKind>(new WmAttribute(std::string(name.substr(kAttributePrefix.size()))));
  if (name.rfind(kDistancePrefix, 0) == 0) {
    const std::string_view digits = name.substr(kDistancePrefix.size());
    Id other = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), other);
    if (ec == std::errc() && end == digits.data() + digits.size() && !digits.empty())
      return std::unique_ptr<ElKind>(new WmDistance(other));
  }
  std::string known;
  for (const auto& k : el_kind_names()) known += (known.empty() ? "" : ", ") + k;
  return proto::make_error(proto::ErrorCode::NotFound, "no EL kind '" + std::string(name) + "' (known: " + known + ")",
                           "listener");
}

}  // namespace actionpool::listener
