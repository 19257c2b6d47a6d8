#pragma once
// Typed values as they appear in the thesis' XML (Parameter / ReturnValue: Double, Integer,
// String, Unknown) and as they flow between aPlan nodes, uTasks and the wire.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace actionpool::proto {

enum class ValueType { Unknown, Integer, Double, String };

// "Double"/"Float" -> Double, "Integer"/"Int" -> Integer, "String", "Unknown" (case-insensitive).
std::optional<ValueType> parse_value_type(std::string_view text);
std::string_view to_string(ValueType type);

// A dynamically typed value. Unknown holds no value (monostate).
class Value {
 public:
  Value() = default;
  Value(std::int64_t v) : v_(v) {}
  Value(int v) : v_(static_cast<std::int64_t>(v)) {}
  Value(double v) : v_(v) {}
  Value(std::string v) : v_(std::move(v)) {}
  Value(const char* v) : v_(std::string(v)) {}

  ValueType type() const;
  bool is_unknown() const { return std::holds_alternative<std::monostate>(v_); }

  // Conversions used by uTasks; nullopt when the value cannot be read as that type
  // (a String "5" reads as Integer 5; a Double 2.0 reads as Integer 2; Unknown reads as nothing).
  std::optional<std::int64_t> as_int() const;  // never rounds or wraps: 2.5, 1e30, 2^63, inf, NaN: none
  std::optional<double> as_double() const;
  std::string as_string() const;   // any value rendered as text; Unknown -> ""
  bool truthy() const;             // IF input: non-zero number, non-empty string other than "0"/"false"

  // Parse text of a given type, e.g. from an XML attribute. nullopt if it does not parse.
  static std::optional<Value> parse(ValueType type, std::string_view text);

  friend bool operator==(const Value&, const Value&) = default;

 private:
  std::variant<std::monostate, std::int64_t, double, std::string> v_;
};

// A named, typed parameter or return value (thesis Tables 6.2 and 6.4).
struct Parameter {
  std::string name;
  ValueType type = ValueType::Unknown;
  std::string value;  // raw text as written: a literal, or for uTask nodes possibly a variable name
  std::string description;
  int line = 0;       // source line, 0 if not from a file
  friend bool operator==(const Parameter&, const Parameter&) = default;
};

using ValueMap = std::map<std::string, Value, std::less<>>;

// Lists such as location="0.5, 0.3, 0.4": numbers separated by commas and/or spaces.
std::optional<std::vector<double>> parse_number_list(std::string_view text);

}  // namespace actionpool::proto
