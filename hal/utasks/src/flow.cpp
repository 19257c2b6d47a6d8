// Small zero-time uTasks that make aPlan flow control practical: IF tests the truthiness of one
// value, these compute it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "registration.hpp"

namespace actionpool::utasks::detail {

namespace {

using hal::Step;
using proto::Severity;
using proto::ValueType;

class SetVariable final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    const proto::Value* v = input(ctx, "value");
    if (!v) return Step::fail("value is missing", Severity::Recoverable);
    ctx.outputs["result"] = *v;
    return Step::done();
  }
  Step step(hal::UTaskContext&) override { return Step::done(); }
};

enum class Op { Eq, Ne, Lt, Le, Gt, Ge };

// Both spellings, because '<' must be written &lt; in an XML attribute.
std::optional<Op> parse_op(const std::string& text) {
  static const std::array<std::pair<const char*, Op>, 14> ops{{{"==", Op::Eq}, {"=", Op::Eq}, {"eq", Op::Eq},
                                                               {"!=", Op::Ne}, {"<>", Op::Ne}, {"ne", Op::Ne},
                                                               {"<", Op::Lt}, {"lt", Op::Lt}, {"<=", Op::Le},
                                                               {"le", Op::Le}, {">", Op::Gt}, {"gt", Op::Gt},
                                                               {">=", Op::Ge}, {"ge", Op::Ge}}};
  for (const auto& [name, op] : ops)
    if (text == name) return op;
  return std::nullopt;
}

template <class T>
bool holds(Op op, const T& a, const T& b) {
  switch (op) {
    case Op::Eq: return a == b;
    case Op::Ne: return a != b;
    case Op::Lt: return a < b;
    case Op::Le: return a <= b;
    case Op::Gt: return a > b;
    case Op::Ge: return a >= b;
  }
  return false;
}

class Compare final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    const proto::Value* a = input(ctx, "a");
    const proto::Value* b = input(ctx, "b");
    if (!a || !b) return Step::fail(std::string(a ? "b" : "a") + " is missing", Severity::Recoverable);
    const proto::Value* op_value = input(ctx, "op");
    const std::string op_text = op_value ? op_value->as_string() : "==";
    auto op = parse_op(op_text);
    if (!op)
      return Step::fail("op '" + op_text + "' is not one of == != < <= > >= (or eq ne lt le gt ge)",
                        Severity::Recoverable);
    auto x = a->as_double(), y = b->as_double();
    const bool result = x && y ? holds(*op, *x, *y) : holds(*op, a->as_string(), b->as_string());
    ctx.outputs["result"] = result ? 1 : 0;
    return Step::done();
  }
  Step step(hal::UTaskContext&) override { return Step::done(); }
};

class Counter final : public hal::UTask {
 public:
  Step start(hal::UTaskContext& ctx) override {
    const proto::Value* v = input(ctx, "value");
    if (!v) return Step::fail("value is missing", Severity::Recoverable);
    auto value = v->as_int();
    if (!value) return Step::fail("value must be an Integer, got '" + v->as_string() + "'", Severity::Recoverable);
    std::int64_t step = 1;
    if (const proto::Value* s = input(ctx, "step")) {
      auto i = s->as_int();
      if (!i) return Step::fail("step must be an Integer, got '" + s->as_string() + "'", Severity::Recoverable);
      step = *i;
    }
    ctx.outputs["result"] = *value + step;
    return Step::done();
  }
  Step step(hal::UTaskContext&) override { return Step::done(); }
};

}  // namespace

void register_flow(hal::UTaskRegistry& registry) {
  registry.add({"SetVariable",
                "",
                "result = value: set a plan variable or copy one into another",
                {{"value", ValueType::Unknown, true, "the value"}},
                {{"result", ValueType::Unknown, false, "the same value"}}},
               [] { return std::make_unique<SetVariable>(); });
  registry.add({"Compare",
                "",
                "result = 1 if (a op b) else 0; numeric when both are numbers, else text",
                {{"a", ValueType::Unknown, true, "left operand"},
                 {"b", ValueType::Unknown, true, "right operand"},
                 {"op", ValueType::String, false, "== != < <= > >= (or eq ne lt le gt ge); default =="}},
                {{"result", ValueType::Integer, false, "1 or 0, for an IF"}}},
               [] { return std::make_unique<Compare>(); });
  registry.add({"Counter",
                "",
                "result = value + step: count loop turns",
                {{"value", ValueType::Integer, true, "the current count"},
                 {"step", ValueType::Integer, false, "added to value; default 1"}},
                {{"result", ValueType::Integer, false, "value + step"}}},
               [] { return std::make_unique<Counter>(); });
}

}  // namespace actionpool::utasks::detail
