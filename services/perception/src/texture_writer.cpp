#include "actionpool/perception/texture_writer.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "actionpool/hal/resource.hpp"
#include "cv_image.hpp"

namespace actionpool::perception {

TextureWriter::TextureWriter(ObservationSink& sink, TextureWriterParams params, double period)
    : PerceptionAgent("texture_writer", period), sink_(sink), params_(params) {}

proto::Status TextureWriter::submit(TextureJob job) {
  if (auto why = detail::check_image(job.image))
    return error("texture for object " + std::to_string(job.object_id) + ": " + *why);
  if (job.object_id <= hal::kRobotId)
    return error("texture for object " + std::to_string(job.object_id) + ": ids 0 (world) and 1 (robot) carry no texture");
  const bool has_w = job.wall_width_m != 0, has_h = job.wall_height_m != 0;
  if (has_w != has_h || (has_w && !(job.wall_width_m > 0 && job.wall_height_m > 0 && std::isfinite(job.wall_width_m) &&
                                    std::isfinite(job.wall_height_m))))
    return error("texture for object " + std::to_string(job.object_id) + ": wall size " +
                 std::to_string(job.wall_width_m) + " x " + std::to_string(job.wall_height_m) + " m is not positive");
  queue_.push_back(Queued{std::move(job), 0});
  return {};
}

proto::Status TextureWriter::on_step(double now) {
  std::optional<proto::Error> first_error;
  std::deque<Queued> retry;
  const std::size_t written_before = written_;
  while (!queue_.empty()) {
    Queued q = std::move(queue_.front());
    queue_.pop_front();
    const TextureJob& job = q.job;
    cv::Mat img = detail::view(job.image);
    // The texture covers the wall exactly: resample to its aspect ratio, keeping the resolution
    // along the longer side, and within the size bounds.
    double w = img.cols, h = img.rows;
    if (job.wall_width_m > 0) {
      const double aspect = job.wall_width_m / job.wall_height_m;
      if (w / h > aspect) h = w / aspect; else w = h * aspect;
    }
    const double shrink = std::min({1.0, params_.max_width_px / w, params_.max_height_px / h});
    const cv::Size size(std::max(1, static_cast<int>(std::lround(w * shrink))), std::max(1, static_cast<int>(std::lround(h * shrink))));
    cv::Mat out;
    if (size == img.size()) out = img;
    else cv::resize(img, out, size, 0, 0, shrink < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);

    TextureObservation tex;
    tex.object_id = job.object_id;
    tex.front = job.front;
    tex.source = name();
    tex.stamp = job.image.stamp > 0 ? job.image.stamp : now;
    tex.image = detail::to_image(out, job.image);
    if (auto e = sink_.store_texture(tex); !e.ok()) {
      if (++q.attempts >= params_.max_attempts) {
        failures_.push_back({job.object_id, e.error()});
        if (!first_error) first_error = e.error();
      } else {
        retry.push_back(std::move(q));
      }
      continue;
    }
    ++written_;
  }
  queue_ = std::move(retry);
  if (written_ > written_before)
    if (auto e = sink_.flush(); !e.ok() && !first_error) first_error = e.error();
  if (first_error) return *first_error;
  return {};
}

}  // namespace actionpool::perception
