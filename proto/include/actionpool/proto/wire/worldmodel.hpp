#pragma once
// Messages of the world-model service (node "worldmodel"; thesis Appendix A, SPEC §1.9,
// worldmodel/world_model.hpp): objects, queries in world coordinates, pictures, X3D, fused
// observations from perception, and the `wm.state` snapshot. Change events on stream
// "wm.object" (wm.object.created / updated / deleted) carry the library's gap-free change
// sequence as their seq, and the object as stored, so a subscriber keeps a replica without asking.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/proto/wire/common.hpp"

namespace actionpool::proto::wire::wm {

inline constexpr std::string_view kNode = "worldmodel";
inline constexpr std::string_view kStream = "wm.object";
inline constexpr std::array<std::string_view, 6> kShapes{"cube", "box", "ball", "cone", "plane", "cylinder"};
inline constexpr std::array<std::string_view, 2> kSides{"front", "back"};
inline constexpr Limits kShape = one_of(kShapes);
inline constexpr Limits kSide = one_of(kSides);

// Position and X-Y-Z Euler angles relative to the parent (a, b, g; g is the heading).
struct Place {
  double x = 0, y = 0, z = 0, a = 0, b = 0, g = 0;
  static constexpr auto fields() {
    return std::tuple{field("x", &Place::x), field("y", &Place::y), field("z", &Place::z),
                      defaulted("a", &Place::a), defaulted("b", &Place::b), defaulted("g", &Place::g)};
  }
  friend bool operator==(const Place&, const Place&) = default;
};

// Table A.2 variances (99.9 = not known) and covariances.
struct PlaceVariance {
  double x = 99.9, y = 99.9, z = 99.9, a = 99.9, b = 99.9, g = 99.9;
  double xy = 0, xz = 0, yz = 0;
  static constexpr auto fields() {
    return std::tuple{defaulted("x", &PlaceVariance::x, kNonNegative), defaulted("y", &PlaceVariance::y, kNonNegative),
                      defaulted("z", &PlaceVariance::z, kNonNegative), defaulted("a", &PlaceVariance::a, kNonNegative),
                      defaulted("b", &PlaceVariance::b, kNonNegative), defaulted("g", &PlaceVariance::g, kNonNegative),
                      defaulted("xy", &PlaceVariance::xy), defaulted("xz", &PlaceVariance::xz), defaulted("yz", &PlaceVariance::yz)};
  }
  friend bool operator==(const PlaceVariance&, const PlaceVariance&) = default;
};

struct Speed {
  double x = 0, y = 0, z = 0, g = 0;
  static constexpr auto fields() {
    return std::tuple{defaulted("x", &Speed::x), defaulted("y", &Speed::y), defaulted("z", &Speed::z), defaulted("g", &Speed::g)};
  }
  friend bool operator==(const Speed&, const Speed&) = default;
};

// The world-frame pose the model maintains, with the 3x3 position covariance (row-major).
struct WorldPlace {
  Place pose;
  std::array<double, 9> position_cov{};
  double var_a = 0, var_b = 0, var_g = 0;
  static constexpr auto fields() {
    return std::tuple{field("pose", &WorldPlace::pose), field("position_cov", &WorldPlace::position_cov),
                      defaulted("var_a", &WorldPlace::var_a, kNonNegative), defaulted("var_b", &WorldPlace::var_b, kNonNegative),
                      defaulted("var_g", &WorldPlace::var_g, kNonNegative)};
  }
  friend bool operator==(const WorldPlace&, const WorldPlace&) = default;
};

// A world-model object (worldmodel::Object). On create, id 0 takes the next free id and an
// empty name becomes "object<id>"; version, world and the picture flags are the model's.
struct ObjectRecord {
  Id id = 0;
  std::string name;
  std::string cls = "object";
  Id node = 1;                       // parent; Table A.2 default: the robot
  Place place;
  PlaceVariance place_var;
  std::string shape = "ball";
  double size = 0.5, size_var = 99.9;
  double shape_ratio = 0, shape_ratio_var = 99.9;
  std::optional<double> weight;
  double weight_var = 99.9;
  double colour = 0.5, colour_var = 99.9;
  Speed speed;
  double time = 0;                   // last evidence [s since 1970]
  std::vector<std::string> associations;
  double existence = 0.95;
  std::int64_t version = 0;
  std::optional<WorldPlace> world;
  bool pic_front = false, pic_back = false;
  static constexpr auto fields() {
    return std::tuple{
        defaulted("id", &ObjectRecord::id, kObjectId), defaulted("name", &ObjectRecord::name, length(0, 256)),
        defaulted("class", &ObjectRecord::cls, kName), defaulted("node", &ObjectRecord::node, kObjectId),
        defaulted("place", &ObjectRecord::place), defaulted("place_var", &ObjectRecord::place_var),
        defaulted("shape", &ObjectRecord::shape, kShape), defaulted("size", &ObjectRecord::size, kNonNegative),
        defaulted("size_var", &ObjectRecord::size_var, kNonNegative),
        defaulted("shape_ratio", &ObjectRecord::shape_ratio, kNonNegative),
        defaulted("shape_ratio_var", &ObjectRecord::shape_ratio_var, kNonNegative),
        field("weight", &ObjectRecord::weight, kNonNegative), defaulted("weight_var", &ObjectRecord::weight_var, kNonNegative),
        defaulted("colour", &ObjectRecord::colour, kProbability), defaulted("colour_var", &ObjectRecord::colour_var, kNonNegative),
        defaulted("speed", &ObjectRecord::speed), defaulted("time", &ObjectRecord::time, kNonNegative),
        defaulted("associations", &ObjectRecord::associations), defaulted("existence", &ObjectRecord::existence, kProbability),
        defaulted("version", &ObjectRecord::version, kNonNegative), field("world", &ObjectRecord::world),
        defaulted("pic_front", &ObjectRecord::pic_front), defaulted("pic_back", &ObjectRecord::pic_back)};
  }
  friend bool operator==(const ObjectRecord&, const ObjectRecord&) = default;
};

struct Objects {
  std::vector<ObjectRecord> objects;
  static constexpr auto fields() { return std::tuple{field("objects", &Objects::objects)}; }
  friend bool operator==(const Objects&, const Objects&) = default;
};

// ---- requests --------------------------------------------------------------------------------

struct Get {
  static constexpr std::string_view kType = "wm.get";
  using Reply = ObjectRecord;
  Id id = 0;
  static constexpr auto fields() { return std::tuple{field("id", &Get::id, kObjectId)}; }
  friend bool operator==(const Get&, const Get&) = default;
};

// Filters combine (all must hold); none lists every object.
struct List {
  static constexpr std::string_view kType = "wm.list";
  using Reply = Objects;
  std::optional<std::string> cls;
  std::optional<std::string> name;
  std::optional<Id> parent;
  static constexpr auto fields() {
    return std::tuple{field("class", &List::cls, kName), field("name", &List::name, kName),
                      field("parent", &List::parent, kObjectId)};
  }
  friend bool operator==(const List&, const List&) = default;
};

// Objects within `radius` of a world point, nearest first.
struct Near {
  static constexpr std::string_view kType = "wm.near";
  using Reply = Objects;
  Point point;
  double radius = 0;
  std::optional<std::string> cls;
  static constexpr auto fields() {
    return std::tuple{field("point", &Near::point), field("radius", &Near::radius, kNonNegative),
                      field("class", &Near::cls, kName)};
  }
  friend bool operator==(const Near&, const Near&) = default;
};

struct Create {
  static constexpr std::string_view kType = "wm.create";
  using Reply = ObjectRecord;
  ObjectRecord object;
  static constexpr auto fields() { return std::tuple{field("object", &Create::object)}; }
  friend bool operator==(const Create&, const Create&) = default;
};

// Replaces the stored object `object.id` (an operator edit). With `version`, refused with
// conflict unless the stored object still has that version.
struct Update {
  static constexpr std::string_view kType = "wm.update";
  using Reply = ObjectRecord;
  ObjectRecord object;
  std::optional<std::int64_t> version;
  static constexpr auto fields() {
    return std::tuple{field("object", &Update::object), field("version", &Update::version, kNonNegative)};
  }
  friend bool operator==(const Update&, const Update&) = default;
};

struct Delete {
  static constexpr std::string_view kType = "wm.delete";
  using Reply = Empty;
  Id id = 0;
  bool subtree = false;   // false: an object with children is refused (conflict)
  static constexpr auto fields() {
    return std::tuple{field("id", &Delete::id, at_least(2.0)), defaulted("subtree", &Delete::subtree)};
  }
  friend bool operator==(const Delete&, const Delete&) = default;
};

struct Reparent {
  static constexpr std::string_view kType = "wm.reparent";
  using Reply = ObjectRecord;
  Id id = 0;
  Id parent = 0;
  bool keep_world_pose = true;
  static constexpr auto fields() {
    return std::tuple{field("id", &Reparent::id, at_least(1.0)), field("parent", &Reparent::parent, kObjectId),
                      defaulted("keep_world_pose", &Reparent::keep_world_pose)};
  }
  friend bool operator==(const Reparent&, const Reparent&) = default;
};

// One perception observation (perception::ObjectObservation), world frame, robot time. Identity:
// `object` when the agent knows the object, else `track` (stable per agent track), which the
// world model maps to one object (made on first sight).
struct Observation {
  std::optional<Id> object;
  std::string track;
  std::string cls;
  std::string name;
  std::string source;                     // the perception agent
  double stamp = 0;
  double x = 0, y = 0, z = 0, yaw = 0;
  std::array<double, 16> covariance{};    // of (x, y, z, yaw), row-major
  std::optional<std::array<double, 3>> velocity;  // vx, vy, omega
  bool detected = true;                   // false: expected in view and not seen
  double existence = 1;
  double p_detect = 0.9, p_false_alarm = 0.1;
  bool track_ended = false;
  bool filtered = false;                  // the agent's own filter output: replace, do not fuse
  static constexpr auto fields() {
    return std::tuple{field("object", &Observation::object, kObjectId), defaulted("track", &Observation::track, length(0, 256)),
                      defaulted("class", &Observation::cls), defaulted("name", &Observation::name),
                      defaulted("source", &Observation::source), field("stamp", &Observation::stamp),
                      field("x", &Observation::x), field("y", &Observation::y), defaulted("z", &Observation::z),
                      defaulted("yaw", &Observation::yaw), defaulted("covariance", &Observation::covariance),
                      field("velocity", &Observation::velocity), defaulted("detected", &Observation::detected),
                      defaulted("existence", &Observation::existence, kProbability),
                      defaulted("p_detect", &Observation::p_detect, kProbability),
                      defaulted("p_false_alarm", &Observation::p_false_alarm, kProbability),
                      defaulted("track_ended", &Observation::track_ended), defaulted("filtered", &Observation::filtered)};
  }
  std::optional<FieldError> validate() const {
    if (!object && track.empty()) return FieldError{"", "give an object id or a track key"};
    return std::nullopt;
  }
  static Json schema_rules() {
    return {{"anyOf", Json::array({{{"required", {"object"}}},
                                   {{"required", {"track"}}, {"properties", {{"track", {{"minLength", 1}}}}}}})}};
  }
  friend bool operator==(const Observation&, const Observation&) = default;
};

// Where each observation of a batch landed: the object, or why not (the rest is applied).
struct ObserveResult {
  std::optional<Id> object;
  std::optional<ErrorInfo> error;
  static constexpr auto fields() {
    return std::tuple{field("object", &ObserveResult::object, kObjectId), field("error", &ObserveResult::error)};
  }
  friend bool operator==(const ObserveResult&, const ObserveResult&) = default;
};

struct Observe {
  static constexpr std::string_view kType = "wm.observe";
  struct Reply {
    std::vector<ObserveResult> results;   // one per observation, in order
    static constexpr auto fields() { return std::tuple{field("results", &Reply::results)}; }
    friend bool operator==(const Reply&, const Reply&) = default;
  };
  std::vector<Observation> observations;
  bool durable = false;   // batches may lose the last moments on a crash (SPEC §7), never consistency
  static constexpr auto fields() {
    return std::tuple{field("observations", &Observe::observations), defaulted("durable", &Observe::durable)};
  }
  friend bool operator==(const Observe&, const Observe&) = default;
};

// The picture bytes (JPEG or PNG, at most 1 MiB) are the one binary frame after the JSON.
struct SetPicture {
  static constexpr std::string_view kType = "wm.set_picture";
  static constexpr int kFrames = 1;
  using Reply = Empty;
  Id id = 0;
  std::string side = "front";
  static constexpr auto fields() {
    return std::tuple{field("id", &SetPicture::id, kObjectId), defaulted("side", &SetPicture::side, kSide)};
  }
  friend bool operator==(const SetPicture&, const SetPicture&) = default;
};

struct PictureInfo {
  static constexpr int kFrames = 1;   // the picture bytes
  std::string format;                 // "jpeg" | "png"
  std::uint64_t bytes = 0;
  static constexpr std::array<std::string_view, 2> kFormats{"jpeg", "png"};
  static constexpr auto fields() {
    return std::tuple{field("format", &PictureInfo::format, one_of(kFormats)), field("bytes", &PictureInfo::bytes)};
  }
  friend bool operator==(const PictureInfo&, const PictureInfo&) = default;
};

struct GetPicture {
  static constexpr std::string_view kType = "wm.get_picture";
  using Reply = PictureInfo;
  Id id = 0;
  std::string side = "front";
  static constexpr auto fields() {
    return std::tuple{field("id", &GetPicture::id, kObjectId), defaulted("side", &GetPicture::side, kSide)};
  }
  friend bool operator==(const GetPicture&, const GetPicture&) = default;
};

// The X3D snapshot (thesis Figure 5.4) as the one binary frame (UTF-8 XML).
struct X3dInfo {
  static constexpr int kFrames = 1;
  std::uint64_t seq = 0;     // the change it shows the model at
  std::uint64_t bytes = 0;
  static constexpr auto fields() { return std::tuple{field("seq", &X3dInfo::seq), field("bytes", &X3dInfo::bytes)}; }
  friend bool operator==(const X3dInfo&, const X3dInfo&) = default;
};

struct X3d {
  static constexpr std::string_view kType = "wm.x3d";
  using Reply = X3dInfo;
  bool textures = true;      // pictures as data: URIs
  static constexpr auto fields() { return std::tuple{defaulted("textures", &X3d::textures)}; }
  friend bool operator==(const X3d&, const X3d&) = default;
};

struct WorldState {
  StreamPosition position;   // seq = the library's change sequence
  std::vector<ObjectRecord> objects;
  static constexpr auto fields() {
    return std::tuple{field("position", &WorldState::position), field("objects", &WorldState::objects)};
  }
  friend bool operator==(const WorldState&, const WorldState&) = default;
};

struct State {
  static constexpr std::string_view kType = "wm.state";
  using Reply = WorldState;
  static constexpr auto fields() { return std::tuple{}; }
  friend bool operator==(const State&, const State&) = default;
};

// ---- events (stream "wm.object") -------------------------------------------------------------

struct ObjectChange {
  Id id = 0;
  std::int64_t version = 0;            // after the change
  std::optional<ObjectRecord> object;  // created / updated: the object as stored
  static constexpr auto fields() {
    return std::tuple{field("id", &ObjectChange::id, kObjectId), field("version", &ObjectChange::version, kNonNegative),
                      field("object", &ObjectChange::object)};
  }
  friend bool operator==(const ObjectChange&, const ObjectChange&) = default;
};
struct Created : ObjectChange { static constexpr std::string_view kType = "wm.object.created", kEvent = "created"; };
struct Updated : ObjectChange { static constexpr std::string_view kType = "wm.object.updated", kEvent = "updated"; };
struct Deleted : ObjectChange { static constexpr std::string_view kType = "wm.object.deleted", kEvent = "deleted"; };

}  // namespace actionpool::proto::wire::wm
