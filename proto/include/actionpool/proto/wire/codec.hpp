#pragma once
// Strict JSON <-> C++ for wire messages (SPEC §4). A message type lists its fields once, in
// `static constexpr auto fields()`, and that list drives decoding, encoding and the JSON Schema
// (proto/schema/*.json is generated from it), so both ends and the schema cannot drift apart.
// Decoding never throws: a missing, unknown, mistyped or out-of-range field is a `bad_request`
// whose message starts with the field's JSON pointer ("/body/priority: expected a number, got a
// string"). std::optional members may be absent (never null); other members are required unless
// declared with `defaulted()`. A type may add cross-field rules in `std::optional<FieldError>
// validate() const` and describe them to the schema in `static Json schema_rules()`.
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "actionpool/proto/error.hpp"
#include "actionpool/proto/result.hpp"
#include "actionpool/proto/value.hpp"

namespace actionpool::proto::wire {

using Json = nlohmann::json;

// Constraints of one field. Numbers: [min, max] (min exclusive with exclusive_min); strings:
// length bounds and, when `names` is not empty, one of those names.
struct Limits {
  std::optional<double> min, max;
  bool exclusive_min = false;
  std::size_t min_length = 0;
  std::size_t max_length = 0;  // 0: no bound beyond the message size
  std::span<const std::string_view> names;
};

constexpr Limits at_least(double lo) {
  Limits l;
  l.min = lo;
  return l;
}
constexpr Limits above(double lo) {
  Limits l = at_least(lo);
  l.exclusive_min = true;
  return l;
}
constexpr Limits between(double lo, double hi) {
  Limits l = at_least(lo);
  l.max = hi;
  return l;
}
constexpr Limits above_at_most(double lo, double hi) {
  Limits l = between(lo, hi);
  l.exclusive_min = true;
  return l;
}
constexpr Limits length(std::size_t lo, std::size_t hi) {
  Limits l;
  l.min_length = lo;
  l.max_length = hi;
  return l;
}
constexpr Limits one_of(std::span<const std::string_view> names) {
  Limits l;
  l.names = names;
  return l;
}

template <class C, class M>
struct Field {
  std::string_view name;
  M C::*member;
  bool required;
  Limits limits;
};

template <class T> struct is_optional : std::false_type {};
template <class T> struct is_optional<std::optional<T>> : std::true_type {};

// A field that must be present (std::optional members: may be absent).
template <class C, class M>
constexpr Field<C, M> field(std::string_view name, M C::*member, Limits limits = {}) {
  return {name, member, !is_optional<M>::value, limits};
}
// A field that may be absent; the member then keeps its default. Encoding always writes it.
template <class C, class M>
constexpr Field<C, M> defaulted(std::string_view name, M C::*member, Limits limits = {}) {
  return {name, member, false, limits};
}

// A cross-field rule's failure: `pointer` is relative to the object ("" = the object itself).
struct FieldError {
  std::string pointer;
  std::string message;
};

// Names of an enum on the wire: specialise with `static constexpr std::array<std::pair<E,
// std::string_view>, N> values`.
template <class E> struct EnumNames;

template <class E>
concept WireEnum = std::is_enum_v<E> && requires { EnumNames<E>::values; };

template <class E>
  requires WireEnum<E>
std::string_view enum_name(E e) {
  for (const auto& [v, n] : EnumNames<E>::values)
    if (v == e) return n;
  return "unknown";
}
template <class E>
  requires WireEnum<E>
std::optional<E> enum_from_name(std::string_view name) {
  for (const auto& [v, n] : EnumNames<E>::values)
    if (n == name) return v;
  return std::nullopt;
}

template <class T>
concept Described = requires { T::fields(); };

// Where decoding is and the first thing that went wrong there.
class Reader {
 public:
  explicit Reader(std::string base = {}) : path_(std::move(base)) {}
  const std::string& path() const { return path_; }
  bool failed() const { return error_.has_value(); }
  const std::optional<Error>& error() const { return error_; }
  // Records `<pointer>: what` (the first failure wins) and returns false.
  bool fail(std::string_view what);
  bool fail_at(std::string_view suffix, std::string_view what);

