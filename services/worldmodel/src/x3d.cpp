#include "actionpool/worldmodel/x3d.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string_view>

#include <pugixml.hpp>

#include "geometry.hpp"

namespace actionpool::worldmodel {

using namespace detail;

namespace {

std::string base64(const std::vector<std::uint8_t>& in) {
  static constexpr char tbl[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t v = std::uint32_t(in[i]) << 16;
    if (i + 1 < in.size()) v |= std::uint32_t(in[i + 1]) << 8;
    if (i + 2 < in.size()) v |= in[i + 2];
    out += tbl[(v >> 18) & 63];
    out += tbl[(v >> 12) & 63];
    out += i + 1 < in.size() ? tbl[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? tbl[v & 63] : '=';
  }
  return out;
}

// XML 1.0 allows only #x9 | #xA | #xD | [#x20-#xD7FF] | [#xE000-#xFFFD] | [#x10000-#x10FFFF]
// (a character reference like &#1; does not help: it is forbidden too). Anything else, NUL and
// control characters included, is dropped, and bytes that are not UTF-8 become U+FFFD, so no
// stored text can make the export unreadable.
std::string xml_text(std::string_view in) {
  std::string out;
  out.reserve(in.size());
  auto put = [&](char32_t c) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  };
  auto allowed = [](char32_t c) {
    return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD) ||
           (c >= 0x10000 && c <= 0x10FFFF);
  };
  for (std::size_t i = 0; i < in.size();) {
    const auto b = static_cast<unsigned char>(in[i]);
    std::size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    char32_t c = n == 1 ? b : n == 2 ? (b & 0x1F) : n == 3 ? (b & 0x0F) : (b & 0x07);
    bool ok = n > 0 && i + n <= in.size();
    for (std::size_t k = 1; ok && k < n; ++k) {
      const auto cb = static_cast<unsigned char>(in[i + k]);
      if ((cb & 0xC0) != 0x80) ok = false;
      else c = (c << 6) | (cb & 0x3F);
    }
    // Overlong forms and surrogates are not UTF-8 either.
    if (ok && ((n == 2 && c < 0x80) || (n == 3 && c < 0x800) || (n == 4 && c < 0x10000) || (c >= 0xD800 && c <= 0xDFFF)))
      ok = false;
    if (!ok) {
      put(0xFFFD);
      ++i;
      continue;
    }
    if (allowed(c)) put(c);
    i += n;
  }
  return out;
}

std::string nums(std::initializer_list<double> v) {
  std::ostringstream s;
  s.precision(9);
  bool first = true;
  for (double d : v) {
    if (!first) s << ' ';
    s << d;
    first = false;
  }
  return s.str();
}

// Hue (Table A.2 colour) at a fixed saturation and value, as X3D RGB.
std::string hue_rgb(double h) {
  double s = 0.7, v = 0.9;
  double hh = std::fmod(std::clamp(h, 0.0, 1.0) * 6, 6);
  double c = v * s, x = c * (1 - std::abs(std::fmod(hh, 2) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hh)) {
    case 0: r = c; g = x; break;
    case 1: r = x; g = c; break;
    case 2: g = c; b = x; break;
    case 3: g = x; b = c; break;
    case 4: r = x; b = c; break;
    default: r = c; b = x; break;
  }
  return nums({r + m, g + m, b + m});
}

std::string axis_angle(double a, double b, double g) {
  Eigen::AngleAxisd aa(rotation(a, b, g));
  if (std::abs(aa.angle()) < 1e-12) return "0 0 1 0";
  return nums({aa.axis().x(), aa.axis().y(), aa.axis().z(), aa.angle()});
}

class Builder {
 public:
  Builder(const Snapshot& s, const X3dOptions& o, X3dDocument& doc) : snap_(s), opt_(o), doc_(doc) {
    for (const Object& obj : s.objects) by_id_[obj.id] = &obj;
    for (const Object& obj : s.objects)
      if (obj.id != kWorldId) children_[by_id_.count(obj.node) ? obj.node : kWorldId].push_back(&obj);
  }

