#pragma once
// The versioned envelope of every wire message (SPEC §4, proto/WIRE.md):
//   request  {"v":1,"id":"<client request id>","type":"pool.add_task","from":"cli","body":{…}}
//   reply    {"v":1,"id":…,"ok":true,"body":{…}}  |  {"v":1,"id":…,"ok":false,"error":{"code":…,"message":…}}
//   event    {"v":1,"type":"pool.selected","from":"pool.base","stream":"pool.base","seq":42,
//             "incarnation":"…","time":12.5,"body":{…}}      sent as [topic, json, binary frames…]
// Binary payloads (images, laser ranges, pictures) travel as extra frames after the JSON, never
// base64. Parsing never throws and never lets bad input through: malformed JSON → bad_request,
// another "v" → unsupported_version, too big → too_large, a bad field → bad_request naming its
// JSON pointer. The request id is the client's: it stays the same across retries.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "actionpool/proto/wire/codec.hpp"

namespace actionpool::proto::wire {

inline constexpr int kVersion = 1;
// A whole message (JSON and binary frames together) above this is refused with too_large. It
// holds a 1080p BGR frame or a pool snapshot of 10,000 Actions.
inline constexpr std::size_t kMaxMessageBytes = std::size_t{8} << 20;
inline constexpr std::size_t kMaxDepth = 64;       // JSON nesting; ours is under 10
inline constexpr std::size_t kMaxIdLength = 128;   // request ids, node names, types
inline constexpr std::size_t kMaxNameLength = 128;

struct Request {
  std::string id;    // the client's request id (unique per client run; kept on retries)
  std::string type;  // e.g. "pool.add_task"
  std::string from;  // the sending node, e.g. "cli", "listener", "pool.ptu"
  Json body = Json::object();
};

struct Reply {
  std::string id;
  std::optional<Error> error;  // set: ok = false
  Json body = Json::object();
  bool ok() const { return !error.has_value(); }
};

struct Event {
  std::string type;         // e.g. "pool.selected", "wm.object.updated", "heartbeat"
  std::string from;         // publishing node
  std::string stream;       // the sequence this event belongs to, e.g. "pool.base", "wm.object"
  std::uint64_t seq = 0;    // 1, 2, 3 … per stream and incarnation of the publisher
  std::string incarnation;  // changes when the publisher restarts (its sequences start over)
  double time = 0;          // robot time of publication
  Json body = Json::object();
};

// ---- parsing (the receiving side) -----------------------------------------------------------

// Parses JSON text with the nesting and size limits; bad_request / too_large otherwise.
Result<Json> parse_json(std::string_view text);
// The envelope's "id" if it can be read cheaply from the start of the text (even from a message
// that is otherwise malformed or too large), so an error reply still reaches its caller.
std::optional<std::string> peek_id(std::string_view text);

// `total_bytes`: the JSON and its binary frames; more than kMaxMessageBytes is too_large.
Result<Request> parse_request(std::string_view text, std::size_t total_bytes);
Result<Reply> parse_reply(std::string_view text, std::size_t total_bytes);
Result<Event> parse_event(std::string_view text, std::size_t total_bytes);

// ---- encoding (the sending side) ------------------------------------------------------------

std::string encode(const Request& request);
std::string encode(const Reply& reply);
std::string encode(const Event& event);
std::string encode_event(std::string_view type, std::string_view from, std::string_view stream, std::uint64_t seq,
                         std::string_view incarnation, double time, const Json& body);
Json error_json(const Error& error);  // {"code","message"[,"source","severity"]}

// The topic an event is published under: "<stream>.<event>", e.g. "pool.base" + "selected",
// "wm.object" + "updated"; the event name is the type's kEvent.
std::string topic(std::string_view stream, std::string_view event_name);

}  // namespace actionpool::proto::wire
