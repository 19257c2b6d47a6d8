#pragma once
// `actionpool up` in a private directory for tests: a bin dir whose actionpool-<service> are all
// the stand-in service (actionpool_standin), a run dir, the launcher as a child process whose
// status lines are read with a bound; and run_command(), which runs a command to its end with
// its stdout, stderr and exit status (the command-line client's tests).
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include "actionpool/launcher/state.hpp"
#include "service_stack.hpp"

namespace actionpool::test {

// Running and not a zombie (a container's pid 1 may never reap what it inherits).
inline bool running(std::int64_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const auto close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z';
}

inline bool wait_until(double seconds, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

struct Up {
  std::filesystem::path dir = make_temp_dir("ap-up-");
  std::filesystem::path bin = dir / "bin";
  std::filesystem::path run = dir / "run";
  std::unique_ptr<ChildProcess> launcher;
  std::vector<std::string> lines;

  Up() {
    std::filesystem::create_directories(bin);
    for (const char* svc : {"hal", "worldmodel", "perception", "pool", "listener"})
      std::filesystem::create_symlink(ACTIONPOOL_STANDIN, bin / (std::string("actionpool-") + svc));
  }
  ~Up() {
    launcher.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::unique_ptr<ChildProcess> start_launcher(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"up", "--robot", shipped_robot().string(), "--run-dir", run.string(),
                                  "--bin", bin.string(), "--no-db", "--ready-timeout", "20"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<ChildProcess>(ACTIONPOOL_CLI_BINARY, args);
  }
  void start() { launcher = start_launcher(); }
  // Reads the launcher's stdout until a line containing `what` (bounded); false if none came.
  bool expect(const std::string& what, double seconds = 20) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (;;) {
      const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0) return false;
      auto l = launcher->read_line(left);
      if (!l) return false;
      MESSAGE("up: " << *l);
      lines.push_back(*l);
      if (l->find(what) != std::string::npos) return true;
    }
  }
  launcher::StackState state() {
    auto s = launcher::read_state(run);
    REQUIRE_MESSAGE(s.ok(), s.error().message);
    return s.value();
  }
};

struct CommandResult {
  int status = -1;  // exit status; -1 if it did not end by itself within the bound (then killed)
  std::string out, err;
};

// Runs `path args...` with env added, to its end (at most `timeout` seconds), capturing both streams.
inline CommandResult run_command(const std::string& path, const std::vector<std::string>& args,
                                 const std::vector<std::pair<std::string, std::string>>& env = {}, double timeout = 20) {
  int o[2], e[2];
  if (::pipe2(o, O_CLOEXEC) != 0 || ::pipe2(e, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  std::vector<std::string> argv_s{path};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(o[1], STDOUT_FILENO);
    ::dup2(e[1], STDERR_FILENO);
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    ::execv(path.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(o[1]);
  ::close(e[1]);
  CommandResult r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  pollfd p[2] = {{o[0], POLLIN, 0}, {e[0], POLLIN, 0}};
  int open = 2;
  bool killed = false;
  while (open > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0 && !killed) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
    if (::poll(p, 2, left > 0 ? static_cast<int>(left) : 100) <= 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (p[i].fd < 0 || !(p[i].revents & (POLLIN | POLLHUP))) continue;
      char buf[4096];
      const ssize_t n = ::read(p[i].fd, buf, sizeof buf);
      if (n <= 0) {
        ::close(p[i].fd);
        p[i].fd = -1;
        --open;
      } else {
        (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      }
    }
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  r.status = !killed && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace actionpool::test
