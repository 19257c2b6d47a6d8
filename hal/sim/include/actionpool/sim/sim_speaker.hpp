#pragma once
// The simulated speaker (hal::Speaker): every utterance is logged with its robot time; where
// /usr/bin/espeak-ng exists and an output folder is configured it is also synthesised to a WAV
// file there (<dir>/say-<n>-<time>.wav), in the background so the loop never waits on it.
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <memory>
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
  // Waits until every WAV started so far is written (or the timeout passed); true when all are.
  bool wait_for_files(std::chrono::milliseconds timeout) const;

 private:
  struct Pending {  // shared with the background synthesis, which may outlive the speaker
    std::mutex mu;
    std::condition_variable done;
    int running = 0;
  };
  std::shared_ptr<Pending> pending_ = std::make_shared<Pending>();
  const hal::EventLoop& loop_;
  std::filesystem::path dir_;
  bool stderr_;
  mutable std::mutex mu_;
  std::vector<Utterance> log_;
  std::function<void(const Utterance&)> hook_;
};

}  // namespace actionpool::sim
