// actionpool world list|near|get|set: the world model's objects over the wire (wm.*).
#include <string>

#include "actionpool/cli/client.hpp"
#include "actionpool/proto/wire/worldmodel.hpp"

namespace {

using namespace actionpool;
namespace ww = proto::wire::wm;
using cli::Session;

const std::string kWorldUsage = std::string(
    "usage: actionpool world list [--class C] [--name N] [--parent ID]\n"
    "       actionpool world near X Y RADIUS [--class C]\n"
    "       actionpool world get ID\n"
    "       actionpool world set ID FIELD=VALUE...\n"
    "\n"
    "Lists the world model's objects (filters combine), those within RADIUS metres of the world\n"
    "point X Y (nearest first), one object in full, or changes fields of one (an operator edit,\n"
    "refused if someone changed it meanwhile). FIELD is a field of the object's JSON, dotted for\n"
    "nested ones: name, class, place.x, place.y, place.g, size, colour, existence, ...\n"
    "\n") + std::string(cli::kClientOptionsUsage);

void object_rows(cli::Table& t, const std::vector<ww::ObjectRecord>& objects) {
  for (const auto& o : objects) {
    std::string where = "-";
    if (o.world) where = cli::num(o.world->pose.x) + ", " + cli::num(o.world->pose.y) + ", " + cli::num(o.world->pose.z);
    t.row({std::to_string(o.id), o.name, o.cls, std::to_string(o.node),
           cli::num(o.place.x) + ", " + cli::num(o.place.y) + ", " + cli::num(o.place.z), where, cli::num(o.size),
           cli::num(o.existence), std::to_string(o.version)});
  }
}
const std::vector<std::string> kHeaders{"ID", "NAME", "CLASS", "PARENT", "PLACE", "WORLD", "SIZE", "EXISTS", "VERSION"};

int print_objects(Session& s, const ww::Objects& objects) {
  if (s.options().json) {
    s.print_json(proto::wire::encode(objects));
    return cli::kExitOk;
  }
  if (objects.objects.empty()) {
    s.out() << "no objects\n";
    return cli::kExitOk;
  }
  cli::Table t(kHeaders);
  object_rows(t, objects.objects);
  t.print(s.out());
  return cli::kExitOk;
}

// FIELD=VALUE into the object's JSON: numbers, true/false stay typed, everything else a string.
std::string set_field(proto::wire::Json& j, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) return "'" + assignment + "' is not FIELD=VALUE";
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  proto::wire::Json* at = &j;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!at->is_object() || !at->contains(part)) return "the object has no field '" + path + "'";
    at = &(*at)[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (auto n = cli::parse_number(text); n && at->is_number()) *at = *n;
  else if (at->is_boolean() && (text == "true" || text == "false")) *at = text == "true";
  else if (at->is_string()) *at = text;
  else return "field '" + path + "' needs a " + std::string(at->type_name()) + ", got '" + text + "'";
  return "";
}

int world(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  cli::ClientOptions co;
  auto rest = cli::take_client_options(args, co);
  if (!rest.ok()) return cli::usage_error(err, "world", rest.error().message, kWorldUsage);
  const auto& a = rest.value();
  if (a.empty() || a[0] == "--help" || a[0] == "-h" || a[0] == "help") {
    (a.empty() ? err : out) << kWorldUsage;
    return a.empty() ? cli::kExitUsage : cli::kExitOk;
  }
  Session s(co, out, err);
  const std::string& verb = a[0];
  std::vector<std::string> pos;
  std::optional<std::string> cls, name;
  std::optional<proto::Id> parent;
  for (std::size_t i = 1; i < a.size(); ++i) {
    if ((a[i] == "--class" || a[i] == "--name" || a[i] == "--parent") && i + 1 < a.size()) {
      const std::string& v = a[++i];
      if (a[i - 1] == "--class") cls = v;
      else if (a[i - 1] == "--name") name = v;
      else if (auto id = cli::parse_id(v)) parent = *id;
      else return cli::usage_error(err, "world", "--parent needs an object id", kWorldUsage);
    } else if (a[i].rfind("--", 0) == 0 && !cli::parse_number(a[i])) {
      return cli::usage_error(err, "world", "unknown option '" + a[i] + "'", kWorldUsage);
    } else {
      pos.push_back(a[i]);
    }
  }
  if (verb == "list") {
    if (!pos.empty()) return cli::usage_error(err, "world", "list takes only --class, --name, --parent", kWorldUsage);
    auto r = s.call("worldmodel", ww::List{cls, name, parent});
    if (!r.ok()) return s.fail(r.error());
    return print_objects(s, r.value());
  }
  if (verb == "near") {
    if (pos.size() != 3) return cli::usage_error(err, "world", "near needs X Y RADIUS", kWorldUsage);
    auto x = cli::parse_number(pos[0]), y = cli::parse_number(pos[1]), radius = cli::parse_number(pos[2]);
    if (!x || !y || !radius || *radius < 0) return cli::usage_error(err, "world", "near needs numbers X Y RADIUS (RADIUS >= 0)", kWorldUsage);
    auto r = s.call("worldmodel", ww::Near{{*x, *y, 0}, *radius, cls});
    if (!r.ok()) return s.fail(r.error());
    return print_objects(s, r.value());
  }
  if (verb == "get" || verb == "set") {
    if (pos.empty() || (verb == "get" && pos.size() != 1) || (verb == "set" && pos.size() < 2))
      return cli::usage_error(err, "world", verb == "get" ? "get needs one object ID" : "set needs ID and FIELD=VALUE...", kWorldUsage);
    auto id = cli::parse_id(pos[0]);
    if (!id) return cli::usage_error(err, "world", "'" + pos[0] + "' is not an object id", kWorldUsage);
    auto r = s.call("worldmodel", ww::Get{*id});
    if (!r.ok()) return s.fail(r.error());
    if (verb == "get") {
      s.print_json(proto::wire::encode(r.value()));  // one object: its JSON is the readable form too
      return cli::kExitOk;
    }
    auto j = proto::wire::encode(r.value());
    for (std::size_t i = 1; i < pos.size(); ++i)
      if (auto e = set_field(j, pos[i]); !e.empty()) return cli::usage_error(err, "world", e, kWorldUsage);
    auto edited = proto::wire::decode<ww::ObjectRecord>(j);
    if (!edited.ok()) return cli::usage_error(err, "world", edited.error().message, kWorldUsage);
    auto u = s.call("worldmodel", ww::Update{edited.value(), r.value().version});
    if (!u.ok()) return s.fail(u.error());
    if (co.json) s.print_json(proto::wire::encode(u.value()));
    else out << "updated object " << u.value().id << " (" << u.value().name << "), version " << u.value().version << "\n";
    return cli::kExitOk;
  }
  return cli::usage_error(err, "world", "unknown action '" + verb + "'", kWorldUsage);
}

const cli::Registrar world_registrar{{"world", "the running robot's world model: list, near, get, set", kWorldUsage, &world}};

}  // namespace