  class Scope {
   public:
    Scope(Reader& r, std::size_t keep) : r_(r), keep_(keep) {}
    ~Scope() { r_.path_.resize(keep_); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Reader& r_;
    std::size_t keep_;
  };
  [[nodiscard]] Scope enter(std::string_view key);  // RFC 6901 escaping of ~ and /
  [[nodiscard]] Scope enter(std::size_t index);

 private:
  std::string path_;
  std::optional<Error> error_;
};

std::string_view json_kind(const Json& j);  // "a string", "an integer", "null", ...

// ---- the codec of each kind of member -------------------------------------------------------

template <class T, class = void>
struct Codec;

namespace detail {
bool check_number(Reader& r, double v, const Limits& l);
bool check_string(Reader& r, const std::string& v, const Limits& l);
void number_schema(Json& s, const Limits& l);
void string_schema(Json& s, const Limits& l);
}  // namespace detail

template <>
struct Codec<bool> {
  static bool decode(const Json& j, bool& out, Reader& r, const Limits&) {
    if (!j.is_boolean()) return r.fail(std::string("expected a boolean, got ") + std::string(json_kind(j)));
    out = j.get<bool>();
    return true;
  }
  static Json encode(bool v) { return v; }
  static Json schema(const Limits&) { return {{"type", "boolean"}}; }
};

template <class I>
  requires(std::is_integral_v<I> && !std::is_same_v<I, bool>)
struct Codec<I> {
  static bool decode(const Json& j, I& out, Reader& r, const Limits& l) {
    if (j.is_number_unsigned()) {
      const auto u = j.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(std::numeric_limits<I>::max())) return r.fail("integer out of range");
      out = static_cast<I>(u);
    } else if (j.is_number_integer()) {
      const auto s = j.get<std::int64_t>();
      if constexpr (std::is_unsigned_v<I>) {
        if (s < 0) return r.fail("expected a non-negative integer, got " + std::to_string(s));
      } else {
        if (s < static_cast<std::int64_t>(std::numeric_limits<I>::min()) ||
            s > static_cast<std::int64_t>(std::numeric_limits<I>::max()))
          return r.fail("integer out of range");
      }
      out = static_cast<I>(s);
    } else {
      return r.fail(std::string("expected an integer, got ") + std::string(json_kind(j)));
    }
    return detail::check_number(r, static_cast<double>(out), l);
  }
  static Json encode(I v) { return v; }
  static Json schema(const Limits& l) {
    Json s{{"type", "integer"}};
    if constexpr (std::is_unsigned_v<I>) s["minimum"] = 0;
    detail::number_schema(s, l);
    return s;
  }
};

template <>
struct Codec<double> {
  static bool decode(const Json& j, double& out, Reader& r, const Limits& l) {
    if (!j.is_number()) return r.fail(std::string("expected a number, got ") + std::string(json_kind(j)));
    out = j.get<double>();
    if (!std::isfinite(out)) return r.fail("number out of range");
    return detail::check_number(r, out, l);
  }
  static Json encode(double v) { return v; }
  static Json schema(const Limits& l) {
    Json s{{"type", "number"}};
    detail::number_schema(s, l);
    return s;
  }
};

template <>
struct Codec<std::string> {
  static bool decode(const Json& j, std::string& out, Reader& r, const Limits& l) {
    if (!j.is_string()) return r.fail(std::string("expected a string, got ") + std::string(json_kind(j)));
    out = j.get<std::string>();
    return detail::check_string(r, out, l);
  }
  static Json encode(const std::string& v) { return v; }
  static Json schema(const Limits& l) {
    Json s{{"type", "string"}};
    detail::string_schema(s, l);
    return s;
  }
};

// A typed value (proto::Value): an integer, a number, a string, or null for Unknown.
template <>
struct Codec<Value> {
  static bool decode(const Json& j, Value& out, Reader& r, const Limits& l);
  static Json encode(const Value& v);
  static Json schema(const Limits&) { return {{"type", Json::array({"number", "string", "null"})}}; }
};

// Free-form JSON (only where the shape is another schema's business).
template <>
struct Codec<Json> {
  static bool decode(const Json& j, Json& out, Reader&, const Limits&) {
    out = j;
    return true;
  }
  static Json encode(const Json& v) { return v; }
  static Json schema(const Limits&) { return Json::object(); }
};

template <WireEnum E>
struct Codec<E> {
  static bool decode(const Json& j, E& out, Reader& r, const Limits&) {
    if (!j.is_string()) return r.fail(std::string("expected a string, got ") + std::string(json_kind(j)));
    const auto& s = j.get_ref<const std::string&>();
    if (auto e = enum_from_name<E>(s)) {
      out = *e;
      return true;
    }
    std::string names;
    for (const auto& [v, n] : EnumNames<E>::values) names += (names.empty() ? "" : ", ") + std::string(n);
    return r.fail("unknown value '" + s + "' (expected one of " + names + ")");
  }
  static Json encode(E v) { return std::string(enum_name(v)); }
  static Json schema(const Limits&) {
    Json names = Json::array();
    for (const auto& [v, n] : EnumNames<E>::values) names.push_back(std::string(n));
    return {{"type", "string"}, {"enum", names}};
  }
};

template <class T>
struct Codec<std::vector<T>> {
  static bool decode(const Json& j, std::vector<T>& out, Reader& r, const Limits& l) {
    if (!j.is_array()) return r.fail(std::string("expected an array, got ") + std::string(json_kind(j)));
    out.clear();
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
      auto scope = r.enter(i);
      T item{};
      if (!Codec<T>::decode(j[i], item, r, l)) return false;
      out.push_back(std::move(item));
    }
    return true;
  }
  static Json encode(const std::vector<T>& v) {
    Json a = Json::array();
    for (const auto& x : v) a.push_back(Codec<T>::encode(x));
    return a;
  }
  static Json schema(const Limits& l) { return {{"type", "array"}, {"items", Codec<T>::schema(l)}}; }
};