  void build(pugi::xml_node scene) {
    // Objects use z up (robotics); X3D viewers use y up.
    auto root = scene.append_child("Transform");
    root.append_attribute("DEF") = "world";
    root.append_attribute("rotation") = nums({1, 0, 0, -std::numbers::pi / 2}).c_str();
    add_children(root, kWorldId);
  }

 private:
  void add_children(pugi::xml_node parent, Id id) {
    auto it = children_.find(id);
    if (it == children_.end()) return;
    for (const Object* o : it->second) add_object(parent, *o);
  }

  void add_object(pugi::xml_node parent, const Object& o) {
    auto t = parent.append_child("Transform");
    t.append_attribute("DEF") = ("object_" + std::to_string(o.id)).c_str();
    t.append_attribute("translation") = nums({o.place.x, o.place.y, o.place.z}).c_str();
    t.append_attribute("rotation") = axis_angle(o.place.a, o.place.b, o.place.g).c_str();
    auto meta = t.append_child("MetadataSet");
    meta.append_attribute("containerField") = "metadata";
    meta.append_attribute("name") = "object";
    auto field = [&](const char* name, const std::string& value) {
      auto m = meta.append_child("MetadataString");
      m.append_attribute("containerField") = "value";
      m.append_attribute("name") = name;
      std::string quoted = "\"";
      for (char c : xml_text(value)) {
        if (c == '"' || c == '\\') quoted += '\\';
        quoted += c;
      }
      m.append_attribute("value") = (quoted + "\"").c_str();
    };
    field("id", std::to_string(o.id));
    field("name", o.name);
    field("class", o.cls);
    field("existence", nums({o.existence}));
    add_shape(t, o);
    add_children(t, o.id);
  }

  // ImageTexture url for a picture, or "" when there is none or textures are off.
  std::string texture_url(const Object& o, bool front) {
    if (opt_.textures == X3dOptions::Textures::None) return {};
    auto it = snap_.pictures.find(o.id);
    if (it == snap_.pictures.end()) return {};
    const auto& pic = front ? it->second.front : it->second.back;
    if (!pic) return {};
    if (opt_.textures == X3dOptions::Textures::DataUri)
      return "data:" + std::string(mime_type(pic->format)) + ";base64," + base64(pic->bytes);
    std::string file = "object_" + std::to_string(o.id) + (front ? "_front." : "_back.") +
                       std::string(file_extension(pic->format));
    doc_.files.emplace_back(file, pic->bytes);
    return file;
  }

  pugi::xml_node add_appearance(pugi::xml_node shape, const Object& o, const std::string& url) {
    auto app = shape.append_child("Appearance");
    auto mat = app.append_child("Material");
    mat.append_attribute("diffuseColor") = hue_rgb(o.colour).c_str();
    // Existence shown as opacity: an object the robot doubts fades out.
    mat.append_attribute("transparency") = nums({std::clamp(1 - o.existence, 0.0, 0.9)}).c_str();
    if (!url.empty()) {
      auto tex = app.append_child("ImageTexture");
      tex.append_attribute("url") = ("\"" + url + "\"").c_str();
    }
    return app;
  }

  // Table A.1: the dimensions each shape takes from size and shape_ratio * size.
  void add_shape(pugi::xml_node t, const Object& o) {
    auto shape_kind = parse_shape(o.shape).value_or(Shape::Ball);
    double s = std::max(o.size, 1e-3), r = std::max(o.shape_ratio * o.size, 1e-3);
    if (shape_kind == Shape::Plane) {
      add_plane_side(t, o, s, r, true);
      add_plane_side(t, o, s, r, false);
      return;
    }
    pugi::xml_node holder = t;
    if (shape_kind == Shape::Cone || shape_kind == Shape::Cylinder) {
      // X3D cones and cylinders stand along y; Table A.1's along z, centred on the axis.
      holder = t.append_child("Transform");
      holder.append_attribute("rotation") = nums({1, 0, 0, std::numbers::pi / 2}).c_str();
    }
    auto shape = holder.append_child("Shape");
    add_appearance(shape, o, texture_url(o, true));
    switch (shape_kind) {
      case Shape::Cube: shape.append_child("Box").append_attribute("size") = nums({s, s, s}).c_str(); break;
      case Shape::Box: shape.append_child("Box").append_attribute("size") = nums({r, r, s}).c_str(); break;
      case Shape::Ball: shape.append_child("Sphere").append_attribute("radius") = nums({s}).c_str(); break;
      case Shape::Cone: {
        auto c = shape.append_child("Cone");
        c.append_attribute("height") = nums({s}).c_str();
        c.append_attribute("bottomRadius") = nums({r}).c_str();
        break;
      }
      case Shape::Cylinder: {
        auto c = shape.append_child("Cylinder");
        c.append_attribute("height") = nums({s}).c_str();
        c.append_attribute("radius") = nums({r}).c_str();
        break;
      }
      case Shape::Plane: break;
    }
  }

