#include <cmath>
#include <sstream>

#include "actionpool/proto/wire/codec.hpp"
#include "actionpool/proto/wire/listener.hpp"

namespace actionpool::proto::wire {

namespace {

void escape_into(std::string& path, std::string_view key) {
  path.push_back('/');
  for (char c : key) {
    if (c == '~') path += "~0";
    else if (c == '/') path += "~1";
    else path.push_back(c);
  }
}

std::string number_text(double v) {
  if (std::floor(v) == v && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

bool Reader::fail(std::string_view what) {
  if (!error_) {
    std::string message = path_.empty() ? std::string("/") : path_;
    message += ": ";
    message += what;
    error_ = make_error(ErrorCode::InvalidArgument, std::move(message), "wire");
  }
  return false;
}

bool Reader::fail_at(std::string_view suffix, std::string_view what) {
  const std::size_t keep = path_.size();
  path_ += suffix;
  fail(what);
  path_.resize(keep);
  return false;
}

Reader::Scope Reader::enter(std::string_view key) {
  const std::size_t keep = path_.size();
  escape_into(path_, key);
  return Scope(*this, keep);
}

Reader::Scope Reader::enter(std::size_t index) {
  const std::size_t keep = path_.size();
  path_ += '/';
  path_ += std::to_string(index);
  return Scope(*this, keep);
}

std::string_view json_kind(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned: return "an integer";
    case Json::value_t::number_float: return "a number";
    case Json::value_t::binary: return "binary data";
    case Json::value_t::discarded: return "nothing";
  }
  return "something else";
}

namespace detail {

bool check_number(Reader& r, double v, const Limits& l) {
  if (l.min) {
    if (l.exclusive_min ? !(v > *l.min) : !(v >= *l.min))
      return r.fail("must be " + std::string(l.exclusive_min ? "> " : ">= ") + number_text(*l.min) + ", got " + number_text(v));
  }
  if (l.max && !(v <= *l.max)) return r.fail("must be <= " + number_text(*l.max) + ", got " + number_text(v));
  return true;
}

bool check_string(Reader& r, const std::string& v, const Limits& l) {
  if (v.size() < l.min_length)
    return r.fail(l.min_length == 1 ? std::string("must not be empty")
                                    : "must be at least " + std::to_string(l.min_length) + " characters");
  if (l.max_length && v.size() > l.max_length)
    return r.fail("longer than " + std::to_string(l.max_length) + " characters (" + std::to_string(v.size()) + ")");
  if (!l.names.empty()) {
    for (std::string_view n : l.names)
      if (n == v) return true;
    std::string names;
    for (std::string_view n : l.names) names += (names.empty() ? "" : ", ") + std::string(n);
    return r.fail("unknown value '" + v + "' (expected one of " + names + ")");
  }
  return true;
}

void number_schema(Json& s, const Limits& l) {
  if (l.min) {
    if (l.exclusive_min) s["exclusiveMinimum"] = *l.min;
    else s["minimum"] = *l.min;
  }
  if (l.max) s["maximum"] = *l.max;
}

void string_schema(Json& s, const Limits& l) {
  if (l.min_length) s["minLength"] = l.min_length;
  if (l.max_length) s["maxLength"] = l.max_length;
  if (!l.names.empty()) {
    Json names = Json::array();
    for (std::string_view n : l.names) names.push_back(std::string(n));
    s["enum"] = names;
  }
}

}  // namespace detail

bool Codec<Value>::decode(const Json& j, Value& out, Reader& r, const Limits&) {
  switch (j.type()) {
    case Json::value_t::null: out = Value{}; return true;
    case Json::value_t::string: out = Value(j.get<std::string>()); return true;
    case Json::value_t::number_integer: out = Value(j.get<std::int64_t>()); return true;
    case Json::value_t::number_unsigned: {
      const auto u = j.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(INT64_MAX)) return r.fail("integer out of range");
      out = Value(static_cast<std::int64_t>(u));
      return true;
    }
    case Json::value_t::number_float: {
      const double d = j.get<double>();
      if (!std::isfinite(d)) return r.fail("number out of range");
      out = Value(d);
      return true;
    }
    default: return r.fail(std::string("expected a number, a string or null, got ") + std::string(json_kind(j)));
  }
}

Json Codec<Value>::encode(const Value& v) {
  switch (v.type()) {
    case ValueType::Unknown: return nullptr;
    case ValueType::Integer: return *v.as_int();
    case ValueType::Double: return *v.as_double();
    case ValueType::String: return v.as_string();
  }
  return nullptr;
}

bool Codec<ErrorCode>::decode(const Json& j, ErrorCode& out, Reader& r, const Limits&) {
  if (!j.is_string()) return r.fail(std::string("expected a string, got ") + std::string(json_kind(j)));
  if (auto c = error_code_from_string(j.get_ref<const std::string&>())) {
    out = *c;
    return true;
  }
  return r.fail("unknown error code '" + j.get<std::string>() + "'");
}

Json Codec<ErrorCode>::schema(const Limits&) {
  Json names = Json::array();
  for (int i = 0; i <= static_cast<int>(ErrorCode::RateLimited); ++i) names.push_back(std::string(to_string(static_cast<ErrorCode>(i))));
  return {{"type", "string"}, {"enum", names}};
}

// ---- conversions the message headers declare ------------------------------------------------

namespace listener {

ElSpec ElSpec::from(const ElDef& d) {
  ElSpec s;
  std::string kind = d.exe_filename;
  if (auto slash = kind.find_last_of('/'); slash != std::string::npos) kind = kind.substr(slash + 1);
  if (auto dot = kind.find('.'); dot != std::string::npos) kind = kind.substr(0, dot);
  s.kind = kind;
  s.threshold = d.threshold;
  s.object = d.object_id;
  s.type = d.type;
  s.rate_hz = d.rate_hz;
  s.description = d.description;
  for (const Response& r : d.responses) s.responses.push_back(pool::ResponseCommand::from(r));
  return s;
}

ElDef ElSpec::to_def() const {
  ElDef d;
  d.exe_filename = kind;
  d.threshold = threshold;
  d.object_id = object;
  d.type = type;
  d.rate_hz = rate_hz;
  d.description = description;
  for (const auto& r : responses) d.responses.push_back(r.to_response());
  return d;
}

}  // namespace listener

}  // namespace actionpool::proto::wire
