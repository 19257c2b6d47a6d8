#include "actionpool/proto/value.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "actionpool/proto/error.hpp"

namespace actionpool::proto {

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}
std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}
std::optional<double> to_double(std::string_view s) {
  s = trim(s);
  if (s.empty()) return std::nullopt;
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}
std::optional<std::int64_t> to_int(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}
// A double that is a whole number an int64 can hold; nullopt for 2.5, 1e30, inf and NaN (never
// rounded, never wrapped). -2^63 is exact in a double; 2^63 is the first double out of range.
std::optional<std::int64_t> whole(double d) {
  constexpr double two63 = 9223372036854775808.0;
  if (!std::isfinite(d) || d != std::trunc(d) || d < -two63 || d >= two63) return std::nullopt;
  return static_cast<std::int64_t>(d);
}
}  // namespace

std::optional<ValueType> parse_value_type(std::string_view text) {
  const std::string t = lower(trim(text));
  if (t == "double" || t == "float") return ValueType::Double;
  if (t == "integer" || t == "int") return ValueType::Integer;
  if (t == "string") return ValueType::String;
  if (t == "unknown" || t.empty()) return ValueType::Unknown;
  return std::nullopt;
}

std::string_view to_string(ValueType type) {
  switch (type) {
    case ValueType::Double: return "Double";
    case ValueType::Integer: return "Integer";
    case ValueType::String: return "String";
    case ValueType::Unknown: break;
  }
  return "Unknown";
}

std::string_view to_string(Severity severity) {
  return severity == Severity::Fatal ? "fatal" : "recoverable";
}

ValueType Value::type() const {
  switch (v_.index()) {
    case 1: return ValueType::Integer;
    case 2: return ValueType::Double;
    case 3: return ValueType::String;
    default: return ValueType::Unknown;
  }
}

std::optional<std::int64_t> Value::as_int() const {
  if (auto i = std::get_if<std::int64_t>(&v_)) return *i;
  if (auto d = std::get_if<double>(&v_)) return whole(*d);
  if (auto s = std::get_if<std::string>(&v_)) {
    if (auto i = to_int(*s)) return i;
    if (auto d = to_double(*s)) return whole(*d);
  }
  return std::nullopt;
}

std::optional<double> Value::as_double() const {
  if (auto i = std::get_if<std::int64_t>(&v_)) return static_cast<double>(*i);
  if (auto d = std::get_if<double>(&v_)) return *d;
  if (auto s = std::get_if<std::string>(&v_)) return to_double(*s);
  return std::nullopt;
}

std::string Value::as_string() const {
  if (auto i = std::get_if<std::int64_t>(&v_)) return std::to_string(*i);
  if (auto d = std::get_if<double>(&v_)) {
    std::ostringstream os;
    os.precision(17);
    os << *d;
    return os.str();
  }
  if (auto s = std::get_if<std::string>(&v_)) return *s;
  return {};
}

bool Value::truthy() const {
  if (auto i = std::get_if<std::int64_t>(&v_)) return *i != 0;
  if (auto d = std::get_if<double>(&v_)) return *d != 0.0;
  if (auto s = std::get_if<std::string>(&v_)) {
    const std::string t = lower(trim(*s));
    return !(t.empty() || t == "0" || t == "false");
  }
  return false;
}

std::optional<Value> Value::parse(ValueType type, std::string_view text) {
  switch (type) {
    case ValueType::Integer:
      if (auto i = to_int(text)) return Value(*i);
      return std::nullopt;
    case ValueType::Double:
      if (auto d = to_double(text)) return Value(*d);
      return std::nullopt;
    case ValueType::String: return Value(std::string(text));
    case ValueType::Unknown: break;
  }
  if (trim(text).empty()) return Value();
  return Value(std::string(text));
}

std::optional<std::vector<double>> parse_number_list(std::string_view text) {
  std::vector<double> out;
  std::string token;
  auto flush = [&]() -> bool {
    if (token.empty()) return true;
    auto d = to_double(token);
    token.clear();
    if (!d) return false;
    out.push_back(*d);
    return true;
  };
  for (char c : text) {
    if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
      if (!flush()) return std::nullopt;
    } else {
      token.push_back(c);
    }
  }
  if (!flush()) return std::nullopt;
  return out;
}

}  // namespace actionpool::proto
