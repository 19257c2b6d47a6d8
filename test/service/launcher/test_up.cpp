// `actionpool up` over real processes, with the stand-in service (actionpool_standin) linked as
// every actionpool-<service> in a private bin dir: every service of the shipped Rolloottori is
// started and reported up, the state file names them, SIGTERM stops everything within 5 s with
// no process left, a kill -9'd child is restarted with exponential backoff and the reason logged,
// a launcher killed with -9 takes its children with it, and a second `up` is refused.
#include <doctest/doctest.h>

#include <chrono>
#include <csignal>
#include <filesystem>

#include "actionpool/launcher/state.hpp"
#include "up_fixture.hpp"

using namespace actionpool;
namespace fs = std::filesystem;

namespace {

using test::running;
using test::Up;
using test::wait_until;

const std::vector<std::string> kNodes{"hal", "worldmodel", "perception", "pool.base", "pool.ptu", "listener"};

}  // namespace

TEST_CASE("up: every service starts, is reported up, and SIGTERM stops them all within 5 s leaving none") {
  Up up;
  up.start();
  REQUIRE(up.expect("all 6 services up"));
  CHECK(std::find_if(up.lines.begin(), up.lines.end(), [](const std::string& l) { return l.find("skipped     gateway") == 0; }) !=
        up.lines.end());
  for (const auto& node : kNodes)
    CHECK_MESSAGE(std::find_if(up.lines.begin(), up.lines.end(),
                               [&](const std::string& l) { return l.rfind(node + " ", 0) == 0 && l.find(" up  pid ") != std::string::npos; }) !=
                      up.lines.end(),
                  node);
  const auto st = up.state();
  CHECK(st.launcher_pid == up.launcher->pid());
  CHECK(st.robot == "rolloottori");
  CHECK(fs::exists(st.resolved_file));
  REQUIRE(st.services.size() == kNodes.size());
  std::vector<std::int64_t> pids;
  for (const auto& node : kNodes) {
    const auto* s = st.service(node);
    REQUIRE_MESSAGE(s, node);
    CHECK(s->state == "up");
    CHECK(running(s->pid));
    CHECK(s->requests == "ipc://" + (fs::absolute(up.run) / (node + ".req")).string());
    pids.push_back(s->pid);
  }
  // Children are in process groups of their own: a terminal's Ctrl-C reaches only the launcher.
  for (auto pid : pids) CHECK(::getpgid(static_cast<pid_t>(pid)) == pid);

  const auto t0 = std::chrono::steady_clock::now();
  up.launcher->signal(SIGTERM);
  auto status = up.launcher->wait(5);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE_MESSAGE(status.has_value(), "the launcher did not exit within 5 s of SIGTERM");
  CHECK(WIFEXITED(*status));
  CHECK(WEXITSTATUS(*status) == 0);
  CHECK(took < 5.0);
  for (auto pid : pids) CHECK_MESSAGE(!running(pid), "pid " << pid << " is still running");
  CHECK_FALSE(fs::exists(launcher::state_file(up.run)));
  MESSAGE("stopped in " << took << " s");
}

TEST_CASE("up: a child killed with -9 is restarted with exponential backoff and the reason logged") {
  Up up;
  up.start();
  REQUIRE(up.expect("all 6 services up"));
  const auto first = up.state().service("pool.base")->pid;
  REQUIRE(::kill(static_cast<pid_t>(first), SIGKILL) == 0);
  REQUIRE(up.expect("pool.base: killed by signal 9"));
  CHECK(up.lines.back().find("restart 1 in 0.25 s") != std::string::npos);
  REQUIRE(up.expect("(restart 1)"));
  const auto after = up.state();
  const auto* second = after.service("pool.base");
  REQUIRE(second);
  CHECK(second->pid != first);
  CHECK(running(second->pid));
  CHECK(second->restarts == 1);
  CHECK(second->last_exit.find("killed by signal 9") != std::string::npos);
  // A second crash soon after waits twice as long.
  REQUIRE(::kill(static_cast<pid_t>(second->pid), SIGKILL) == 0);
  REQUIRE(up.expect("pool.base: killed by signal 9"));
  CHECK(up.lines.back().find("restart 2 in 0.50 s") != std::string::npos);
  REQUIRE(up.expect("(restart 2)"));
  // The other services were left alone.
  const auto st = up.state();
  for (const auto& node : kNodes)
    if (node != "pool.base") CHECK_MESSAGE(st.service(node)->restarts == 0, node);
  up.launcher->signal(SIGTERM);
  REQUIRE(up.launcher->wait(5).has_value());
  for (const auto& s : st.services) CHECK(!running(s.pid));
}

TEST_CASE("up: a launcher killed with -9 leaves no orphan; a second up in the same run dir is refused") {
  Up up;
  up.start();
  REQUIRE(up.expect("all 6 services up"));
  const auto st = up.state();
  {
    auto second = up.start_launcher();
    auto status = second->wait(10);
    REQUIRE(status.has_value());
    CHECK(WEXITSTATUS(*status) == 1);
  }
  CHECK(up.state().launcher_pid == st.launcher_pid);  // the running stack is untouched
  up.launcher->signal(SIGKILL);
  REQUIRE(up.launcher->wait(5).has_value());
  for (const auto& s : st.services)
    CHECK_MESSAGE(wait_until(5, [&] { return !running(s.pid); }), s.node << " (pid " << s.pid << ") outlived its launcher");
  // Its state file is stale now: readers say so rather than trusting it.
  auto stale = launcher::read_state(up.run);
  REQUIRE_FALSE(stale.ok());
  CHECK(stale.error().code == proto::ErrorCode::Unavailable);
  // ... and a new `up` takes over the run dir.
  up.start();
  REQUIRE(up.expect("all 6 services up"));
  up.launcher->signal(SIGTERM);
  REQUIRE(up.launcher->wait(5).has_value());
}
