// The wire contract (proto/wire): every message type round-trips, its schema file is current and
// accepts its example, the C++ decoder and the schema agree on every single-field mutation of
// every example, and the envelope refuses bad input with the right error code.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "actionpool/proto/wire/catalog.hpp"
#include "actionpool/proto/wire/common.hpp"
#include "actionpool/proto/wire/envelope.hpp"
#include "actionpool/proto/wire/listener.hpp"
#include "actionpool/proto/wire/pool.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"

namespace wire = actionpool::proto::wire;
using actionpool::proto::ErrorCode;
using wire::Json;

namespace {

const std::filesystem::path kSchemaDir = std::filesystem::path(ACTIONPOOL_SOURCE_DIR) / "proto" / "schema";

Json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  REQUIRE_MESSAGE(in.good(), "cannot read " << file.string());
  std::stringstream s;
  s << in.rdbuf();
  return Json::parse(s.str());
}

// A compiled schema; validate() says whether a document conforms.
class Schema {
 public:
  explicit Schema(const Json& doc) {
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    parser.populateSchema(adapter, schema_);
  }
  bool validate(const Json& j, std::string* why = nullptr) const {
    valijson::Validator validator(valijson::Validator::kStrongTypes);
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter target(j);
    const bool ok = validator.validate(schema_, target, &results);
    if (!ok && why) {
      valijson::ValidationResults::Error e;
      std::string text;
      while (results.popError(e)) {
        for (const auto& c : e.context) text += c;
        text += ": " + e.description + "\n";
      }
      *why = text;
    }
    return ok;
  }

 private:
  valijson::Schema schema_;
};

// Every value in j with its JSON pointer (RFC 6901), the root included.
void walk(const Json& j, const std::string& ptr, const std::function<void(const std::string&, const Json&)>& f) {
  f(ptr, j);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::string key;
      for (char c : it.key()) key += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
      walk(it.value(), ptr + "/" + key, f);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], ptr + "/" + std::to_string(i), f);
  }
}

std::string error_pointer(const std::string& message) { return message.substr(0, message.find(": ")); }

}  // namespace

TEST_CASE("the catalog names every type once, with a reply for every request") {
  std::set<std::string> names;
  int requests = 0, events = 0;
  for (const auto& t : wire::catalog()) {
    CHECK_MESSAGE(names.insert(t.name).second, "duplicate type " << t.name);
    if (t.kind == wire::Kind::Request) {
      ++requests;
      REQUIRE_MESSAGE(wire::find_type(t.reply) != nullptr, t.name << " has no reply type");
      CHECK(wire::find_type(t.reply)->kind == wire::Kind::Reply);
    }
    if (t.kind == wire::Kind::Event) ++events;
  }
  CHECK(requests >= 50);
  CHECK(events >= 40);
  // The services' snapshots, the Clone pattern's *.state, all exist.
  for (const char* s : {"pool.state", "listener.state", "wm.state", "hal.state", "perception.state"})
    CHECK_MESSAGE(wire::find_type(s) != nullptr, s);
  CHECK(wire::find_type("pool.frobnicate") == nullptr);
}

TEST_CASE("every example round-trips through its C++ type and validates against its schema file") {
  for (const auto& t : wire::catalog()) {
    CAPTURE(t.name);
    const Json example = Json::parse(t.example);
    const Schema schema(read_json(kSchemaDir / (t.schema + ".json")));
    std::string why;
    CHECK_MESSAGE(schema.validate(example, &why), why);
    auto once = t.roundtrip(example);
    REQUIRE_MESSAGE(once.ok(), once.error().message);
    auto twice = t.roundtrip(*once);
    REQUIRE(twice.ok());
    CHECK(*once == *twice);
    CHECK_MESSAGE(schema.validate(*once, &why), why);
    // Nothing in the example is dropped by the C++ type.
    walk(example, "", [&](const std::string& ptr, const Json& v) {
      if (!v.is_primitive()) return;
      const Json::json_pointer p(ptr);
      CHECK_MESSAGE(once->contains(p), t.name << ": " << ptr << " lost in the round trip");
      if (once->contains(p)) CHECK_MESSAGE(once->at(p) == v, t.name << ": " << ptr);
    });
  }
}

