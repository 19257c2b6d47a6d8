// Perception benchmarks: the laser human detector's cost per scan (three walkers among
// furniture, a 683-ray URG scan) and the SIFT object search's cost per 640x480 camera frame
// (feature extraction + matching + RANSAC + localisation). Prints
//   human_detector scan_us=<median> p99_us=<> scans=<>
//   sift_model build_ms=<> points=<> descriptors=<>
//   sift_search frame_ms=<median> extract_ms=<> match_ms=<> frames=<>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "actionpool/perception/human_detector.hpp"
#include "actionpool/perception/object_search.hpp"
#include "synthetic_camera.hpp"
#include "synthetic_world.hpp"

using namespace actionpool;
using namespace actionpool::perception;
using Clock = std::chrono::steady_clock;

namespace {
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double pct(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}
}  // namespace

int main() {
  {
    synth::Scene clutter;
    clutter.walls = synth::room(8, 6);
    clutter.circles = {{{4.0, 0.9}, 0.15}, {{6.0, 5.0}, 0.15}};
    for (const auto& c : synth::chair({3.0, 5.0})) clutter.circles.push_back(c);
    for (const auto& c : synth::chair({6.3, 1.2}, 0.5, 0.04)) clutter.circles.push_back(c);
    std::vector<synth::Walker> walkers{{{2.5, 1.5}, {6.0, 4.5}, 1.0, 0.0}, {{6.0, 1.2}, {2.2, 4.3}, 0.8, 0.0},
                                       {{1.5, 4.5}, {6.5, 2.5}, 1.2, 3.0}};
    std::mt19937 rng(1);
    // Scans are made first so only the detector is timed.
    std::vector<hal::LaserScan> scans;
    for (int k = 0; k < 3000; ++k) {
      const double t = k * 0.1;
      synth::Scene scene = clutter;
      for (const auto& w : walkers)
        for (const auto& leg : w.legs(t)) scene.circles.push_back(leg);
      scans.push_back(synth::cast(scene, {0.8, 3.0, 0.0}, t, rng));
    }
    HumanDetectorCore det;
    std::vector<double> us;
    for (const auto& s : scans) {
      const auto t0 = Clock::now();
      det.process(s);
      us.push_back(ms_since(t0) * 1000);
    }
    std::printf("human_detector scan_us=%.1f p99_us=%.1f scans=%zu\n", pct(us, 0.5), pct(us, 0.99), us.size());
  }
  {
    const auto t0 = Clock::now();
    ObjectModelSpec spec;
    spec.name = "poster";
    spec.picture = synth::to_hal(synth::textured_picture(5));
    spec.width_m = 0.4;
    auto built = ObjectModel::build(spec);
    if (!built.ok()) {
      std::printf("sift_model error=\"%s\"\n", built.error().message.c_str());
      return 1;
    }
    const auto& model = built.value();
    std::printf("sift_model build_ms=%.1f points=%zu descriptors=%zu\n", ms_since(t0), model.reference_points(),
                model.descriptors());
    std::vector<double> total, extract, match;
    int found = 0;
    for (int i = 0; i < 20; ++i) {
      hal::Image frame;
      frame.width = 640;
      frame.height = 480;
      frame.hfov = 45 * std::numbers::pi / 180;
      frame.camera_height = 1.0;
      const double d = 1.5 + 0.1 * i;
      synth::render_picture(frame, synth::textured_picture(5), 0.4, d, 0.05 * (i % 5 - 2), 1.05, std::numbers::pi + 0.02 * i,
                            static_cast<unsigned>(i + 1));
      const auto t1 = Clock::now();
      auto feats = ImageFeatures::extract(frame);
      const double e = ms_since(t1);
      const auto t2 = Clock::now();
      const auto r = find_object(model, feats.value(), frame);
      const double m = ms_since(t2);
      found += std::holds_alternative<ObjectSighting>(r) ? 1 : 0;
      extract.push_back(e);
      match.push_back(m);
      total.push_back(e + m);
    }
    std::printf("sift_search frame_ms=%.1f extract_ms=%.1f match_ms=%.1f frames=%zu found=%d\n", pct(total, 0.5),
                pct(extract, 0.5), pct(match, 0.5), total.size(), found);
  }
  return 0;
}
