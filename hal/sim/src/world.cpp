// World file loader and saver (format: hal/sim/WORLD.md).
#include "actionpool/sim/world.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace actionpool::sim {

std::vector<rtl::Segment> World::obstacle_segments() const {
  std::vector<rtl::Segment> out;
  for (const auto& w : walls) out.push_back({w.a, w.b});
  for (const auto& s : wall_segments) out.push_back({s.a, s.b});
  for (const auto& o : objects) {
    if (!o.obstacle) continue;
    const auto c = footprint(o);
    for (std::size_t i = 0; i < c.size(); ++i) out.push_back({c[i], c[(i + 1) % c.size()]});
  }
  return out;
}

rtl::LineMap World::line_map(double grid_radius) const {
  std::vector<rtl::Segment> segs;
  for (const auto& w : walls) segs.push_back({w.a, w.b});
  for (const auto& s : wall_segments) segs.push_back({s.a, s.b});
  return rtl::LineMap(std::move(segs), grid_radius);
}

const Place* World::place(std::string_view n) const {
  for (const auto& p : places)
    if (p.name == n) return &p;
  return nullptr;
}
const WallSegment* World::wall_segment(long id) const {
  for (const auto& s : wall_segments)
    if (s.id == id) return &s;
  return nullptr;
}
const WorldObject* World::object(long id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

std::vector<Vec2> footprint(const WorldObject& o) {
  const double c = std::cos(o.yaw), s = std::sin(o.yaw), hw = o.width / 2, hd = o.depth / 2;
  // width along the object's y axis (its face), depth along x (the direction it faces)
  std::vector<Vec2> out;
  for (auto [dx, dy] : {std::pair{-hd, -hw}, {hd, -hw}, {hd, hw}, {-hd, hw}})
    out.push_back({o.x + c * dx - s * dy, o.y + s * dx + c * dy});
  return out;
}

namespace {

constexpr long long kMinInteger = std::numeric_limits<long long>::min();
constexpr long long kMaxInteger = std::numeric_limits<long long>::max();
constexpr long long kMaxRoadmapId = std::numeric_limits<int>::max();
constexpr long long kMaxWorldId = 2147483647;  // 2^31 - 1, the world model's bound on explicit ids (db/README.md)

std::string_view trimmed(std::string_view v) {
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
  return v;
}

// The whole text is one finite number ("nan", "inf", "1abc" are not).
std::optional<double> finite_number(std::string_view v) {
  double out = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (ec != std::errc() || p != v.data() + v.size() || !std::isfinite(out)) return std::nullopt;
  return out;
}

// A value for a message: quoted and shortened (a 10 MB attribute must not become the message).
std::string shown(std::string_view v) {
  constexpr std::size_t kMax = 60;
  std::string out = "'" + std::string(v.substr(0, kMax)) + "'";
  if (v.size() > kMax) out += "... (" + std::to_string(v.size()) + " characters)";
  return out;
}

class Reader {
 public:
  Reader(std::string_view text, std::string label, proto::Diagnostics& d) : text_(text), label_(std::move(label)), d_(d) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text_.size(); ++i)
      if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
  int line(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), static_cast<std::size_t>(offset));
    return static_cast<int>(it - line_starts_.begin());
  }
  int line(pugi::xml_node n) const { return line(n.offset_debug()); }
  void error(pugi::xml_node n, const std::string& m) { d_.error(label_, line(n), m); }
  void warn(pugi::xml_node n, const std::string& m) { d_.warn(label_, line(n), m); }

  // Attribute getters: missing required / unparsable values are errors naming the element.
  double num(pugi::xml_node n, const char* name, std::optional<double> def = std::nullopt) {
    auto a = n.attribute(name);
    if (!a) {
      if (!def) error(n, std::string("<") + n.name() + "> needs attribute '" + name + "'");
      return def.value_or(0.0);
    }
    const auto out = finite_number(trimmed(a.value()));
    if (!out) {
      error(n, std::string("<") + n.name() + "> attribute '" + name + "': " + shown(a.value()) + " is not a number");
      return def.value_or(0.0);
    }
    return *out;
  }
  // An integer in [lo, hi], checked before any conversion (1e300 or 4294967297 must not wrap).
  long long integer(pugi::xml_node n, const char* name, std::optional<long long> def = std::nullopt,
                    long long lo = kMinInteger, long long hi = kMaxInteger) {
    auto a = n.attribute(name);
    if (!a) {
      if (!def) error(n, std::string("<") + n.name() + "> needs attribute '" + name + "'");
      return def.value_or(0);
    }
    const std::string_view v = trimmed(a.value());
    long long out = 0;
    auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || p != v.data() + v.size()) {
      // "3.0" is an integer too; anything else that is not a whole number in range is refused.
      const auto d = finite_number(v);
      if (!d || *d != std::floor(*d) || std::fabs(*d) > 9007199254740992.0) {
        error(n, std::string("<") + n.name() + "> attribute '" + name + "' must be an integer from " +
                     std::to_string(lo) + " to " + std::to_string(hi) + ", got " + shown(a.value()));
        return def.value_or(0);
      }
      out = static_cast<long long>(*d);
    }
    if (out < lo || out > hi) {
      error(n, std::string("<") + n.name() + "> attribute '" + name + "' must be an integer from " +
                   std::to_string(lo) + " to " + std::to_string(hi) + ", got " + shown(a.value()));
      return def.value_or(0);
    }
    return out;
  }
  unsigned seed(pugi::xml_node n, const char* name, long long fallback) {
    if (!n.attribute(name)) return static_cast<unsigned>(static_cast<unsigned long long>(fallback));
    return static_cast<unsigned>(integer(n, name, 0, 0, std::numeric_limits<unsigned>::max()));
  }
  bool flag(pugi::xml_node n, const char* name, bool def) {
    auto a = n.attribute(name);
    if (!a) return def;
    std::string v = a.value();
    if (v == "1" || v == "true") return true;
    if (v == "0" || v == "false") return false;
    error(n, std::string("<") + n.name() + "> attribute '" + name + "' must be 0 or 1, got '" + v + "'");
    return def;
  }
  std::string str(pugi::xml_node n, const char* name, const char* def = "") {
    auto a = n.attribute(name);
    return a ? a.value() : def;
  }
  void known(pugi::xml_node n, std::initializer_list<const char*> names) {
    for (auto a : n.attributes()) {
      bool ok = false;
      for (const char* k : names) ok = ok || std::string_view(a.name()) == k;
      if (!ok) warn(n, std::string("unknown attribute '") + a.name() + "' on <" + n.name() + ">");
    }
  }

 private:
  std::string_view text_;
  std::string label_;
  proto::Diagnostics& d_;
  std::vector<std::size_t> line_starts_;
};

}  // namespace