TEST_CASE("the schema files are current: generated from the message types, none missing or extra") {
  std::set<std::string> expected;
  for (const auto& t : wire::catalog()) {
    if (!expected.insert(t.schema).second) continue;
    const auto file = kSchemaDir / (t.schema + ".json");
    REQUIRE_MESSAGE(std::filesystem::exists(file), file.string() << " missing: cmake --build build --target wire_schemas");
    CHECK_MESSAGE(read_json(file) == wire::schema_document(t),
                  file.string() << " is stale: cmake --build build --target wire_schemas");
  }
  for (const auto& entry : std::filesystem::directory_iterator(kSchemaDir)) {
    if (!entry.is_regular_file()) continue;
    CHECK_MESSAGE(expected.count(entry.path().stem().string()) == 1, entry.path().string() << " belongs to no type");
  }
}

TEST_CASE("decoder and schema agree on every single-field mutation of every example") {
  const std::vector<Json> replacements{Json("x"), Json(1.5), Json(7), Json(-3), Json(true), Json(nullptr),
                                       Json::object(), Json::array()};
  int mutations = 0;
  for (const auto& t : wire::catalog()) {
    CAPTURE(t.name);
    const Json example = Json::parse(t.example);
    const Schema schema(read_json(kSchemaDir / (t.schema + ".json")));
    auto check = [&](const Json& doc, const std::string& at, const std::string& what) {
      ++mutations;
      const bool schema_ok = schema.validate(doc);
      auto decoded = t.roundtrip(doc);
      INFO(what << " at " << at << ": " << doc.dump());
      CHECK(decoded.ok() == schema_ok);
      if (!decoded.ok()) {
        CHECK(decoded.error().code == ErrorCode::InvalidArgument);
        // The error names the mutated field or an object above it (cross-field rules).
        const std::string ptr = error_pointer(decoded.error().message);
        CHECK_MESSAGE(ptr.rfind("/body", 0) == 0, decoded.error().message);
        const std::string rel = ptr.substr(5);
        CHECK_MESSAGE((at.rfind(rel, 0) == 0 || rel.rfind(at, 0) == 0), decoded.error().message);
      }
    };
    walk(example, "", [&](const std::string& ptr, const Json&) {
      const Json::json_pointer p(ptr);
      for (const Json& r : replacements) {
        Json doc = example;
        doc[p] = r;
        check(doc, ptr, "replace with " + r.dump());
      }
      if (!ptr.empty()) {  // remove it
        Json doc = example;
        const auto parent = p.parent_pointer();
        if (doc.at(parent).is_object()) {
          doc.at(parent).erase(p.back());
          check(doc, ptr, "remove");
        }
      }
      if (example.at(p).is_object()) {  // an unknown field
        Json doc = example;
        doc[p]["zz_unknown"] = 1;
        check(doc, ptr + "/zz_unknown", "add unknown field");
      }
    });
  }
  MESSAGE(mutations << " mutations checked");
  CHECK(mutations > 5000);
}

TEST_CASE("a wrong field type is a bad_request naming the field's JSON pointer") {
  auto r = wire::decode<wire::pool::AddTask>(Json::parse(R"({"name":"patrol","priority":"high"})"), "/body");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::InvalidArgument);
  CHECK(r.error().message == "/body/priority: expected a number, got a string");

  auto nested = wire::decode<wire::pool::AddTask>(Json::parse(R"({"name":"patrol","targets":[{"id":3},{"id":"4"}]})"), "/body");
  REQUIRE_FALSE(nested.ok());
  CHECK(nested.error().message == "/body/targets/1/id: expected an integer, got a string");

  auto range = wire::decode<wire::wm::Near>(Json::parse(R"({"point":{"x":0,"y":0},"radius":-1})"), "/body");
  REQUIRE_FALSE(range.ok());
  CHECK(range.error().message == "/body/radius: must be >= 0, got -1");

  auto names = wire::decode<wire::pool::SetPolicy>(Json::parse(R"({"policy":"random"})"), "/body");
  REQUIRE_FALSE(names.ok());
  CHECK(names.error().message == "/body/policy: unknown value 'random' (expected one of greedy, roulette, exploratory)");

  auto missing = wire::decode<wire::pool::SetPriority>(Json::parse(R"({"task":3})"), "/body");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == "/body/priority: missing required field");

  auto unknown = wire::decode<wire::pool::SetPriority>(Json::parse(R"({"task":3,"priority":1,"priorty":2})"), "/body");
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().message == "/body/priorty: unknown field");

  auto both = wire::decode<wire::pool::AddTask>(Json::parse(R"({"name":"a","xml":"<Task/>"})"), "/body");
  REQUIRE_FALSE(both.ok());
  CHECK(both.error().message == "/body: give exactly one of name or xml");

  // Pointer escaping of map keys (RFC 6901).
  auto esc = wire::decode<wire::pool::AddTask>(Json::parse(R"({"name":"a","params":{"a/b~c":{}}})"), "/body");
  REQUIRE_FALSE(esc.ok());
  CHECK(esc.error().message == "/body/params/a~1b~0c: expected a number, a string or null, got an object");
}