template <class T, std::size_t N>
struct Codec<std::array<T, N>> {
  static bool decode(const Json& j, std::array<T, N>& out, Reader& r, const Limits& l) {
    if (!j.is_array()) return r.fail(std::string("expected an array, got ") + std::string(json_kind(j)));
    if (j.size() != N) return r.fail("expected " + std::to_string(N) + " items, got " + std::to_string(j.size()));
    for (std::size_t i = 0; i < N; ++i) {
      auto scope = r.enter(i);
      if (!Codec<T>::decode(j[i], out[i], r, l)) return false;
    }
    return true;
  }
  static Json encode(const std::array<T, N>& v) {
    Json a = Json::array();
    for (const auto& x : v) a.push_back(Codec<T>::encode(x));
    return a;
  }
  static Json schema(const Limits& l) {
    return {{"type", "array"}, {"items", Codec<T>::schema(l)}, {"minItems", N}, {"maxItems", N}};
  }
};

// Keys are free; the limits apply to the values.
template <class T, class Cmp>
struct Codec<std::map<std::string, T, Cmp>> {
  using Map = std::map<std::string, T, Cmp>;
  static bool decode(const Json& j, Map& out, Reader& r, const Limits& l) {
    if (!j.is_object()) return r.fail(std::string("expected an object, got ") + std::string(json_kind(j)));
    out.clear();
    for (auto it = j.begin(); it != j.end(); ++it) {
      auto scope = r.enter(it.key());
      if (it.key().empty()) return r.fail("empty key");
      T item{};
      if (!Codec<T>::decode(it.value(), item, r, l)) return false;
      out.emplace(it.key(), std::move(item));
    }
    return true;
  }
  static Json encode(const Map& v) {
    Json o = Json::object();
    for (const auto& [k, x] : v) o[k] = Codec<T>::encode(x);
    return o;
  }
  static Json schema(const Limits& l) {
    return {{"type", "object"}, {"propertyNames", {{"minLength", 1}}}, {"additionalProperties", Codec<T>::schema(l)}};
  }
};

template <class T> struct optional_inner { using type = T; };
template <class T> struct optional_inner<std::optional<T>> { using type = T; };

