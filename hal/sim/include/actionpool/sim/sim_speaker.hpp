#pragma once
// The simulated speaker (hal::Speaker): every utterance is logged with its robot time; where
// /usr/bin/espeak-ng exists and an output folder is configured it is also synthesised to a WAV
// file there (<dir>/say-<n>-<time>.wav), in the background so the loop never waits on it.
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/sensors.hpp"

namespace actionpool::sim {

struct Utterance {
  double time = 0;
  std::string text;
  std::filesystem::path wav;  // empty when not synthesised
};

class SimSpeaker final : public hal::Speaker {
 public:
  SimSpeaker(const hal::EventLoop& loop, std::filesystem::path wav_dir = {}, bool log_to_stderr = true);
  void say(const std::string& text) override;
  std::vector<Utterance> log() const;
  static bool espeak_available();
  void on_say(std::function<void(const Utterance&)> fn) { hook_ = std::move(fn); }

 private:
  const hal::EventLoop& loop_;
  std::filesystem::path dir_;
  bool stderr_;
  mutable std::mutex mu_;
  std::vector<Utterance> log_;
  std::function<void(const Utterance&)> hook_;
};

}  // namespace actionpool::sim