TEST_CASE("integers are checked against the C++ type's range") {
  auto big = wire::decode<wire::listener::ElKey>(Json::parse(R"({"pool":"base","task":3,"el":18446744073709551615})"), "/body");
  REQUIRE_FALSE(big.ok());
  CHECK(big.error().message == "/body/el: integer out of range");
  auto neg = wire::decode<wire::StreamPosition>(Json::parse(R"({"stream":"s","seq":-1,"incarnation":"i"})"));
  REQUIRE_FALSE(neg.ok());
  CHECK(neg.error().message == "/seq: expected a non-negative integer, got -1");
  auto frac = wire::decode<wire::TaskRef>(Json::parse(R"({"task":2.5})"));
  REQUIRE_FALSE(frac.ok());
  CHECK(frac.error().message == "/task: expected an integer, got a number");
}

TEST_CASE("proto::Value parameters keep their type across the wire") {
  wire::pool::AddTask t;
  t.name = "x";
  t.params = {{"i", actionpool::proto::Value(std::int64_t{3})}, {"d", actionpool::proto::Value(2.0)},
              {"s", actionpool::proto::Value("5")}, {"u", actionpool::proto::Value()}};
  const std::string text = wire::encode(t).dump();
  auto back = wire::decode<wire::pool::AddTask>(Json::parse(text));
  REQUIRE(back.ok());
  CHECK(*back == t);
  CHECK(back->params.at("d").type() == actionpool::proto::ValueType::Double);
  CHECK(back->params.at("i").type() == actionpool::proto::ValueType::Integer);
  CHECK(back->params.at("u").is_unknown());
}

TEST_CASE("EL definitions convert between the XML model and the wire") {
  actionpool::proto::ElDef d;
  d.exe_filename = "human_too_close.py";
  d.threshold = 1.5;
  d.object_id = 1;
  d.type = actionpool::proto::TriggerType::Below;
  d.rate_hz = 5;
  actionpool::proto::Response r;
  r.command = "addAction";
  r.filename = "TrackHuman.xml";
  r.pool = "ptu";
  r.el_id = 2;
  d.responses.push_back(r);
  const auto spec = wire::listener::ElSpec::from(d);
  CHECK(spec.kind == "human_too_close");
  const auto back = spec.to_def();
  CHECK(back.threshold == 1.5);
  CHECK(back.type == actionpool::proto::TriggerType::Below);
  REQUIRE(back.responses.size() == 1);
  CHECK(back.responses[0].el_id == 2);
  CHECK(back.responses[0].pool == "ptu");
}

// ---- the envelope ----------------------------------------------------------------------------

TEST_CASE("request envelope: parses a good request and refuses bad ones with the right code") {
  const std::string good = R"({"v":1,"id":"c-1","type":"pool.add_task","from":"cli","body":{"name":"patrol"}})";
  auto r = wire::parse_request(good, good.size());
  REQUIRE(r.ok());
  CHECK(r->id == "c-1");
  CHECK(r->type == "pool.add_task");
  CHECK(r->from == "cli");
  CHECK(r->body["name"] == "patrol");

  auto code = [](std::string_view text) {
    auto p = wire::parse_request(text, text.size());
    REQUIRE_FALSE(p.ok());
    return p.error();
  };
  CHECK(code(R"({"v":1,"id":"c-1","type":"pool.add_task",)").code == ErrorCode::InvalidArgument);
  CHECK(code(R"({"v":1,"id":"c-1","type":"pool.add_task",)").message.rfind("malformed JSON: ", 0) == 0);
  CHECK(code(R"([1,2])").message == "/: expected a message object, got an array");
  CHECK(code(R"({"v":2,"id":"c-1","type":"pool.add_task"})").code == ErrorCode::UnsupportedVersion);
  CHECK(code(R"({"v":"1","id":"c-1","type":"pool.add_task"})").code == ErrorCode::UnsupportedVersion);
  CHECK(code(R"({"id":"c-1","type":"pool.add_task"})").message == "/v: missing required field (the wire version)");
  CHECK(code(R"({"v":1,"id":5,"type":"pool.add_task"})").message == "/id: expected a string, got an integer");
  CHECK(code(R"({"v":1,"id":"","type":"pool.add_task"})").message == "/id: must not be empty");
  CHECK(code(R"({"v":1,"id":"c","type":"Pool Add"})").message.rfind("/type: 'Pool Add' is not a message type name", 0) == 0);
  CHECK(code(R"({"v":1,"id":"c","type":"t","body":[]})").message == "/body: expected an object, got an array");
  CHECK(code(R"({"v":1,"id":"c","type":"t","extra":1})").message == "/extra: unknown field");
  CHECK(code("\xff\xfe").code == ErrorCode::InvalidArgument);
}