  // A plane: size along x, shape_ratio * size along y, its front facing +z; the back picture on
  // the other side (not mirrored).
  void add_plane_side(pugi::xml_node t, const Object& o, double sx, double sy, bool front) {
    auto shape = t.append_child("Shape");
    add_appearance(shape, o, texture_url(o, front));
    auto ifs = shape.append_child("IndexedFaceSet");
    ifs.append_attribute("solid") = "true";
    ifs.append_attribute("coordIndex") = front ? "0 1 2 3 -1" : "1 0 3 2 -1";
    ifs.append_attribute("texCoordIndex") = front ? "0 1 2 3 -1" : "1 0 3 2 -1";
    ifs.append_child("Coordinate").append_attribute("point") =
        nums({-sx / 2, -sy / 2, 0, sx / 2, -sy / 2, 0, sx / 2, sy / 2, 0, -sx / 2, sy / 2, 0}).c_str();
    ifs.append_child("TextureCoordinate").append_attribute("point") =
        front ? "0 0 1 0 1 1 0 1" : "1 0 0 0 0 1 1 1";
  }

  const Snapshot& snap_;
  const X3dOptions& opt_;
  X3dDocument& doc_;
  std::map<Id, const Object*> by_id_;
  std::map<Id, std::vector<const Object*>> children_;
};

}  // namespace

X3dDocument to_x3d(const Snapshot& snapshot, const X3dOptions& options) {
  X3dDocument out;
  pugi::xml_document doc;
  auto decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  auto x3d = doc.append_child("X3D");
  x3d.append_attribute("profile") = "Interchange";
  x3d.append_attribute("version") = "3.3";
  auto head = x3d.append_child("head");
  auto meta = [&](const char* name, const std::string& content) {
    auto m = head.append_child("meta");
    m.append_attribute("name") = name;
    m.append_attribute("content") = xml_text(content).c_str();
  };
  meta("title", options.title);
  meta("generator", "ActionPool world model");
  meta("sequence", std::to_string(snapshot.seq));
  Builder(snapshot, options, out).build(x3d.append_child("Scene"));
  std::ostringstream s;
  doc.save(s, "  ", pugi::format_default, pugi::encoding_utf8);
  out.xml = s.str();
  return out;
}

Status write_x3d(const std::filesystem::path& path, const Snapshot& snapshot, const X3dOptions& options) {
  auto doc = to_x3d(snapshot, options);
  std::error_code ec;
  auto dir = path.parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (ec) return make_error(ErrorCode::InvalidArgument, "cannot create " + dir.string() + ": " + ec.message());
  auto write = [](const std::filesystem::path& p, const char* data, std::size_t n) -> Status {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    if (!f.write(data, static_cast<std::streamsize>(n)) || !f.flush())
      return make_error(ErrorCode::InvalidArgument, "cannot write " + p.string());
    return {};
  };
  if (auto e = write(path, doc.xml.data(), doc.xml.size()); !e.ok()) return e;
  for (const auto& [name, bytes] : doc.files)
    if (auto e = write(dir / name, reinterpret_cast<const char*>(bytes.data()), bytes.size()); !e.ok()) return e;
  return {};
}

}  // namespace actionpool::worldmodel
