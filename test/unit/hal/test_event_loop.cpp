#include <doctest/doctest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/utask.hpp"

using actionpool::hal::RealLoop;
using actionpool::hal::UTaskRegistry;
using actionpool::hal::VirtualLoop;

TEST_CASE("VirtualLoop runs events in time then insertion order") {
  VirtualLoop loop;
  std::vector<int> order;
  loop.call_at(2.0, [&] { order.push_back(3); });
  loop.call_at(1.0, [&] { order.push_back(1); });
  loop.call_at(1.0, [&] { order.push_back(2); });
  loop.run_until(1.5);
  CHECK(order == std::vector<int>{1, 2});
  CHECK(loop.now() == doctest::Approx(1.5));
  loop.run_until_idle();
  CHECK(order == std::vector<int>{1, 2, 3});
  CHECK(loop.now() == doctest::Approx(2.0));
}

TEST_CASE("VirtualLoop cancel removes a pending timer and ignores stale ids") {
  VirtualLoop loop;
  int fired = 0;
  auto id = loop.call_after(1.0, [&] { ++fired; });
  loop.cancel(id);
  loop.cancel(id);
  loop.cancel(9999);
  loop.run_until_idle();
  CHECK(fired == 0);
  CHECK(loop.pending() == 0);
}

TEST_CASE("VirtualLoop events may schedule more events, past times run now") {
  VirtualLoop loop(10.0);
  std::vector<double> at;
  loop.post([&] {
    at.push_back(loop.now());
    loop.call_at(5.0, [&] { at.push_back(loop.now()); });  // in the past: runs at once, time does not go back
    loop.call_after(0.5, [&] { at.push_back(loop.now()); });
  });
  loop.run_until_idle();
  REQUIRE(at.size() == 3);
  CHECK(at[0] == doctest::Approx(10.0));
  CHECK(at[1] == doctest::Approx(10.0));
  CHECK(at[2] == doctest::Approx(10.5));
}

TEST_CASE("VirtualLoop run_until_true stops at the predicate or the limit") {
  VirtualLoop loop;
  int n = 0;
  for (int i = 1; i <= 10; ++i) loop.call_at(i, [&] { ++n; });
  CHECK(loop.run_until_true([&] { return n == 4; }));
  CHECK(loop.now() == doctest::Approx(4.0));
  CHECK_FALSE(loop.run_until_true([&] { return n == 100; }, 6.5));
  CHECK(n == 6);
}

namespace {
double wall() {  // the clock RealLoop scales
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

TEST_CASE("RealLoop runs work posted from another thread and honours time_scale") {
  RealLoop loop(100.0);  // 100x faster than the wall clock
  double started = loop.now();
  double fired_at = -1;
  std::thread poster([&] {
    loop.post([&] {
      loop.call_after(1.0, [&] {  // 1 s robot time = 10 ms wall time
        fired_at = loop.now();
        loop.stop();
      });
    });
  });
  const double wall_before = wall();
  loop.run();
  const double wall_after = wall();
  poster.join();
  CHECK(fired_at - started >= 1.0);
  // The scale itself: robot time between two readings is 100 x the wall time between them,
  // bracketed by wall readings on both sides (exact whatever the scheduler does). With the scale
  // ignored the robot interval would be 1/100 of the bracket.
  const double w0a = wall(), r0 = loop.now(), w0b = wall();
  while (wall() - w0b < 0.02) {
  }
  const double w1a = wall(), r1 = loop.now(), w1b = wall();
  CHECK((r1 - r0) / 100.0 >= w1a - w0b - 1e-6);
  CHECK((r1 - r0) / 100.0 <= w1b - w0a + 1e-6);
  CHECK(wall_after - wall_before < fired_at - started);  // 1 robot second took well under 1 s of wall time
}

TEST_CASE("UTaskRegistry resolves <CATEGORY>_uTask<Name>, resource-specific first") {
  UTaskRegistry reg;
  struct Dummy : actionpool::hal::UTask {
    int kind;
    explicit Dummy(int k) : kind(k) {}
    actionpool::hal::Step start(actionpool::hal::UTaskContext&) override { return actionpool::hal::Step::done(); }
    actionpool::hal::Step step(actionpool::hal::UTaskContext&) override { return actionpool::hal::Step::done(); }
  };
  reg.add({"Sleep", "", "generic", {}, {}}, [] { return std::make_unique<Dummy>(1); });
  reg.add({"Sleep", "ptu", "ptu-specific", {}, {}}, [] { return std::make_unique<Dummy>(2); });
  auto split = UTaskRegistry::split_name("PS_uTaskSleep");
  REQUIRE(split);
  CHECK(split->first == "PS");
  CHECK(split->second == "Sleep");
  CHECK_FALSE(UTaskRegistry::split_name("STARTSTATE"));
  CHECK_FALSE(UTaskRegistry::split_name("_uTaskX"));
  auto generic = reg.create("PS_uTaskSleep");
  auto specific = reg.create("ptu_uTaskSleep");
  REQUIRE(generic);
  REQUIRE(specific);
  CHECK(dynamic_cast<Dummy*>(generic.get())->kind == 1);
  CHECK(dynamic_cast<Dummy*>(specific.get())->kind == 2);
  CHECK(reg.create("PS_uTaskNope") == nullptr);
}