TEST_CASE("envelope limits: too large and too deep are refused before parsing") {
  const std::string small = R"({"v":1,"id":"big-1","type":"pool.add_task","body":{}})";
  auto big = wire::parse_request(small, std::size_t{16} << 20);  // 16 MiB with its binary frames
  REQUIRE_FALSE(big.ok());
  CHECK(big.error().code == ErrorCode::TooLarge);
  CHECK(big.error().message == "message of 16777216 bytes exceeds the limit of 8388608 bytes");

  std::string deep = R"({"v":1,"id":"deep-1","type":"t","body":{"a":)";
  for (int i = 0; i < 100000; ++i) deep += "[";
  auto d = wire::parse_request(deep, deep.size());
  REQUIRE_FALSE(d.ok());
  CHECK(d.error().code == ErrorCode::InvalidArgument);
  CHECK(d.error().message.find("nested deeper than 64 levels") != std::string::npos);
  // Brackets inside strings are text, not nesting.
  std::string text = R"({"v":1,"id":"s-1","type":"t","body":{"a":")" + std::string(1000, '[') + R"("}})";
  CHECK(wire::parse_request(text, text.size()).ok());
}

TEST_CASE("peek_id finds the id of a broken or oversized request so the error reply reaches its caller") {
  CHECK(wire::peek_id(R"({"v":1,"id":"abc-7","type":)") == std::optional<std::string>("abc-7"));
  CHECK(wire::peek_id(R"({"v":2,"body":{"id":"inner"},"id":"outer"})") == std::optional<std::string>("outer"));
  CHECK_FALSE(wire::peek_id(R"({"v":1,"type":"x"})").has_value());
  CHECK_FALSE(wire::peek_id("not json").has_value());
  CHECK_FALSE(wire::peek_id(R"({"id":""})").has_value());
  std::string huge = R"({"v":1,"id":"huge-1","body":")" + std::string(std::size_t{16} << 20, 'x') + R"("})";
  CHECK(wire::peek_id(huge) == std::optional<std::string>("huge-1"));
}

TEST_CASE("replies and events round-trip through their envelopes, and validate against the envelope schemas") {
  const Schema request_schema(read_json(kSchemaDir / "envelope" / "request.json"));
  const Schema reply_schema(read_json(kSchemaDir / "envelope" / "reply.json"));
  const Schema event_schema(read_json(kSchemaDir / "envelope" / "event.json"));
  for (const char* dir : {"request", "reply", "event"}) {
    const Json doc = read_json(kSchemaDir / "envelope" / (std::string(dir) + ".json"));
    const Schema s(doc);
    for (const auto& ex : doc["examples"]) CHECK_MESSAGE(s.validate(ex), dir << ": " << ex.dump());
  }

  wire::Request req{"c-9", "pool.pause", "cli", Json::object()};
  CHECK(request_schema.validate(Json::parse(wire::encode(req))));

  wire::Reply ok{"c-1", std::nullopt, Json{{"task", 3}}};
  const std::string ok_text = wire::encode(ok);
  CHECK(reply_schema.validate(Json::parse(ok_text)));
  auto ok_back = wire::parse_reply(ok_text, ok_text.size());
  REQUIRE(ok_back.ok());
  CHECK(ok_back->ok());
  CHECK(ok_back->body["task"] == 3);

  wire::Reply err{"c-2", actionpool::proto::make_error(ErrorCode::NotFound, "no Task 9 in pool 'base'", "pool base"), {}};
  const std::string err_text = wire::encode(err);
  CHECK(reply_schema.validate(Json::parse(err_text)));
  auto err_back = wire::parse_reply(err_text, err_text.size());
  REQUIRE(err_back.ok());
  REQUIRE_FALSE(err_back->ok());
  CHECK(err_back->error->code == ErrorCode::NotFound);
  CHECK(err_back->error->message == "no Task 9 in pool 'base'");
  CHECK(err_back->error->source == "pool base");
  CHECK(Json::parse(err_text)["error"]["code"] == "not_found");

  auto contradictory = wire::parse_reply(R"({"v":1,"id":"x","ok":true,"error":{"code":"internal","message":"m"}})", 80);
  REQUIRE_FALSE(contradictory.ok());
  CHECK(contradictory.error().message == "/error: a successful reply carries no error");

  wire::Event ev{"wm.object.deleted", "worldmodel", "wm.object", 17, "inc-1", 3.25, Json{{"id", 12}, {"version", 4}}};
  const std::string ev_text = wire::encode(ev);
  CHECK(event_schema.validate(Json::parse(ev_text)));
  auto ev_back = wire::parse_event(ev_text, ev_text.size());
  REQUIRE(ev_back.ok());
  CHECK(ev_back->seq == 17);
  CHECK(ev_back->stream == "wm.object");
  CHECK(ev_back->incarnation == "inc-1");
  CHECK(ev_back->time == 3.25);
  CHECK(wire::topic("pool.base", "selected") == "pool.base.selected");
  CHECK(wire::topic(wire::wm::kStream, wire::wm::Updated::kEvent) == "wm.object.updated");
}

