// The runtime's event loop and robot clock: timers in order, wake-ups from other threads, the
// shared epoch, call_on_loop, the boundary around callbacks, the off-thread assertion.
#define ACTIONPOOL_LOOP_CHECKS 1  // the assertion under test, whatever the build type
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <optional>
#include <vector>

#include "actionpool/runtime/loop.hpp"
#include "kv_service.hpp"

using actionpool::runtime::call_on_loop;
using actionpool::runtime::Clock;
using actionpool::runtime::Loop;
using actionpool::runtime::LoopOwned;
using actionpool::test::run_until;

TEST_CASE("timers run in time order, then insertion order; cancel removes one") {
  Loop loop;
  std::vector<int> order;
  const double t0 = loop.now();
  loop.call_at(t0 + 0.02, [&] { order.push_back(3); });
  loop.call_at(t0 + 0.01, [&] { order.push_back(1); });
  loop.call_at(t0 + 0.01, [&] { order.push_back(2); });
  auto gone = loop.call_at(t0 + 0.015, [&] { order.push_back(99); });
  loop.cancel(gone);
  loop.cancel(gone);
  CHECK(run_until(loop, [&] { return order.size() == 3; }, 5));
  CHECK(order == std::vector<int>{1, 2, 3});
  CHECK(loop.now() >= t0 + 0.02);
}

TEST_CASE("work posted from another thread wakes a loop blocked in its poll") {
  Loop loop;
  std::atomic<bool> ran{false};
  std::optional<actionpool::test::LoopThread> running(std::in_place, loop);  // no timers: it blocks in zmq_poll
  const double posted = Clock::wall_now();
  double ran_at = 0;
  auto fut = call_on_loop(loop, [&] {
    ran_at = Clock::wall_now();
    ran = true;
    return loop.on_loop_thread();
  });
  REQUIRE(fut.wait_for(std::chrono::seconds(5)) == std::future_status::ready);
  CHECK(fut.get());  // it ran on the loop's thread
  CHECK(ran);
  CHECK(ran_at - posted < 1.0);  // woken, not found by a periodic poll
}

TEST_CASE("call_on_loop returns values and exceptions, and runs inline on the loop's own thread") {
  Loop loop;
  actionpool::test::LoopThread running(loop);
  CHECK(call_on_loop(loop, [] { return 42; }).get() == 42);
  auto failing = call_on_loop(loop, []() -> int { throw std::runtime_error("nope"); });
  CHECK_THROWS_WITH(failing.get(), "nope");
  // From the loop thread itself the future is ready at once (no deadlock when waited on).
  auto nested = call_on_loop(loop, [&] {
    auto inner = call_on_loop(loop, [] { return 7; });
    return inner.wait_for(std::chrono::seconds(0)) == std::future_status::ready ? inner.get() : -1;
  });
  CHECK(nested.get() == 7);
}

TEST_CASE("a callback that throws is caught at the loop's boundary; the loop goes on") {
  Loop loop;
  int after = 0;
  loop.post([] { throw std::runtime_error("bad event"); });
  loop.post([&] { ++after; });
  CHECK(run_until(loop, [&] { return after == 1; }, 5));
}

TEST_CASE("robot time is time_scale x (wall - epoch) and agrees across clocks sharing the epoch") {
  const double epoch = Clock::wall_now() - 100.0;  // the robot started 100 wall seconds ago
  Clock a(epoch, 10.0);
  Clock b(epoch, 10.0);
  const double wall = Clock::wall_now();
  const double ta = a.now(), tb = b.now();
  CHECK(ta == doctest::Approx(10.0 * (wall - epoch)).epsilon(1e-4));
  CHECK(std::abs(ta - tb) < 0.01);
  CHECK(a.wall_until(ta + 5.0) == doctest::Approx(0.5).epsilon(0.05));

  // A loop at time_scale 50 runs a 1 s (robot) timer after ~20 ms of wall time.
  Loop fast(Clock(Clock::wall_now(), 50.0));
  const double wall0 = Clock::wall_now();
  bool fired = false;
  fast.call_after(1.0, [&] { fired = true; });
  CHECK(run_until(fast, [&] { return fired; }, 5));
  const double took = Clock::wall_now() - wall0;
  CHECK(took >= 0.019);
  CHECK(took < 1.0);
}

TEST_CASE("the clock is shared through the environment, and bad variables are named") {
  const auto env = Clock(1730000000.25, 4.0).environment();
  for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
  auto c = Clock::from_environment(1.0);
  REQUIRE(c.ok());
  CHECK(c->epoch() == doctest::Approx(1730000000.25));
  CHECK(c->time_scale() == 4.0);  // the launcher's scale wins over the config's default
  ::setenv("ACTIONPOOL_TIME_SCALE", "fast", 1);
  auto bad = Clock::from_environment();
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message == "ACTIONPOOL_TIME_SCALE='fast' is not a positive number");
  ::setenv("ACTIONPOOL_TIME_SCALE", "0", 1);
  CHECK_FALSE(Clock::from_environment().ok());
  ::unsetenv("ACTIONPOOL_TIME_SCALE");
  ::setenv("ACTIONPOOL_EPOCH", "yesterday", 1);
  auto bad_epoch = Clock::from_environment();
  REQUIRE_FALSE(bad_epoch.ok());
  CHECK(bad_epoch.error().message == "ACTIONPOOL_EPOCH='yesterday' is not a time in seconds since 1970");
  ::unsetenv("ACTIONPOOL_EPOCH");
  auto fresh = Clock::from_environment(2.0);
  REQUIRE(fresh.ok());
  CHECK(fresh->time_scale() == 2.0);
  CHECK(fresh->now() < 1.0);  // default epoch: now
}

TEST_CASE("loop-owned state touched off its loop's thread aborts (debug assertion)") {
  Loop loop;
  LoopOwned<std::vector<int>> owned(loop);
  owned->push_back(1);  // the constructing thread owns the loop until run(): allowed
  int err[2];
  REQUIRE(::pipe(err) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGABRT, SIG_DFL);  // not doctest's crash report
    ::dup2(err[1], STDERR_FILENO);
    std::thread other([&] { owned->push_back(2); });  // must abort
    other.join();
    ::_exit(0);
  }
  ::close(err[1]);
  std::string said;
  char buf[512];
  for (ssize_t n; (n = ::read(err[0], buf, sizeof buf)) > 0;) said.append(buf, static_cast<std::size_t>(n));
  ::close(err[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGABRT);
  CHECK(said.find("loop.hpp") != std::string::npos);
  CHECK(said.find("loop-owned state touched off its loop's thread") != std::string::npos);

  // From the loop's thread, through call(), it is fine.
  actionpool::test::LoopThread running(loop);
  CHECK(owned.call([](std::vector<int>& v) {
    v.push_back(3);
    return v.size();
  }).get() == 2);
}
