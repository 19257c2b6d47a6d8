// Small zero-time uTasks that make aPlan flow control practical: IF tests the truthiness of one
// value, these compute it.
#include <array>
#include <cmath>
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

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

bool holds(Op op, std::partial_ordering c) {
  switch (op) {
    case Op::Eq: return c == 0;
    case Op::Ne: return c != 0;  // also true when unordered (NaN)
    case Op::Lt: return c < 0;
    case Op::Le: return c <= 0;
    case Op::Gt: return c > 0;
    case Op::Ge: return c >= 0;
  }
  return false;
}

// A number as given: an Integer stays an exact int64 (a double has only 53 bits), a Double a double.
using Number = std::variant<std::int64_t, double>;

std::optional<Number> number(const proto::Value& v) {
  switch (v.type()) {
    case ValueType::Integer: return Number(*v.as_int());
    case ValueType::Double: return Number(*v.as_double());
    case ValueType::String: {
      const std::string text = v.as_string();
      if (auto i = proto::Value::parse(ValueType::Integer, text)) return Number(*i->as_int());
      if (auto d = proto::Value::parse(ValueType::Double, text)) return Number(*d->as_double());
      return std::nullopt;
    }
    case ValueType::Unknown: break;
  }
  return std::nullopt;
}

// i <=> d exactly, without converting i to double.
std::partial_ordering compare_exact(std::int64_t i, double d) {
  constexpr double two63 = 9223372036854775808.0;
  if (std::isnan(d)) return std::partial_ordering::unordered;
  if (d >= two63) return std::partial_ordering::less;
  if (d < -two63) return std::partial_ordering::greater;
  const double whole = std::trunc(d);  // in [-2^63, 2^63): exact as an int64
  const auto w = static_cast<std::int64_t>(whole);
  if (i != w) return i <=> w;
  return 0.0 <=> d - whole;  // same whole part: the fraction decides
}

std::partial_ordering compare(const Number& a, const Number& b) {
  if (auto ai = std::get_if<std::int64_t>(&a)) {
    if (auto bi = std::get_if<std::int64_t>(&b)) return *ai <=> *bi;
    return compare_exact(*ai, std::get<double>(b));
  }
  const double ad = std::get<double>(a);
  if (auto bi = std::get_if<std::int64_t>(&b)) return 0 <=> compare_exact(*bi, ad);
  return ad <=> std::get<double>(b);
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
    auto x = number(*a), y = number(*b);
    const bool result = x && y ? holds(*op, compare(*x, *y)) : holds(*op, a->as_string() <=> b->as_string());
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
    std::int64_t sum = 0;
    if (__builtin_add_overflow(*value, step, &sum))
      return Step::fail("value + step overflows an Integer (" + std::to_string(*value) + " + " + std::to_string(step) + ")",
                        Severity::Recoverable);
    ctx.outputs["result"] = sum;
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
                "result = 1 if (a op b) else 0; numeric when both are numbers (integers exactly), else text",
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