TEST_CASE("events parse the same whether in the encoder's layout (fast path) or any other, and bad ones fail either way") {
  wire::Event ev{"el.value", "listener", "el", 18446744073709551615ull, "inc-7", 1e-05, Json{{"value", 0.5}}};
  const std::string fast = wire::encode(ev);
  auto a = wire::parse_event(fast, fast.size());
  REQUIRE(a.ok());
  const std::string reordered = R"({"body":{"value":0.5},"time":1e-05,"incarnation":"inc-7","seq":18446744073709551615,
                                    "stream":"el","from":"listener","type":"el.value","v":1})";
  auto b = wire::parse_event(reordered, reordered.size());
  REQUIRE(b.ok());
  CHECK(a->seq == b->seq);
  CHECK(a->time == b->time);
  CHECK(a->body == b->body);
  CHECK(a->type == b->type);
  CHECK(a->incarnation == b->incarnation);
  // An escaped name leaves the fast path and is still read right.
  const std::string escaped = R"({"v":1,"type":"el.value","from":"list\u0065ner","stream":"el","seq":1,"incarnation":"i","time":0,"body":{}})";
  auto c = wire::parse_event(escaped, escaped.size());
  REQUIRE(c.ok());
  CHECK(c->from == "listener");
  auto bad = [](const std::string& t) {
    auto r = wire::parse_event(t, t.size());
    REQUIRE_FALSE(r.ok());
    return r.error().message;
  };
  const std::string head = R"({"v":1,"type":"el.value","from":"listener","stream":"el",)";
  CHECK(bad(head + R"("seq":-1,"incarnation":"i","time":0,"body":{}})") == "/seq: expected a non-negative integer, got -1");
  CHECK(bad(head + R"("seq":1,"incarnation":"i","time":0,"body":{},"extra":2})") == "/extra: unknown field");
  CHECK(bad(head + R"("seq":1,"incarnation":"i","time":0,"body":[]})") == "/body: expected an object, got an array");
  CHECK(bad(head + R"("seq":1,"incarnation":"i","time":0,"body":{}}x)").rfind("malformed JSON", 0) == 0);
  CHECK(bad(head + R"("seq":1,"incarnation":"","time":0,"body":{}})") == "/incarnation: must not be empty");
}

TEST_CASE("proto/WIRE.md lists every message type") {
  std::ifstream in(std::filesystem::path(ACTIONPOOL_SOURCE_DIR) / "proto" / "WIRE.md");
  REQUIRE(in.good());
  std::stringstream s;
  s << in.rdbuf();
  const std::string doc = s.str();
  for (const auto& t : wire::catalog()) {
    if (t.kind == wire::Kind::Reply) continue;
    CHECK_MESSAGE(doc.find("`" + t.name + "`") != std::string::npos, t.name << " is not in proto/WIRE.md");
  }
}

TEST_CASE("event names with characters JSON must escape survive the direct encoder") {
  wire::Event ev{"t", "odd \"node\"\\\n\x01", "s", 3, "i", 0.1 + 0.2, Json{{"k", "v"}}};
  const std::string text = wire::encode(ev);
  Json parsed;
  CHECK_NOTHROW(parsed = Json::parse(text));
  auto back = wire::parse_event(text, text.size());
  REQUIRE(back.ok());
  CHECK(back->from == ev.from);
  CHECK(back->time == ev.time);  // the shortest round-trip form of the double
}
