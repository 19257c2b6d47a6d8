#pragma once
// What perception agents write (thesis §5.5): observations about objects, never database rows.
// An ObservationSink turns them into world-model updates (the world-model adapter) or records them
// (tests, the in-process demo). Agents hold only this interface, so they run without a database.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/model.hpp"

namespace actionpool::perception {

using proto::Id;

// Whether this observation is evidence for the object (seen now) or against it (expected in view
// and not seen). The agent's posterior existence probability travels with it (thesis Table A.2).
// OutOfView: the agent could not see the object (out of its field of view, occluded); a
// filtered observation carries its coasting estimate, whose uncertainty grows, and no evidence
// about existence.
enum class Evidence { Detected, Missed, OutOfView };

// One observation of one object, in the world frame, at `stamp` (robot time).
// Identity: `object_id` when the agent knows the world-model object (robot = 1, a searched object,
// a wall); otherwise `track_key`, stable for the agent's track ("laser_humans/7"), which the sink
// maps to one world-model object (created on first sight).
struct ObjectObservation {
  std::optional<Id> object_id;
  std::string track_key;
  std::string cls;                       // human, robot, object, wall_segment, ...
  std::string name;                      // optional display name
  std::string source;                    // the perception agent that made it
  double stamp = 0;
  double x = 0, y = 0, z = 0, yaw = 0;   // world frame
  // Covariance of (x, y, z, yaw), row-major 4x4; zero where unknown.
  std::array<double, 16> covariance{};
  double vx = 0, vy = 0, omega = 0;      // world-frame velocity
  bool has_velocity = false;
  Evidence evidence = Evidence::Detected;
  // With `filtered`, the agent's posterior P(object exists); otherwise its confidence in this
  // detection (0 for a miss) — sinks fuse unfiltered evidence with p_detect / p_false_alarm.
  double existence = 1.0;
  // The agent's detection model, for sinks that fuse existence themselves (the world model).
  double p_detect = 0.9, p_false_alarm = 0.1;
  bool track_ended = false;              // the agent dropped the track: last word on it
  // The agent's own filter already fused all its evidence (localisation, the human tracker's
  // Kalman filter): the sink replaces the stored state with it rather than fusing it again
  // (fusing a filter's output as independent measurements would count evidence twice).
  bool filtered = false;

  double var(int i) const { return covariance[static_cast<std::size_t>(i * 4 + i)]; }
  double cov(int i, int j) const { return covariance[static_cast<std::size_t>(i * 4 + j)]; }
  void set_cov(int i, int j, double v) {
    covariance[static_cast<std::size_t>(i * 4 + j)] = v;
    covariance[static_cast<std::size_t>(j * 4 + i)] = v;
  }
};

// A picture of an object's face (thesis: front/back pictures; a wall's stitched texture).
struct TextureObservation {
  Id object_id = 0;
  bool front = true;
  std::string source;
  double stamp = 0;
  hal::Image image;  // BGR; its pose fields say where it was taken from (if one shot)
};

// The world-model object an observation landed on, or why it did not.
using ObserveResult = proto::Result<Id>;

class ObservationSink {
 public:
  virtual ~ObservationSink() = default;
  virtual ObserveResult observe(const ObjectObservation& obs) = 0;
  virtual proto::Status store_texture(const TextureObservation& tex) = 0;
  // End of one sensor frame: a sink that batches writes commits here (SPEC §9: batched commits).
  virtual proto::Status flush() { return {}; }
};

}  // namespace actionpool::perception
