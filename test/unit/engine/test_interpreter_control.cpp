// Control of a running aPlan (SPEC §1.6, §1.8): pause / resume / abort at any node, uTask errors
// with their severity, and the guard against zero-time loops.
#include "interpreter_fixture.hpp"

#include <functional>

using namespace aptest;

namespace {

// START -> Sleep(sleep) -> Probe(duration) -> FINAL
Plan sleep_then_probe(const std::string& sleep, const std::string& probe) {
  Plan p;
  p.nodes = {Start(), N(1, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, sleep)}),
             N(2, "PS_uTaskProbe", "PS", {P("duration", ValueType::Double, probe)}), Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 9)};
  return p;
}

// START -> Counter(var_n + 1) -> IF(literal 0) --false--> Counter ...; true exit to FINAL (never).
Plan zero_time_loop() {
  Plan p;
  p.parameters = {P("var_n", ValueType::Integer, "0")};
  p.nodes = {Start(),
             N(1, "PS_uTaskCounter", "PS", {P("value", ValueType::Integer, "var_n")}, {P("result", ValueType::Integer, "var_n")}),
             If(2, ValueType::Integer, "0"), Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 9, 2), C(2, 1, 3)};
  return p;
}

}  // namespace

TEST_CASE("pause during Sleep freezes its remaining time; resume continues with exactly what was left") {
  Fixture f;
  auto& run = f.start(sleep_then_probe("5.0", "1.0"));
  f.loop.run_until(2.0);
  run.pause();
  f.loop.run_until(10.0);
  CHECK(f.done_calls == 0);
  CHECK(f.entered("PS_uTaskProbe") == 0);
  CHECK(f.loop.pending() == 0);  // a paused plan does not poll
  run.resume();
  f.loop.run_until_true([&] { return f.entered("PS_uTaskProbe") == 1; });
  CHECK(f.loop.now() == doctest::Approx(13.0));  // 10 + the 3 s Sleep had left
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK_FALSE(f.result->error);
  CHECK(f.done_at == doctest::Approx(14.0));
}

TEST_CASE("pause and resume call the running uTask's hooks once each; repeated calls are no-ops") {
  Fixture f;
  auto& run = f.start(single(N(0, "PS_uTaskProbe", "PS", {P("duration", ValueType::Double, "4")})));
  f.loop.run_until(1.0);
  run.pause();
  run.pause();
  CHECK(f.probe->pauses == 1);
  f.loop.run_until(3.0);
  run.resume();
  run.resume();
  CHECK(f.probe->resumes == 1);
  f.loop.run_until_idle();
  // Probe keeps its absolute end time (it does not freeze like Sleep), so it ends at 4; it was
  // stepped at once after resume to report where it is.
  CHECK(f.done_at == doctest::Approx(4.0));
  CHECK(f.probe->step_times == std::vector<double>{3.0, 4.0});
}

TEST_CASE("pause before the first node and between nodes holds the plan where it is") {
  Fixture f;
  auto& run = f.start(sleep_then_probe("5.0", "1.0"));
  run.pause();  // nothing has run yet
  f.loop.run_until(100.0);
  CHECK(f.events.empty());
  run.resume();
  f.loop.run_until_idle();
  CHECK(f.done_at == doctest::Approx(106.0));

  // Paused on entering the Probe node, i.e. after Sleep ended and before Probe started.
  Fixture g;
  g.on_node = [&](const engine::NodeEvent& e) {
    if (e.node_name == "PS_uTaskProbe") g.run->pause();
  };
  g.start(sleep_then_probe("5.0", "1.0"));
  g.loop.run_until(20.0);
  CHECK(g.probe->starts == 0);
  CHECK(g.done_calls == 0);
  g.run->resume();
  g.loop.run_until_idle();
  CHECK(g.entered("PS_uTaskProbe") == 1);  // announced once, not again on resume
  CHECK(g.probe->starts == 1);
  CHECK(g.done_at == doctest::Approx(21.0));
}

