#pragma once
// Expected failures of engine commands as values (STYLE: no bare bool or -1).
#include <optional>
#include <variant>

#include "actionpool/proto/error.hpp"

namespace actionpool::engine {

template <class T>
using Result = std::variant<T, proto::Error>;  // the value, or why not
using Status = std::optional<proto::Error>;    // nullopt = done

template <class T>
bool ok(const Result<T>& r) { return std::holds_alternative<T>(r); }
template <class T>
const T& value(const Result<T>& r) { return std::get<T>(r); }
template <class T>
const proto::Error& error(const Result<T>& r) { return std::get<proto::Error>(r); }

}  // namespace actionpool::engine
