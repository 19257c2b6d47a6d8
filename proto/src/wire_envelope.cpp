#include "actionpool/proto/wire/envelope.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "actionpool/proto/wire/common.hpp"

namespace actionpool::proto::wire {

namespace {

Error bad(std::string message) { return make_error(ErrorCode::InvalidArgument, std::move(message), "wire"); }

// Deep nesting is refused before the parser sees it (nlohmann's DOM would recurse on it).
// A linear scan that skips strings is enough: brackets inside strings do not count.
std::optional<Error> check_depth(std::string_view text) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '{' || c == '[') {
      if (++depth > kMaxDepth)
        return bad("malformed JSON: nested deeper than " + std::to_string(kMaxDepth) + " levels at byte " + std::to_string(i));
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

std::optional<Error> check_size(std::size_t total_bytes) {
  if (total_bytes <= kMaxMessageBytes) return std::nullopt;
  return make_error(ErrorCode::TooLarge,
                    "message of " + std::to_string(total_bytes) + " bytes exceeds the limit of " +
                        std::to_string(kMaxMessageBytes) + " bytes",
                    "wire");
}

// Reads top-level keys until "id" and stops: cheap even on a huge or broken message.
class IdPeek : public nlohmann::json_sax<Json> {
 public:
  std::optional<std::string> id;
  bool null() override { return scalar(); }
  bool boolean(bool) override { return scalar(); }
  bool number_integer(number_integer_t) override { return scalar(); }
  bool number_unsigned(number_unsigned_t) override { return scalar(); }
  bool number_float(number_float_t, const string_t&) override { return scalar(); }
  bool string(string_t& val) override {
    if (depth_ == 1 && key_is_id_) {
      id = val;
      return false;
    }
    return scalar();
  }
  bool binary(binary_t&) override { return scalar(); }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t& val) override {
    key_is_id_ = depth_ == 1 && val == "id";
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  bool scalar() {
    key_is_id_ = false;
    return true;
  }
  bool open() {
    key_is_id_ = false;
    return ++depth_ <= kMaxDepth;
  }
  bool close() {
    --depth_;
    return true;
  }
  std::size_t depth_ = 0;
  bool key_is_id_ = false;
};

inline constexpr Limits kTypeName = length(1, kMaxNameLength);
inline constexpr Limits kId = length(1, kMaxIdLength);
inline constexpr Limits kFrom = length(0, kMaxNameLength);

struct RequestEnvelope {
  std::int64_t v = 0;
  std::string id, type, from;
  Json body = Json::object();
  static constexpr auto fields() {
    return std::tuple{field("v", &RequestEnvelope::v), field("id", &RequestEnvelope::id, kId),
                      field("type", &RequestEnvelope::type, kTypeName), defaulted("from", &RequestEnvelope::from, kFrom),
                      defaulted("body", &RequestEnvelope::body)};
  }
};

struct ReplyEnvelope {
  std::int64_t v = 0;
  std::string id;
  bool ok = false;
  std::optional<Json> body;
  std::optional<ErrorInfo> error;
  static constexpr auto fields() {
    return std::tuple{field("v", &ReplyEnvelope::v), field("id", &ReplyEnvelope::id, kId), field("ok", &ReplyEnvelope::ok),
                      field("body", &ReplyEnvelope::body), field("error", &ReplyEnvelope::error)};
  }
  std::optional<FieldError> validate() const {
    if (ok && error) return FieldError{"/error", "a successful reply carries no error"};
    if (!ok && !error) return FieldError{"/error", "missing required field (ok is false)"};
    return std::nullopt;
  }
};

struct EventEnvelope {
  std::int64_t v = 0;
  std::string type, from, stream;
  std::uint64_t seq = 0;
  std::string incarnation;
  double time = 0;
  Json body = Json::object();
  static constexpr auto fields() {
    return std::tuple{field("v", &EventEnvelope::v), field("type", &EventEnvelope::type, kTypeName),
                      field("from", &EventEnvelope::from, kTypeName), field("stream", &EventEnvelope::stream, kTypeName),
                      field("seq", &EventEnvelope::seq), field("incarnation", &EventEnvelope::incarnation, kId),
                      field("time", &EventEnvelope::time), defaulted("body", &EventEnvelope::body)};
  }
};

// Version first: a message of another version may look different in every other respect.
template <class Envelope>
Result<Envelope> read_envelope(std::string_view text, std::size_t total_bytes) {
  if (auto e = check_size(std::max(total_bytes, text.size()))) return *e;
  auto j = parse_json(text);
  if (!j.ok()) return j.error();
  if (!j->is_object()) return bad(std::string("/: expected a message object, got ") + std::string(json_kind(*j)));
  auto v = j->find("v");
  if (v == j->end()) return bad("/v: missing required field (the wire version)");
  if (!v->is_number_integer() || v->get<std::int64_t>() != kVersion) {
    return make_error(ErrorCode::UnsupportedVersion,
                      "/v: unsupported wire version " + v->dump() + " (this node speaks version " + std::to_string(kVersion) + ")",
                      "wire");
  }
  // The body is moved, not copied, into the envelope: it may be megabytes.
  std::optional<Json> body;
  if (auto b = j->find("body"); b != j->end()) {
    body = std::move(*b);
    *b = Json::object();
  }
  auto env = decode<Envelope>(*j);
  if (env.ok() && body) env.value().body = std::move(*body);
  return env;
}

bool is_type_name(const std::string& t) {
  return std::all_of(t.begin(), t.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
  });
}

// The event bus' hot path: the envelope exactly as encode_event writes it is read without a
// JSON parser (only the body is parsed). Anything else — other key order, escapes, odd bytes —
// returns nullopt and takes the general path, which also gives the precise error.
std::optional<Event> parse_event_fast(std::string_view t) {
  auto take = [&t](std::string_view lit) {
    if (t.substr(0, lit.size()) != lit) return false;
    t.remove_prefix(lit.size());
    return true;
  };
  auto name = [&t](std::string& out, std::size_t min_length) {
    const std::size_t end = t.find('"');
    if (end == std::string_view::npos || end < min_length || end > kMaxNameLength) return false;
    for (std::size_t i = 0; i < end; ++i)
      if (t[i] < 0x20 || t[i] > 0x7e || t[i] == '\\') return false;
    out.assign(t.substr(0, end));
    t.remove_prefix(end + 1);
    return true;
  };
  Event e;
  if (!take(R"({"v":1,"type":")") || !name(e.type, 1) || !take(R"(,"from":")") || !name(e.from, 1) ||
      !take(R"(,"stream":")") || !name(e.stream, 1) || !take(R"(,"seq":)"))
    return std::nullopt;
  auto [after_seq, seq_err] = std::from_chars(t.data(), t.data() + t.size(), e.seq);
  if (seq_err != std::errc()) return std::nullopt;
  t.remove_prefix(static_cast<std::size_t>(after_seq - t.data()));
  if (!take(R"(,"incarnation":")") || !name(e.incarnation, 1) || !take(R"(,"time":)")) return std::nullopt;
  auto [after_time, time_err] = std::from_chars(t.data(), t.data() + t.size(), e.time);
  if (time_err != std::errc() || !std::isfinite(e.time)) return std::nullopt;
  t.remove_prefix(static_cast<std::size_t>(after_time - t.data()));
  if (!take(R"(,"body":)") || t.empty() || t.back() != '}') return std::nullopt;
  auto body = parse_json(t.substr(0, t.size() - 1));
  if (!body.ok() || !body->is_object()) return std::nullopt;
  e.body = std::move(body.value());
  return e;
}

}  // namespace

Result<Json> parse_json(std::string_view text) {
  if (auto e = check_depth(text)) return *e;
  Json j = Json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    // Re-run with exceptions only to get the parser's precise message (position and token).
    try {
      Json again = Json::parse(text.begin(), text.end());
      (void)again;
    } catch (const Json::exception& e) {
      std::string what = e.what();
      if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
      return bad("malformed JSON: " + what);
    }
    return bad("malformed JSON");
  }
  return j;
}

std::optional<std::string> peek_id(std::string_view text) {
  IdPeek peek;
  Json::sax_parse(text.begin(), text.end(), &peek, nlohmann::detail::input_format_t::json, /*strict=*/false);
  if (peek.id && !peek.id->empty() && peek.id->size() <= kMaxIdLength) return peek.id;
  return std::nullopt;
}

Result<Request> parse_request(std::string_view text, std::size_t total_bytes) {
  auto env = read_envelope<RequestEnvelope>(text, total_bytes);
  if (!env.ok()) return env.error();
  if (!is_type_name(env->type)) return bad("/type: '" + env->type + "' is not a message type name ([a-z0-9_.-])");
  if (!env->body.is_object()) return bad(std::string("/body: expected an object, got ") + std::string(json_kind(env->body)));
  return Request{std::move(env->id), std::move(env->type), std::move(env->from), std::move(env->body)};
}

Result<Reply> parse_reply(std::string_view text, std::size_t total_bytes) {
  auto env = read_envelope<ReplyEnvelope>(text, total_bytes);
  if (!env.ok()) return env.error();
  Reply r;
  r.id = std::move(env->id);
  if (env->error) r.error = env->error->to_error();
  if (env->body) r.body = std::move(*env->body);
  return r;
}

Result<Event> parse_event(std::string_view text, std::size_t total_bytes) {
  if (total_bytes <= kMaxMessageBytes) {
    if (auto fast = parse_event_fast(text)) return std::move(*fast);
  }
  auto env = read_envelope<EventEnvelope>(text, total_bytes);
  if (!env.ok()) return env.error();
  if (!env->body.is_object()) return bad(std::string("/body: expected an object, got ") + std::string(json_kind(env->body)));
  return Event{std::move(env->type), std::move(env->from), std::move(env->stream), env->seq,
               std::move(env->incarnation), env->time, std::move(env->body)};
}

Json error_json(const Error& error) { return encode(ErrorInfo::from(error)); }

std::string encode(const Request& request) {
  Json j{{"v", kVersion}, {"id", request.id}, {"type", request.type}, {"from", request.from}, {"body", request.body}};
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string encode(const Reply& reply) {
  Json j{{"v", kVersion}, {"id", reply.id}, {"ok", reply.ok()}};
  if (reply.error) j["error"] = error_json(*reply.error);
  else j["body"] = reply.body;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string encode(const Event& event) {
  return encode_event(event.type, event.from, event.stream, event.seq, event.incarnation, event.time, event.body);
}

namespace {

// A JSON string literal of s (names: almost never anything to escape).
void append_string(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;  // UTF-8 passes through; the receiving parser checks it
    }
  }
  out += '"';
}

}  // namespace

// Written directly, not through a JSON object of the envelope: this is the event bus' hot path.
std::string encode_event(std::string_view type, std::string_view from, std::string_view stream, std::uint64_t seq,
                         std::string_view incarnation, double time, const Json& body) {
  std::string out;
  out.reserve(192);
  out += R"({"v":1,"type":)";
  append_string(out, type);
  out += R"(,"from":)";
  append_string(out, from);
  out += R"(,"stream":)";
  append_string(out, stream);
  out += R"(,"seq":)";
  char num[32];
  auto end = std::to_chars(num, num + sizeof num, seq).ptr;
  out.append(num, end);
  out += R"(,"incarnation":)";
  append_string(out, incarnation);
  out += R"(,"time":)";
  end = std::to_chars(num, num + sizeof num, std::isfinite(time) ? time : 0.0).ptr;  // shortest round trip
  out.append(num, end);
  out += R"(,"body":)";
  out += body.dump(-1, ' ', false, Json::error_handler_t::replace);
  out += '}';
  return out;
}

std::string topic(std::string_view stream, std::string_view event_name) {
  std::string t(stream);
  t += '.';
  t += event_name;
  return t;
}

}  // namespace actionpool::proto::wire