TEST_CASE("abort calls the running uTask's abort hook exactly once and done is never called") {
  Fixture f;
  auto& run = f.start(sleep_then_probe("1.0", "10.0"));
  f.loop.run_until(5.0);
  REQUIRE(f.probe->starts == 1);
  run.abort();
  CHECK(f.probe->aborts == 1);
  run.abort();
  run.pause();
  run.resume();
  CHECK(f.loop.run_until_idle());
  CHECK(f.probe->aborts == 1);
  CHECK(f.probe->pauses == 0);
  CHECK(f.done_calls == 0);
  CHECK(f.loop.pending() == 0);
  f.run.reset();  // destroying an aborted run does nothing more
  CHECK(f.probe->aborts == 1);
}

TEST_CASE("abort while paused interrupts the paused uTask once") {
  Fixture f;
  auto& run = f.start(single(N(0, "PS_uTaskProbe", "PS", {P("duration", ValueType::Double, "10")})));
  f.loop.run_until(2.0);
  run.pause();
  run.abort();
  f.loop.run_until_idle();
  CHECK(f.probe->pauses == 1);
  CHECK(f.probe->aborts == 1);
  CHECK(f.probe->resumes == 0);
  CHECK(f.done_calls == 0);
}

TEST_CASE("abort between nodes: the next uTask never starts") {
  Fixture f;
  f.on_node = [&](const engine::NodeEvent& e) {
    if (e.node_name == "PS_uTaskProbe") f.run->abort();
  };
  f.start(sleep_then_probe("5.0", "1.0"));
  CHECK(f.loop.run_until_idle());
  CHECK(f.probe->created == 0);
  CHECK(f.probe->aborts == 0);
  CHECK(f.done_calls == 0);
  CHECK(f.loop.now() == doctest::Approx(5.0));
}

TEST_CASE("destroying a running PlanRun aborts it silently; destroying it inside done is safe") {
  Fixture f;
  f.start(single(N(0, "PS_uTaskProbe", "PS", {P("duration", ValueType::Double, "10")})));
  f.loop.run_until(1.0);
  f.run.reset();
  CHECK(f.probe->aborts == 1);
  CHECK(f.loop.run_until_idle());
  CHECK(f.done_calls == 0);

  Fixture g;
  int done = 0;
  g.run = g.interpreter->start(single(N(0, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "1")})), {},
                               [&](engine::PlanResult) {
                                 ++done;
                                 g.run.reset();  // the pool drops its handle when the aPlan ends
                               });
  CHECK(g.loop.run_until_idle());
  CHECK(done == 1);
  CHECK_FALSE(g.run);
}

TEST_CASE("a uTask error ends the plan with its message and severity, the node named as source") {
  for (auto [severity_text, severity] : {std::pair{"fatal", proto::Severity::Fatal},
                                         std::pair{"recoverable", proto::Severity::Recoverable}}) {
    CAPTURE(severity_text);
    Fixture f;
    Plan p = sleep_then_probe("1.0", "1.0");
    p.nodes[2].parameters.push_back(P("fail", ValueType::String, "gripper jammed"));
    p.nodes[2].parameters.push_back(P("severity", ValueType::String, severity_text));
    f.start(p);
    f.loop.run_until_idle();
    REQUIRE(f.done_calls == 1);
    REQUIRE(f.result->error);
    CHECK(f.result->error->message == "gripper jammed");
    CHECK(f.result->error->severity == severity);
    CHECK(f.result->error->source == "uTask PS_uTaskProbe (node 2)");
    CHECK(f.done_at == doctest::Approx(1.0));
    CHECK(f.entered("FINALSTATE") == 0);
    CHECK(f.probe->aborts == 0);  // a failed uTask has ended; it is not interrupted
  }
}

TEST_CASE("a uTask that throws fails the plan, not the pool") {
  Fixture f;
  f.start(single(N(0, "PS_uTaskProbe", "PS", {P("throw", ValueType::String, "driver crashed")})));
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  REQUIRE(f.result->error);
  CHECK(f.result->error->message == "uTask threw: driver crashed");
  CHECK(f.result->error->severity == proto::Severity::Fatal);
  CHECK(f.result->error->source == "uTask PS_uTaskProbe (node 1)");
}

