#pragma once
// Expected failures as values (STYLE 6, 14): Result<T> holds a T or a proto::Error, Status (=
// Result<void>) holds nothing or an Error. Both are [[nodiscard]] and ask `ok()`; there is no
// implicit bool, so "no value means success" cannot be misread. Reading the value of a failed
// Result (or the error of a successful one) is a broken invariant and throws std::logic_error.
#include <stdexcept>
#include <utility>
#include <variant>

#include "actionpool/proto/error.hpp"

namespace actionpool::proto {

namespace detail {
[[noreturn]] void bad_result_access(const Error* error);  // error == nullptr: error() of a success
}

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}     // NOLINT: implicit by design
  Result(Error error) : v_(std::in_place_index<1>, std::move(error)) {}  // NOLINT
  bool ok() const { return v_.index() == 0; }
  T& value() & { check(); return std::get<0>(v_); }
  const T& value() const& { check(); return std::get<0>(v_); }
  // By value from a temporary, so `for (auto& o : model.near(...).value())` does not dangle.
  T value() && { check(); return std::get<0>(std::move(v_)); }
  template <class U>
  T value_or(U&& fallback) const& { return ok() ? std::get<0>(v_) : static_cast<T>(std::forward<U>(fallback)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const {
    if (ok()) detail::bad_result_access(nullptr);
    return std::get<1>(v_);
  }

 private:
  void check() const {
    if (!ok()) detail::bad_result_access(&std::get<1>(v_));
  }
  std::variant<T, Error> v_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;                                          // success
  Result(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit by design
  bool ok() const { return ok_; }
  const Error& error() const {
    if (ok_) detail::bad_result_access(nullptr);
    return error_;
  }

 private:
  Error error_;
  bool ok_ = true;
};

using Status = Result<void>;

}  // namespace actionpool::proto
