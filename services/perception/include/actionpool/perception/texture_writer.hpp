#pragma once
// The texture writer perception agent (SPEC §1.10): stitched wall images (from the StitchImages
// uTask) become the wall object's front or back picture through the sink. Jobs queue while the
// agent is stopped; each step writes what is queued, scaled to the wall's aspect ratio and
// bounded in size, and retries a failed write a few times before giving up with the reason.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "actionpool/hal/sensors.hpp"
#include "actionpool/perception/observation_sink.hpp"
#include "actionpool/perception/perception_agent.hpp"
#include "actionpool/proto/result.hpp"

namespace actionpool::perception {

struct TextureJob {
  Id object_id = 0;
  bool front = true;
  hal::Image image;        // the stitched picture, BGR
  double wall_width_m = 0;   // > 0 with wall_height_m: resample to this aspect ratio
  double wall_height_m = 0;
};

struct TextureWriterParams {
  int max_width_px = 4096, max_height_px = 4096;
  int max_attempts = 3;
};

struct TextureFailure {
  Id object_id = 0;
  proto::Error error;
};

class TextureWriter final : public PerceptionAgent {
 public:
  explicit TextureWriter(ObservationSink& sink, TextureWriterParams params = {}, double period = 0.5);
  // Refuses a job that can never be written (empty or inconsistent image, bad wall size).
  proto::Status submit(TextureJob job);
  std::size_t pending() const { return queue_.size(); }
  std::size_t written() const { return written_; }
  const std::vector<TextureFailure>& failures() const { return failures_; }

 protected:
  proto::Status on_step(double now) override;

 private:
  struct Queued {
    TextureJob job;
    int attempts = 0;
  };
  ObservationSink& sink_;
  TextureWriterParams params_;
  std::deque<Queued> queue_;
  std::size_t written_ = 0;
  std::vector<TextureFailure> failures_;
};

}  // namespace actionpool::perception
