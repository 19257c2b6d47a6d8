#pragma once
// Every wire message type in one list (proto/WIRE.md is its prose): name, kind, its schema file
// under proto/schema/, an example body, and functions that produce its JSON Schema and round-trip
// a body through the C++ type. Nodes answer types outside this list with unknown_type; the schema
// files are generated from it (target actionpool_wire_schemas) and a test keeps them current.
#include <concepts>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "actionpool/proto/wire/codec.hpp"

namespace actionpool::proto::wire {

template <class T>
concept RequestMessage = Described<T> && requires {
  { T::kType } -> std::convertible_to<std::string_view>;
  typename T::Reply;
};

template <class T>
concept EventMessage = Described<T> && requires {
  { T::kType } -> std::convertible_to<std::string_view>;
  { T::kEvent } -> std::convertible_to<std::string_view>;
};

// Binary frames that follow the JSON of a message of type T (-1: any number).
template <class T>
constexpr int frames_of() {
  if constexpr (requires { T::kFrames; }) return T::kFrames;
  else return 0;
}

enum class Kind { Request, Reply, Event };
std::string_view to_string(Kind kind);

struct TypeInfo {
  std::string name;      // "pool.add_task", "pool.add_task.reply", "pool.selected"
  Kind kind = Kind::Request;
  std::string schema;    // file proto/schema/<schema>.json (pool events share one)
  std::string summary;
  std::string example;   // a body, as JSON text
  int frames = 0;        // binary frames after the JSON
  std::string reply;     // requests: the name of their reply
  std::function<Json()> body_schema;
  std::function<Result<Json>(const Json&)> roundtrip;  // decode as the C++ type, encode again
};

const std::vector<TypeInfo>& catalog();
const TypeInfo* find_type(std::string_view name);

// The generated file proto/schema/<info.schema>.json (pretty-printed, with the example).
Json schema_document(const TypeInfo& info);

}  // namespace actionpool::proto::wire