template <Described T>
struct Codec<T> {
  static bool decode(const Json& j, T& out, Reader& r, const Limits&) {
    if (!j.is_object()) return r.fail(std::string("expected an object, got ") + std::string(json_kind(j)));
    std::size_t matched = 0;
    bool ok = true;
    std::apply([&](const auto&... f) { ((ok = ok && decode_field(j, out, r, f, matched)), ...); }, T::fields());
    if (!ok) return false;
    if (matched != j.size()) {
      for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        std::apply([&](const auto&... f) { ((known = known || f.name == it.key()), ...); }, T::fields());
        if (!known) {
          auto scope = r.enter(it.key());
          return r.fail("unknown field");
        }
      }
    }
    if constexpr (requires { out.validate(); }) {
      if (std::optional<FieldError> e = out.validate()) return r.fail_at(e->pointer, e->message);
    }
    return true;
  }
  static Json encode(const T& v) {
    Json o = Json::object();
    std::apply([&](const auto&... f) { (encode_field(o, v, f), ...); }, T::fields());
    return o;
  }
  static Json schema(const Limits&) {
    Json props = Json::object();
    Json required = Json::array();
    std::apply(
        [&](const auto&... f) {
          (([&] {
             using M = std::remove_cvref_t<decltype(std::declval<T&>().*(f.member))>;
             props[std::string(f.name)] = Codec<typename optional_inner<M>::type>::schema(f.limits);
             if (f.required) required.push_back(std::string(f.name));
           }()),
           ...);
        },
        T::fields());
    Json s{{"type", "object"}, {"properties", props}, {"additionalProperties", false}};
    if (!required.empty()) s["required"] = required;
    if constexpr (requires { T::schema_rules(); }) s.merge_patch(T::schema_rules());
    return s;
  }

 private:
  template <class F>
  static bool decode_field(const Json& j, T& out, Reader& r, const F& f, std::size_t& matched) {
    auto it = j.find(f.name);
    auto& member = out.*(f.member);
    using M = std::remove_cvref_t<decltype(member)>;
    auto scope = r.enter(f.name);
    if (it == j.end()) {
      if (f.required) return r.fail("missing required field");
      return true;
    }
    ++matched;
    if constexpr (is_optional<M>::value) {
      typename M::value_type v{};
      if (!Codec<typename M::value_type>::decode(*it, v, r, f.limits)) return false;
      member = std::move(v);
      return true;
    } else {
      return Codec<M>::decode(*it, member, r, f.limits);
    }
  }
  template <class F>
  static void encode_field(Json& o, const T& v, const F& f) {
    const auto& member = v.*(f.member);
    using M = std::remove_cvref_t<decltype(member)>;
    if constexpr (is_optional<M>::value) {
      if (member) o[std::string(f.name)] = Codec<typename M::value_type>::encode(*member);
    } else {
      o[std::string(f.name)] = Codec<M>::encode(member);
    }
  }
};

// ---- entry points ---------------------------------------------------------------------------

// Decodes j as T; errors name their JSON pointer below `pointer` (e.g. "/body").
template <class T>
Result<T> decode(const Json& j, std::string pointer = {}) {
  Reader r(std::move(pointer));
  T out{};
  if (!Codec<T>::decode(j, out, r, Limits{})) return *r.error();
  return out;
}

template <class T>
Json encode(const T& v) {
  return Codec<T>::encode(v);
}

template <class T>
Json schema_of() {
  return Codec<T>::schema(Limits{});
}

// Wire names of the proto enums the messages use.
template <> struct EnumNames<Severity> {
  static constexpr std::array<std::pair<Severity, std::string_view>, 2> values{{
      {Severity::Recoverable, "recoverable"}, {Severity::Fatal, "fatal"}}};
};

// ErrorCode's names come from the one table in error.cpp; this codec delegates to it.
template <>
struct Codec<ErrorCode> {
  static bool decode(const Json& j, ErrorCode& out, Reader& r, const Limits&);
  static Json encode(ErrorCode v) { return std::string(to_string(v)); }
  static Json schema(const Limits&);
};

}  // namespace actionpool::proto::wire
