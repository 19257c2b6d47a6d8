// The basic uTasks driven through their hooks directly, as the interpreter would, on a VirtualLoop.
#include <doctest/doctest.h>

#include <memory>

#include "actionpool/hal/event_loop.hpp"
#include "actionpool/hal/utask.hpp"
#include "actionpool/utasks/basic_utasks.hpp"
#include "test_robot.hpp"

using namespace actionpool;
using hal::Step;
using proto::Value;

namespace {

struct Bench {
  hal::VirtualLoop loop;
  test::TestRobot robot;
  hal::UTaskRegistry registry;
  int wakes = 0;
  Bench() { utasks::register_basic_utasks(registry); }

  std::unique_ptr<hal::UTask> make(const char* node_name) {
    auto t = registry.create(node_name);
    REQUIRE(t);
    return t;
  }
  hal::UTaskContext context(proto::ValueMap inputs) {
    return hal::UTaskContext{loop, robot, std::move(inputs), {}, [this] { ++wakes; }, "PS"};
  }
};

// Start a zero-time uTask and return what it did.
Step run_now(Bench& b, const char* name, hal::UTaskContext& ctx) { return b.make(name)->start(ctx); }

}  // namespace

TEST_CASE("the basic uTasks are registered with their parameters and return values") {
  Bench b;
  const auto* sleep = b.registry.info("PS_uTaskSleep");
  REQUIRE(sleep);
  REQUIRE(sleep->params.size() == 1);
  CHECK(sleep->params[0].name == "sleepTime");
  CHECK(sleep->params[0].type == proto::ValueType::Double);
  CHECK(sleep->params[0].required);
  const auto* tmpl = b.registry.info("PS_uTaskTemplate");
  REQUIRE(tmpl);
  REQUIRE(tmpl->params.size() == 3);
  CHECK(tmpl->params[0].type == proto::ValueType::String);
  CHECK(tmpl->params[1].type == proto::ValueType::Integer);
  CHECK(tmpl->params[2].type == proto::ValueType::Double);
  REQUIRE(tmpl->returns.size() == 1);
  CHECK(tmpl->returns[0].name == "retName1");
  for (const char* name : {"base_uTaskSleep", "ptu_uTaskCompare", "X_uTaskCounter", "PS_uTaskSetVariable"}) {
    CAPTURE(name);
    CHECK(b.registry.info(name));
  }
  CHECK_FALSE(b.registry.info("PS_uTaskGoto"));  // a HAL uTask, not a basic one
}

TEST_CASE("Sleep asks to be stepped when its time is up, and not before") {
  Bench b;
  b.loop.run_until(10.0);
  auto sleep = b.make("PS_uTaskSleep");
  auto ctx = b.context({{"sleepTime", 2.5}});
  Step s = sleep->start(ctx);
  CHECK(s.kind == Step::Kind::Running);
  CHECK(s.wake_at == doctest::Approx(12.5));
  b.loop.run_until(11.0);
  s = sleep->step(ctx);  // an early step only reports progress
  CHECK(s.kind == Step::Kind::Running);
  CHECK(s.wake_at == doctest::Approx(12.5));
  b.loop.run_until(12.5);
  CHECK(sleep->step(ctx).kind == Step::Kind::Done);
}

TEST_CASE("Sleep: pause freezes the remaining time, resume continues it") {
  Bench b;
  auto sleep = b.make("PS_uTaskSleep");
  auto ctx = b.context({{"sleepTime", 5.0}});
  REQUIRE(sleep->start(ctx).wake_at == doctest::Approx(5.0));
  b.loop.run_until(2.0);
  sleep->pause(ctx);
  b.loop.run_until(10.0);
  sleep->resume(ctx);
  Step s = sleep->step(ctx);
  CHECK(s.kind == Step::Kind::Running);
  CHECK(s.wake_at == doctest::Approx(13.0));
  b.loop.run_until(12.9);
  CHECK(sleep->step(ctx).kind == Step::Kind::Running);
  b.loop.run_until(13.0);
  CHECK(sleep->step(ctx).kind == Step::Kind::Done);
}

TEST_CASE("Sleep of zero ends on its first step; bad or missing sleepTime is a recoverable error") {
  Bench b;
  auto ctx0 = b.context({{"sleepTime", 0.0}});
  auto sleep = b.make("PS_uTaskSleep");
  Step s = sleep->start(ctx0);
  CHECK(s.wake_at == doctest::Approx(0.0));
  CHECK(sleep->step(ctx0).kind == Step::Kind::Done);

  for (auto inputs : {proto::ValueMap{}, proto::ValueMap{{"sleepTime", "soon"}}, proto::ValueMap{{"sleepTime", -1.0}}}) {
    auto ctx = b.context(inputs);
    Step f = b.make("PS_uTaskSleep")->start(ctx);
    CHECK(f.kind == Step::Kind::Failed);
    CHECK(f.error.severity == proto::Severity::Recoverable);
  }
  auto ctx = b.context({{"sleepTime", "soon"}});
  CHECK(b.make("PS_uTaskSleep")->start(ctx).error.message == "sleepTime must be a number of seconds >= 0, got 'soon'");
}