TEST_CASE("Sleep rejects a negative sleepTime as a recoverable error") {
  // A literal is refused before anything runs (hal::UTaskParam::minimum) ...
  Fixture f;
  f.start(single(N(0, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "-2")})));
  f.loop.run_until_idle();
  REQUIRE(f.result);
  REQUIRE(f.result->error);
  CHECK(f.result->error->severity == proto::Severity::Recoverable);
  CHECK(f.result->error->message == "node 1 (PS_uTaskSleep): parameter sleepTime: '-2', below the least value 0 it takes");
  CHECK(f.events.empty());
  // ... a value computed while the plan runs by Sleep itself.
  Fixture g;
  Plan p;
  p.nodes = {Start(),
             N(1, "PS_uTaskSetVariable", "PS", {P("value", ValueType::Double, "-2")}, {P("result", ValueType::Double, "var_t")}),
             N(2, "PS_uTaskSleep", "PS", {P("sleepTime", ValueType::Double, "var_t")}), Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 9)};
  g.start(p);
  g.loop.run_until_idle();
  REQUIRE(g.result);
  REQUIRE(g.result->error);
  CHECK(g.result->error->severity == proto::Severity::Recoverable);
  CHECK(g.result->error->message == "sleepTime must be a number of seconds >= 0, got '-2'");
}

TEST_CASE("a zero-time loop yields to the event loop: other events run, robot time moves, abort stops it") {
  engine::InterpreterOptions options;
  options.max_transitions_per_turn = 100;
  options.yield_delay = 1e-3;
  Fixture f(options);
  f.start(zero_time_loop());
  double other_ran_at = -1;
  f.loop.call_at(0.05, [&] { other_ran_at = f.loop.now(); });
  f.loop.run_until(1.0);  // returns: the loop does not spin inside one turn
  CHECK(other_ran_at == doctest::Approx(0.05));
  CHECK(f.done_calls == 0);
  // 100 transitions per turn, one turn per millisecond: about 1000 turns of 50 Counter entries.
  const int counters = f.entered("PS_uTaskCounter");
  CHECK(counters >= 50 * 990);
  CHECK(counters <= 50 * 1010);
  f.run->abort();
  CHECK(f.loop.run_until_idle());
  CHECK(f.done_calls == 0);
  CHECK(f.entered("PS_uTaskCounter") == counters);
}

TEST_CASE("a finite zero-time loop of 1000 turns completes with the right count") {
  Fixture f;
  Plan p;
  p.return_values = {P("var_n", ValueType::Integer, "0")};
  p.nodes = {Start(),
             N(1, "PS_uTaskCounter", "PS", {P("value", ValueType::Integer, "var_n")}, {P("result", ValueType::Integer, "var_n")}),
             N(2, "PS_uTaskCompare", "PS",
               {P("a", ValueType::Integer, "var_n"), P("op", ValueType::String, ">="), P("b", ValueType::Integer, "1000")},
               {P("result", ValueType::Integer, "var_done")}),
             If(3, ValueType::Integer, "var_done"), Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 3), C(3, 9, 2), C(3, 1, 3)};
  f.start(p);
  f.loop.run_until_idle();
  REQUIRE(f.done_calls == 1);
  CHECK(f.ret("var_n") == Value(1000));
  // 3002 transitions at 256 per turn: 11 yields of 1 ms.
  CHECK(f.done_at == doctest::Approx(0.011));
}

namespace {

// PS_uTaskReenter: calls `inside` from its start hook (as a uTask that calls back into the pool
// would), then runs for 2 s; counts its hooks.
struct Reenter final : hal::UTask {
  std::function<void(hal::UTaskContext&)> inside;
  std::shared_ptr<ProbeLog> log;
  hal::Step start(hal::UTaskContext& ctx) override {
    ++log->starts;
    inside(ctx);
    return hal::Step::running(ctx.loop.now() + 2.0);
  }
  hal::Step step(hal::UTaskContext& ctx) override {
    ++log->steps;
    log->step_times.push_back(ctx.loop.now());
    return hal::Step::running(ctx.loop.now() + 2.0);  // never done by itself: a test ends it
  }
  void pause(hal::UTaskContext&) override { ++log->pauses; }
  void resume(hal::UTaskContext&) override { ++log->resumes; }
  void abort(hal::UTaskContext&) override { ++log->aborts; }
};

void add_reenter(Fixture& f, std::function<void(hal::UTaskContext&)> inside) {
  auto log = f.probe;
  f.utasks.add({"Reenter", "", "test", {}, {}}, [log, inside] {
    auto t = std::make_unique<Reenter>();
    t->inside = inside;
    t->log = log;
    return t;
  });
}

}  // namespace

