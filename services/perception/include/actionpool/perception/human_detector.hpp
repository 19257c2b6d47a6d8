#pragma once
// The laser human detector perception agent (thesis Algorithm 3, Ch. 7.1.2): each new scan is
// segmented, leg-like clusters are picked by the leg heuristics, the HumanTracker pairs them into
// humans, and every confirmed human is written to the sink as a "human" observation keyed
// "laser_humans/<track id>", with position covariance, velocity and existence probability.
// A confirmed human the scanner cannot see (behind the robot, occluded) is written as
// Evidence::OutOfView with its coasting estimate for up to max_coast_unseen: the world model
// keeps its last sighting as the object's time and its covariance grows. Blind zone: the scanner
// sees only its field of view (the shipped URG-04LX: 240°, so the 120° behind the robot, and
// nothing beyond range_max); a human who walks up from behind is never reported until the robot
// turns, and each robot's blind zone follows from its laser's angle_min/angle_max in the robot
// config.
#include <string>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/perception/human_tracker.hpp"
#include "actionpool/perception/leg_detector.hpp"
#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/perception/perception_agent.hpp"
#include "actionpool/perception/scan_segmentation.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

struct HumanDetectorParams {
  SegmentationParams segmentation;
  LegHeuristics legs;
  HumanTrackerParams tracker;
  double human_height = 1.7;  // z of the reported centre is half of it
  double occlusion_margin = 0.3;  // [m] a track behind a return this much nearer was occluded
};

// One scan through the whole pipeline, without a sink: the detector's pure core.
class HumanDetectorCore {
 public:
  explicit HumanDetectorCore(HumanDetectorParams params = {});
  void process(const hal::LaserScan& scan);
  // What the robot knows to be static (the map's obstacles, the world model's furniture): leg
  // candidates there are never humans. Without it, a still leg-shaped pair of posts can pass for a
  // standing human.
  void set_known_static(StaticFn known_static) { known_static_ = std::move(known_static); }
  void reset() { tracker_.reset(); }
  const HumanTracker& tracker() const { return tracker_; }
  const std::vector<LegCandidate>& last_legs() const { return legs_; }
  const HumanDetectorParams& params() const { return p_; }

 private:
  HumanDetectorParams p_;
  HumanTracker tracker_;
  std::vector<LegCandidate> legs_;
  StaticFn known_static_;
};

class LaserHumanDetector final : public PerceptionAgent {
 public:
  LaserHumanDetector(hal::Laser& laser, ObservationSink& sink, HumanDetectorParams params = {}, double period = 0.1);
  const HumanDetectorCore& core() const { return core_; }
  void set_known_static(StaticFn known_static) { core_.set_known_static(std::move(known_static)); }
  std::uint64_t scans() const { return scans_; }
  static std::string track_key(int track_id) { return "laser_humans/" + std::to_string(track_id); }

 protected:
  proto::Status on_start(double now) override;
  proto::Status on_step(double now) override;

 private:
  ObjectObservation observation(const HumanTrack& track, double stamp, bool ended) const;

  hal::Laser& laser_;
  ObservationSink& sink_;
  HumanDetectorCore core_;
  std::optional<double> last_stamp_;
  std::uint64_t scans_ = 0;
};

}  // namespace actionpool::perception