proto::Loaded<World> parse_world(std::string_view xml, const std::string& label, const std::filesystem::path& folder) {
  proto::Loaded<World> out;
  Reader r(xml, label, out.diagnostics);
  pugi::xml_document doc;
  auto res = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!res) {
    out.diagnostics.error(label, r.line(res.offset), std::string("malformed XML: ") + res.description());
    return out;
  }
  auto root = doc.document_element();
  if (std::string_view(root.name()) != "World") {
    out.diagnostics.error(label, r.line(root), std::string("root element must be <World>, got <") + root.name() + ">");
    return out;
  }
  r.known(root, {"name", "version"});
  World w;
  w.name = r.str(root, "name", "world");
  w.folder = folder;
  std::map<long, pugi::xml_node> ids;
  auto claim_id = [&](long id, pugi::xml_node n) {
    if (id == 0 || id == 1) r.error(n, "id " + std::to_string(id) + " is reserved (0 = world, 1 = robot)");
    else if (id < 0) r.error(n, "id must be positive, got " + std::to_string(id));
    else if (auto it = ids.find(id); it != ids.end())
      r.error(n, "id " + std::to_string(id) + " is already used on line " + std::to_string(r.line(it->second)));
    else ids.emplace(id, n);
  };
  auto positive = [&](pugi::xml_node n, const char* what, double v) {
    if (!(v > 0)) r.error(n, std::string("<") + n.name() + "> " + what + " must be positive");
  };
  std::map<int, int> node_index;  // roadmap id -> index
  std::vector<std::pair<pugi::xml_node, std::pair<long, long>>> edges;
  long next_place_id = 0;
  std::vector<std::size_t> unnumbered_places;

  for (auto sec : root.children()) {
    if (sec.type() != pugi::node_element) continue;
    const std::string_view s = sec.name();
    if (s == "Walls") {
      r.known(sec, {"height"});
      const double h = r.num(sec, "height", 2.5);
      for (auto n : sec.children()) {
        if (n.type() != pugi::node_element) continue;
        if (std::string_view(n.name()) == "Wall") {
          r.known(n, {"x1", "y1", "x2", "y2", "height"});
          Wall wall{{r.num(n, "x1"), r.num(n, "y1")}, {r.num(n, "x2"), r.num(n, "y2")}, r.num(n, "height", h)};
          if (wall.a == wall.b) r.error(n, "<Wall> has zero length");
          w.walls.push_back(wall);
        } else if (std::string_view(n.name()) == "Polyline") {
          r.known(n, {"points", "closed", "height"});
          std::istringstream is(r.str(n, "points"));
          std::vector<Vec2> pts;
          std::string tok;
          bool bad = false;
          while (is >> tok) {
            const auto comma = tok.find(',');
            double x = 0, y = 0;
            const auto px = comma == std::string::npos ? std::nullopt : finite_number(std::string_view(tok).substr(0, comma));
            const auto py = comma == std::string::npos ? std::nullopt : finite_number(std::string_view(tok).substr(comma + 1));
            if (px) x = *px;
            if (py) y = *py;
            if (!px || !py) {
              r.error(n, "<Polyline> point " + shown(tok) + " is not 'x,y' with two finite numbers");
              bad = true;
              break;
            }
            pts.push_back({x, y});
          }
          if (!bad && pts.size() < 2) r.error(n, "<Polyline> needs at least two points");
          if (r.flag(n, "closed", false) && pts.size() > 2) pts.push_back(pts.front());
          const double ph = r.num(n, "height", h);
          for (std::size_t i = 0; !bad && i + 1 < pts.size(); ++i) w.walls.push_back({pts[i], pts[i + 1], ph});
        } else {
          r.warn(n, std::string("unknown element <") + n.name() + "> in <Walls>");
        }
      }
    } else if (s == "WallSegments") {
      for (auto n : sec.children("WallSegment")) {
        r.known(n, {"id", "name", "x1", "y1", "x2", "y2", "bottom", "top", "texture_seed", "texture"});
        WallSegment ws;
        ws.id = r.integer(n, "id", std::nullopt, kMinInteger, kMaxWorldId);
        claim_id(ws.id, n);
        ws.name = r.str(n, "name");
        ws.a = {r.num(n, "x1"), r.num(n, "y1")};
        ws.b = {r.num(n, "x2"), r.num(n, "y2")};
        ws.bottom = r.num(n, "bottom", 0.0);
        ws.top = r.num(n, "top", 2.5);
        ws.texture_seed = r.seed(n, "texture_seed", ws.id);
        ws.texture_file = r.str(n, "texture");
        if (ws.a == ws.b) r.error(n, "<WallSegment> has zero length");
        if (!(ws.top > ws.bottom)) r.error(n, "<WallSegment> top must be above bottom");
        if (ws.name.empty()) r.error(n, "<WallSegment> needs a name");
        w.wall_segments.push_back(ws);
      }
    } else if (s == "Objects") {
      for (auto n : sec.children("Object")) {
        r.known(n, {"id", "name", "class", "shape", "x", "y", "z", "yaw", "width", "depth", "height", "picture_seed",
                    "picture", "obstacle"});
        WorldObject o;
        o.id = r.integer(n, "id", std::nullopt, kMinInteger, kMaxWorldId);
        claim_id(o.id, n);
        o.name = r.str(n, "name");
        o.cls = r.str(n, "class", "object");
        o.shape = r.str(n, "shape", "box");
        static const std::set<std::string> shapes{"cube", "box", "ball", "cone", "plane", "cylinder"};
        if (!shapes.count(o.shape)) r.error(n, "<Object> shape '" + o.shape + "' is not one of cube, box, ball, cone, plane, cylinder");
        o.x = r.num(n, "x");
        o.y = r.num(n, "y");
        o.z = r.num(n, "z", 0.0);
        o.yaw = r.num(n, "yaw", 0.0);
        o.width = r.num(n, "width", 0.3);
        o.depth = r.num(n, "depth", o.width);
        o.height = r.num(n, "height", 0.3);
        positive(n, "width", o.width);
        positive(n, "depth", o.depth);
        positive(n, "height", o.height);
        o.picture_seed = r.seed(n, "picture_seed", o.id);
        o.picture_file = r.str(n, "picture");
        o.obstacle = r.flag(n, "obstacle", false);
        if (o.name.empty()) r.error(n, "<Object> needs a name");
        w.objects.push_back(o);
      }
    } else if (s == "Places") {
      for (auto n : sec.children("Place")) {
        r.known(n, {"id", "name", "x", "y", "theta"});
        Place p;
        if (n.attribute("id")) {
          p.id = r.integer(n, "id", std::nullopt, kMinInteger, kMaxWorldId);
          claim_id(p.id, n);
        } else {
          unnumbered_places.push_back(w.places.size());
        }
        p.name = r.str(n, "name");
        p.x = r.num(n, "x");
        p.y = r.num(n, "y");
        p.theta = r.num(n, "theta", 0.0);
        if (p.name.empty()) r.error(n, "<Place> needs a name");
        for (const auto& q : w.places)
          if (q.name == p.name && !p.name.empty()) r.error(n, "place name '" + p.name + "' is used twice");
        w.places.push_back(p);
      }
    } else if (s == "Roadmap") {
      for (auto n : sec.children()) {
        if (n.type() != pugi::node_element) continue;
        if (std::string_view(n.name()) == "Node") {
          r.known(n, {"id", "x", "y", "name"});
          const int id = static_cast<int>(r.integer(n, "id", std::nullopt, 0, kMaxRoadmapId));  // in range
          rtl::Roadmap::Node node{id, {r.num(n, "x"), r.num(n, "y")}, r.str(n, "name")};
          if (node_index.count(node.id)) r.error(n, "roadmap node id " + std::to_string(node.id) + " is used twice");
          node_index[node.id] = static_cast<int>(w.roadmap.nodes.size());
          w.roadmap.nodes.push_back(node);
        } else if (std::string_view(n.name()) == "Edge") {
          r.known(n, {"from", "to"});
          edges.push_back({n, {r.integer(n, "from", std::nullopt, 0, kMaxRoadmapId),
                               r.integer(n, "to", std::nullopt, 0, kMaxRoadmapId)}});
        } else {
          r.warn(n, std::string("unknown element <") + n.name() + "> in <Roadmap>");
        }
      }
    } else if (s == "Humans") {
      for (auto n : sec.children("Human")) {
        r.known(n, {"id", "name", "start", "leg_radius", "leg_spacing", "height", "width", "picture_seed", "loop", "stay"});
        HumanScript h;
        h.id = r.integer(n, "id", std::nullopt, kMinInteger, kMaxWorldId);
        claim_id(h.id, n);
        h.name = r.str(n, "name");
        h.start_time = r.num(n, "start", 0.0);
        h.leg_radius = r.num(n, "leg_radius", 0.06);
        h.leg_spacing = r.num(n, "leg_spacing", 0.25);
        h.height = r.num(n, "height", 1.75);
        h.width = r.num(n, "width", 0.5);
        positive(n, "leg_radius", h.leg_radius);
        positive(n, "leg_spacing", h.leg_spacing);
        h.picture_seed = r.seed(n, "picture_seed", h.id);
        h.loop = r.flag(n, "loop", false);
        h.stay = r.flag(n, "stay", true);
        for (auto wp : n.children("Waypoint")) {
          r.known(wp, {"x", "y", "speed", "pause"});
          HumanWaypoint p{{r.num(wp, "x"), r.num(wp, "y")}, r.num(wp, "speed", 1.0), r.num(wp, "pause", 0.0)};
          positive(wp, "speed", p.speed);
          if (p.pause < 0) r.error(wp, "<Waypoint> pause must not be negative");
          h.waypoints.push_back(p);
        }
        if (h.waypoints.empty()) r.error(n, "<Human> '" + h.name + "' needs at least one <Waypoint>");
        w.humans.push_back(h);
      }
    } else {
      r.warn(sec, "unknown element <" + std::string(s) + "> in <World>");
    }
  }
  for (auto& [n, e] : edges) {
    auto a = node_index.find(static_cast<int>(e.first)), b = node_index.find(static_cast<int>(e.second));
    if (a == node_index.end() || b == node_index.end())
      r.error(n, "<Edge> " + std::to_string(e.first) + " -> " + std::to_string(e.second) + " names a node that does not exist");
    else if (a->second == b->second)
      r.error(n, "<Edge> connects node " + std::to_string(e.first) + " to itself");
    else
      w.roadmap.edges.push_back({a->second, b->second});
  }
  // Places without an id get the next free ids above every id in the file.
  next_place_id = ids.empty() ? 2 : ids.rbegin()->first + 1;
  for (std::size_t i : unnumbered_places) w.places[i].id = next_place_id++;
  if (!out.diagnostics.has_errors()) out.value = std::move(w);
  return out;
}