TEST_CASE("Template returns retName1 = varName2 and does nothing else") {
  Bench b;
  auto ctx = b.context({{"varName1", "Plan param"}, {"varName2", 12}, {"varName3", 1.2}});
  CHECK(run_now(b, "PS_uTaskTemplate", ctx).kind == Step::Kind::Done);
  CHECK(ctx.outputs == proto::ValueMap{{"retName1", 12}});

  auto none = b.context({});
  CHECK(run_now(b, "PS_uTaskTemplate", none).kind == Step::Kind::Done);
  CHECK(none.outputs.empty());

  auto bad = b.context({{"varName2", "twelve"}});
  Step s = run_now(b, "PS_uTaskTemplate", bad);
  CHECK(s.kind == Step::Kind::Failed);
  CHECK(s.error.message == "varName2 must be an Integer, got 'twelve'");
}

TEST_CASE("SetVariable passes its value through unchanged") {
  Bench b;
  for (const Value& v : {Value(3), Value(2.5), Value("text")}) {
    auto ctx = b.context({{"value", v}});
    CHECK(run_now(b, "PS_uTaskSetVariable", ctx).kind == Step::Kind::Done);
    CHECK(ctx.outputs.at("result") == v);
    CHECK(ctx.outputs.at("result").type() == v.type());
  }
  auto missing = b.context({});
  CHECK(run_now(b, "PS_uTaskSetVariable", missing).kind == Step::Kind::Failed);
}

TEST_CASE("Compare: numbers numerically, text as text, both operator spellings") {
  Bench b;
  struct Case {
    Value a, b;
    const char* op;
    int result;
  };
  const Case cases[] = {
      {3, 3, "==", 1},       {3, 3.0, "eq", 1},      {3, 4, "!=", 1},   {3, 4, "ne", 1},   {3, 4, "<", 1},
      {4, 3, "lt", 0},       {3, 3, "<=", 1},        {3, 3, "le", 1},   {10, 9, ">", 1},   {9, 10, "gt", 0},
      {"10", 9, ">=", 1},    {2.5, "2.5", "ge", 1},  {"abc", "abd", "<", 1},  // text
      {"10", "9", ">", 1},   // both read as numbers: 10 > 9 (as text it would be false)
      {"apple", "apple", "=", 1}, {"apple", "pear", "<>", 1},
  };
  for (const auto& c : cases) {
    CAPTURE(c.a.as_string());
    CAPTURE(c.op);
    CAPTURE(c.b.as_string());
    auto ctx = b.context({{"a", c.a}, {"b", c.b}, {"op", c.op}});
    REQUIRE(run_now(b, "PS_uTaskCompare", ctx).kind == Step::Kind::Done);
    CHECK(ctx.outputs.at("result") == Value(c.result));
  }
  auto default_op = b.context({{"a", 1}, {"b", 2}});
  run_now(b, "PS_uTaskCompare", default_op);
  CHECK(default_op.outputs.at("result") == Value(0));

  auto bad = b.context({{"a", 1}, {"b", 2}, {"op", "=>"}});
  Step s = run_now(b, "PS_uTaskCompare", bad);
  CHECK(s.kind == Step::Kind::Failed);
  CHECK(s.error.message == "op '=>' is not one of == != < <= > >= (or eq ne lt le gt ge)");
  auto half = b.context({{"a", 1}});
  CHECK(run_now(b, "PS_uTaskCompare", half).error.message == "b is missing");
}

TEST_CASE("Counter adds step (default 1) to value") {
  Bench b;
  auto up = b.context({{"value", 4}});
  run_now(b, "PS_uTaskCounter", up);
  CHECK(up.outputs.at("result") == Value(5));
  auto down = b.context({{"value", 4}, {"step", -3}});
  run_now(b, "PS_uTaskCounter", down);
  CHECK(down.outputs.at("result") == Value(1));
  auto bad = b.context({{"value", "many"}});
  Step s = run_now(b, "PS_uTaskCounter", bad);
  CHECK(s.kind == Step::Kind::Failed);
  CHECK(s.error.message == "value must be an Integer, got 'many'");
}
