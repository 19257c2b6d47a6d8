#pragma once
// Event Listener kinds (thesis §5.3, §6.2.4): what an EL measures. A kind turns the world model
// as the listener's replica holds it (and robot time) into one number, which the listener
// compares with the EL's threshold; the kind also names the perception agents it needs and
// whether it is driven by world-model changes or by time. Kinds are registered by name (the
// ELheader's exeFilename stem):
//   human_too_close   distance [m] from the nearest human to the EL's object (default the robot); below
//   human_too_far     distance [m] from the EL's object (a human; default the nearest one) to the robot; above
//   human_stopped     speed [m/s] of the EL's object (a human; default the nearest one); below
//   human_entered     humans within 1.5 × size of the EL's object (a place), or anywhere; above
//   object_found      existence probability of the EL's object; above
//   test_EL           the thesis' random test EL: a uniform random number in [0, 1) per evaluation; above
//   timer             seconds since the EL started; above (threshold = the delay)
//   wm_attribute_<a>  attribute <a> of the EL's object: x y z g (world pose), speed, existence, size, colour
//   wm_distance_<id>  distance [m] between the EL's object (default the robot) and object <id>
// ("above" / "below" is the usual trigger type; the ELheader's type decides.)
// A human is an object of class "human" with existence >= 0.5. With no human in the model a
// distance is kFar.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/proto/result.hpp"
#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"

namespace actionpool::listener {

namespace wire = proto::wire;
using proto::Id;

inline constexpr double kFar = 1000.0;  // [m] the distance to nobody

// The listener's copy of the world model (kept by a Subscription to wm.object).
using World = std::map<Id, wire::wm::ObjectRecord>;

struct ElContext {
  const World& world;
  double now = 0;          // robot time
  double started = 0;      // when the EL started (robot time)
  const wire::listener::ElSpec& spec;
  std::mt19937_64& random;
};

class ElKind {
 public:
  virtual ~ElKind() = default;
  // The current value, or an error (an unknown object: the EL reports it and keeps listening).
  virtual proto::Result<double> evaluate(const ElContext& context) = 0;
  // Evaluated on every world-model change (at most at the EL's rate) ...
  virtual bool world_driven() const { return true; }
  // ... and/or on its own every `period` seconds when it has no rate_hz (time-driven kinds).
  virtual std::optional<double> default_period() const { return std::nullopt; }
  // The robot time at which the value next changes on its own (timer), if known.
  virtual std::optional<double> next_due(const ElContext&) const { return std::nullopt; }
  // Perception agents whose output it needs.
  virtual std::vector<std::string> demands() const { return {}; }
};

// A new instance of kind `name`, or not_found naming the registered kinds.
proto::Result<std::unique_ptr<ElKind>> make_el_kind(std::string_view name);
std::vector<std::string> el_kind_names();

}  // namespace actionpool::listener
