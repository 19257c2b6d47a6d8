#include "actionpool/sim/sim_speaker.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

extern char** environ;

namespace actionpool::sim {

namespace {
constexpr const char* kEspeak = "/usr/bin/espeak-ng";

// espeak-ng -w FILE -- TEXT, without a shell (the text is data, never a command line).
void synthesise(std::string wav, std::string text) {
  std::string prog = kEspeak, w = "-w", dashdash = "--";
  char* argv[] = {prog.data(), w.data(), wav.data(), dashdash.data(), text.data(), nullptr};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  if (posix_spawn(&pid, kEspeak, &fa, nullptr, argv, environ) == 0) {
    int status = 0;
    waitpid(pid, &status, 0);
  }
  posix_spawn_file_actions_destroy(&fa);
}
}  // namespace

SimSpeaker::SimSpeaker(const hal::EventLoop& loop, std::filesystem::path wav_dir, bool log_to_stderr)
    : loop_(loop), dir_(std::move(wav_dir)), stderr_(log_to_stderr) {}

bool SimSpeaker::espeak_available() { return ::access(kEspeak, X_OK) == 0; }

void SimSpeaker::say(const std::string& text) {
  Utterance u{loop_.now(), text, {}};
  std::size_t n = 0;
  {
    std::lock_guard lock(mu_);
    n = log_.size() + 1;
  }
  if (!dir_.empty() && espeak_available()) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (!ec) {
      std::ostringstream name;
      name << "say-" << std::setw(4) << std::setfill('0') << n << "-" << std::fixed << std::setprecision(2) << u.time << ".wav";
      u.wav = dir_ / name.str();
      {
        std::lock_guard lock(pending_->mu);
        ++pending_->running;
      }
      std::thread([pending = pending_, wav = u.wav.string(), text] {
        synthesise(wav, text);
        std::lock_guard lock(pending->mu);
        --pending->running;
        pending->done.notify_all();
      }).detach();
    }
  }
  if (stderr_) std::clog << "[t=" << std::fixed << std::setprecision(2) << u.time << "] speaker: " << text << "\n";
  {
    std::lock_guard lock(mu_);
    log_.push_back(u);
  }
  if (hook_) hook_(u);
}

bool SimSpeaker::wait_for_files(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(pending_->mu);
  return pending_->done.wait_for(lock, timeout, [&] { return pending_->running == 0; });
}

std::vector<Utterance> SimSpeaker::log() const {
  std::lock_guard lock(mu_);
  return log_;
}

}  // namespace actionpool::sim
