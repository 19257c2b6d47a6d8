#pragma once
// Expected failures of the world-model library as values: what went wrong, in words a user can
// act on. Exceptions are kept for broken invariants (reading the value of a failed Result).
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

#include "actionpool/proto/error.hpp"

namespace actionpool::worldmodel {

enum class ErrorCode {
  NotFound,         // unknown object id, no such picture
  InvalidArgument,  // NaN pose, negative variance, unknown shape or parent, not an image
  Conflict,         // would make a cycle, object still has children, reserved object
  Database,         // connection lost, server refused
};

std::string_view to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::Database;
  std::string message;
};

proto::Error to_proto(const Error& error, std::string source = "world model");

// nullopt = done.
using Status = std::optional<Error>;

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit by design
  Result(Error error) : v_(std::in_place_index<1>, std::move(error)) {}  // NOLINT
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { check(); return std::get<0>(v_); }
  const T& value() const& { check(); return std::get<0>(v_); }
  // By value from a temporary, so `for (auto& o : model.near(...).value())` does not dangle.
  T value() && { check(); return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const {
    if (ok()) throw std::logic_error("world model: error() of a successful Result");
    return std::get<1>(v_);
  }

 private:
  void check() const {
    if (!ok()) throw std::logic_error("world model: value of a failed Result: " + std::get<1>(v_).message);
  }
  std::variant<T, Error> v_;
};

}  // namespace actionpool::worldmodel