TEST_CASE("abort from inside a uTask's own hook interrupts it once, after the hook returns") {
  Fixture f;
  add_reenter(f, [&](hal::UTaskContext&) {
    f.run->abort();
    CHECK(f.probe->aborts == 0);  // not while its start hook is still running
  });
  f.start(single(N(0, "PS_uTaskReenter")));
  CHECK(f.loop.run_until_idle());
  CHECK(f.probe->starts == 1);
  CHECK(f.probe->aborts == 1);
  CHECK(f.probe->steps == 0);
  CHECK(f.done_calls == 0);
}

TEST_CASE("pause from inside a uTask's hook takes effect when the hook returns; resume continues") {
  Fixture f;
  add_reenter(f, [&](hal::UTaskContext&) { f.run->pause(); });
  f.start(single(N(0, "PS_uTaskReenter")));
  f.loop.run_until(10.0);
  CHECK(f.probe->pauses == 1);
  CHECK(f.probe->steps == 0);
  CHECK(f.loop.pending() == 0);
  f.run->resume();
  f.loop.run_until(10.5);
  CHECK(f.probe->resumes == 1);
  CHECK(f.probe->step_times == std::vector<double>{10.0});
  f.run->abort();
  CHECK(f.probe->aborts == 1);
  CHECK(f.done_calls == 0);
}

TEST_CASE("wake() from inside start steps the uTask on the next turn instead of at its requested time") {
  Fixture f;
  add_reenter(f, [](hal::UTaskContext& ctx) { ctx.wake(); });
  f.start(single(N(0, "PS_uTaskReenter")));
  f.loop.run_until(1.0);
  CHECK(f.probe->step_times == std::vector<double>{0.0});
  f.run->abort();
}

TEST_CASE("a stale wake() of a finished uTask does not step the next one") {
  Fixture f;
  std::function<void()> stale;
  add_reenter(f, [&](hal::UTaskContext&) {});
  // A uTask that keeps its wake callback and ends at once, then the long-running Reenter.
  struct Keeper final : hal::UTask {
    std::function<void()>* out;
    hal::Step start(hal::UTaskContext& ctx) override {
      *out = ctx.wake;
      return hal::Step::done();
    }
    hal::Step step(hal::UTaskContext&) override { return hal::Step::done(); }
  };
  f.utasks.add({"Keeper", "", "test", {}, {}}, [&stale] {
    auto k = std::make_unique<Keeper>();
    k->out = &stale;
    return k;
  });
  Plan p;
  p.nodes = {Start(), N(1, "PS_uTaskKeeper"), N(2, "PS_uTaskReenter"), Final(9)};
  p.connections = {C(0, 1), C(1, 2), C(2, 9)};
  f.start(p);
  f.loop.run_until(0.5);
  REQUIRE(stale);
  stale();
  f.loop.run_until(1.0);
  CHECK(f.probe->steps == 0);  // Reenter still waits for its own time (2.0)
  f.loop.run_until(2.0);
  CHECK(f.probe->step_times == std::vector<double>{2.0});
  f.run->abort();
  f.run.reset();
  stale();  // after the run is gone: nothing happens, nothing crashes
  CHECK(f.loop.run_until_idle());
}

TEST_CASE("a uTask that polls 'next turn' forever does not freeze virtual time") {
  engine::InterpreterOptions options;
  options.max_transitions_per_turn = 50;
  Fixture f(options);
  struct Poller final : hal::UTask {
    int* steps;
    hal::Step start(hal::UTaskContext& ctx) override { return hal::Step::running(ctx.loop.now()); }
    hal::Step step(hal::UTaskContext& ctx) override {
      ++*steps;
      return hal::Step::running(ctx.loop.now());
    }
  };
  int steps = 0;
  f.utasks.add({"Poller", "", "test", {}, {}}, [&steps] {
    auto p = std::make_unique<Poller>();
    p->steps = &steps;
    return p;
  });
  f.start(single(N(0, "PS_uTaskPoller")));
  f.loop.run_until(0.1);  // returns
  // 50 steps per millisecond of robot time, each "next turn" step a separate loop event.
  CHECK(steps >= 50 * 99);
  CHECK(steps <= 50 * 101);
  f.run->abort();
  CHECK(f.loop.run_until_idle());
}