proto::Loaded<World> load_world(const std::filesystem::path& file) {
  proto::Diagnostics read;
  const auto text = proto::read_input_file(file, kMaxWorldFileBytes, read);
  if (!text) {
    proto::Loaded<World> out;
    out.diagnostics = std::move(read);
    return out;
  }
  return parse_world(*text, file.string(), file.parent_path());
}

std::string world_to_xml(const World& w) {
  pugi::xml_document doc;
  auto root = doc.append_child("World");
  root.append_attribute("name") = w.name.c_str();
  root.append_attribute("version") = 1;
  auto set = [](pugi::xml_node n, const char* k, double v) {
    std::ostringstream s;
    s << std::setprecision(17) << v;
    n.append_attribute(k) = s.str().c_str();
  };
  auto walls = root.append_child("Walls");
  for (const auto& x : w.walls) {
    auto n = walls.append_child("Wall");
    set(n, "x1", x.a.x), set(n, "y1", x.a.y), set(n, "x2", x.b.x), set(n, "y2", x.b.y), set(n, "height", x.height);
  }
  auto segs = root.append_child("WallSegments");
  for (const auto& x : w.wall_segments) {
    auto n = segs.append_child("WallSegment");
    n.append_attribute("id") = static_cast<long long>(x.id);
    n.append_attribute("name") = x.name.c_str();
    set(n, "x1", x.a.x), set(n, "y1", x.a.y), set(n, "x2", x.b.x), set(n, "y2", x.b.y);
    set(n, "bottom", x.bottom), set(n, "top", x.top);
    n.append_attribute("texture_seed") = x.texture_seed;
    if (!x.texture_file.empty()) n.append_attribute("texture") = x.texture_file.c_str();
  }
  auto objs = root.append_child("Objects");
  for (const auto& x : w.objects) {
    auto n = objs.append_child("Object");
    n.append_attribute("id") = static_cast<long long>(x.id);
    n.append_attribute("name") = x.name.c_str();
    n.append_attribute("class") = x.cls.c_str();
    n.append_attribute("shape") = x.shape.c_str();
    set(n, "x", x.x), set(n, "y", x.y), set(n, "z", x.z), set(n, "yaw", x.yaw);
    set(n, "width", x.width), set(n, "depth", x.depth), set(n, "height", x.height);
    n.append_attribute("picture_seed") = x.picture_seed;
    if (!x.picture_file.empty()) n.append_attribute("picture") = x.picture_file.c_str();
    n.append_attribute("obstacle") = x.obstacle ? 1 : 0;
  }
  auto places = root.append_child("Places");
  for (const auto& x : w.places) {
    auto n = places.append_child("Place");
    n.append_attribute("id") = static_cast<long long>(x.id);
    n.append_attribute("name") = x.name.c_str();
    set(n, "x", x.x), set(n, "y", x.y), set(n, "theta", x.theta);
  }
  auto rm = root.append_child("Roadmap");
  for (const auto& x : w.roadmap.nodes) {
    auto n = rm.append_child("Node");
    n.append_attribute("id") = x.id;
    set(n, "x", x.p.x), set(n, "y", x.p.y);
    if (!x.name.empty()) n.append_attribute("name") = x.name.c_str();
  }
  for (auto [a, b] : w.roadmap.edges) {
    auto n = rm.append_child("Edge");
    n.append_attribute("from") = w.roadmap.nodes[a].id;
    n.append_attribute("to") = w.roadmap.nodes[b].id;
  }
  auto hs = root.append_child("Humans");
  for (const auto& x : w.humans) {
    auto n = hs.append_child("Human");
    n.append_attribute("id") = static_cast<long long>(x.id);
    n.append_attribute("name") = x.name.c_str();
    set(n, "start", x.start_time), set(n, "leg_radius", x.leg_radius), set(n, "leg_spacing", x.leg_spacing);
    set(n, "height", x.height), set(n, "width", x.width);
    n.append_attribute("picture_seed") = x.picture_seed;
    n.append_attribute("loop") = x.loop ? 1 : 0;
    n.append_attribute("stay") = x.stay ? 1 : 0;
    for (const auto& p : x.waypoints) {
      auto q = n.append_child("Waypoint");
      set(q, "x", p.p.x), set(q, "y", p.p.y), set(q, "speed", p.speed), set(q, "pause", p.pause);
    }
  }
  std::ostringstream os;
  doc.save(os, "  ");
  return os.str();
}

proto::Status save_world(const World& world, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) return proto::make_error(proto::ErrorCode::Unavailable, "cannot write world file " + file.string(), "sim");
  out << world_to_xml(world);
  if (!out) return proto::make_error(proto::ErrorCode::Unavailable, "failed writing world file " + file.string(), "sim");
  return {};
}

}  // namespace actionpool::sim
