// X3D export of a snapshot (thesis Figure 5.4): well-formed XML (parsed back with pugixml), one
// Transform per object nested like the tree, shapes per Table A.1, textures as data: URIs or files.
#include <filesystem>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>

#include "actionpool/worldmodel/world_access.hpp"
#include "actionpool/worldmodel/x3d.hpp"
#include "wm_fixture.hpp"

namespace {
std::vector<std::uint8_t> unbase64(const std::string& s) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    int v = val(c);
    if (v < 0) break;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

pugi::xml_node by_def(const pugi::xml_document& doc, const std::string& def) {
  return doc.find_node([&](pugi::xml_node n) { return std::string(n.attribute("DEF").value()) == def; });
}

std::vector<std::uint8_t> small_jpeg() {
  actionpool::hal::Image img;
  img.width = 16;
  img.height = 8;
  img.bgr.assign(16 * 8 * 3, 200);
  return wm::encode_jpeg(img).value();
}
}  // namespace

TEST_CASE("X3D output is well-formed, holds every object nested as the tree, shapes per Table A.1") {
  WmFixture f("x3d_shapes");
  std::map<std::string, wm::Id> ids;
  for (std::string shape : {"cube", "box", "ball", "cone", "plane", "cylinder"}) {
    wm::Object o;
    o.node = 0;
    o.name = shape + " <&\"'>";  // must be escaped
    o.shape = shape;
    o.size = 2;
    o.shape_ratio = 0.25;
    ids[shape] = f.model.create(o).value().id;
  }
  auto child = f.make("on the box", ids["box"], 0, 0, 1);
  auto jpeg = small_jpeg();
  REQUIRE(f.model.set_picture(ids["plane"], wm::PictureSide::Front, jpeg).ok());
  REQUIRE(f.model.set_picture(ids["plane"], wm::PictureSide::Back, jpeg).ok());
  REQUIRE(f.model.set_picture(ids["ball"], wm::PictureSide::Front, jpeg).ok());

  auto snap = f.model.snapshot(true).value();
  CHECK(snap.seq == f.model.sequence().value());
  auto doc_x3d = wm::to_x3d(snap);
  pugi::xml_document doc;
  auto parsed = doc.load_string(doc_x3d.xml.c_str());
  REQUIRE_MESSAGE(parsed, parsed.description());
  CHECK(std::string(doc.document_element().name()) == "X3D");

  for (const auto& o : snap.objects) {
    if (o.id == wm::kWorldId) continue;
    auto t = by_def(doc, "object_" + std::to_string(o.id));
    REQUIRE_MESSAGE(t, "object " << o.id << " missing");
    auto name = t.find_node([](pugi::xml_node n) { return std::string(n.attribute("name").value()) == "name"; });
    std::string mfstring = "\"";  // X3D MFString: quoted, with \" and \\ escaped
    for (char c : o.name) {
      if (c == '"' || c == '\\') mfstring += '\\';
      mfstring += c;
    }
    CHECK(std::string(name.attribute("value").value()) == mfstring + "\"");
  }
  // Nesting follows the tree.
  auto child_t = by_def(doc, "object_" + std::to_string(child.id));
  CHECK(std::string(child_t.parent().attribute("DEF").value()) == "object_" + std::to_string(ids["box"]));
  CHECK(std::string(child_t.attribute("translation").value()) == "0 0 1");

  auto geometry = [&](const std::string& shape, const char* element) {
    auto t = by_def(doc, "object_" + std::to_string(ids[shape]));
    return t.find_node([&](pugi::xml_node n) { return std::string(n.name()) == element; });
  };
  CHECK(std::string(geometry("cube", "Box").attribute("size").value()) == "2 2 2");
  CHECK(std::string(geometry("box", "Box").attribute("size").value()) == "0.5 0.5 2");  // ratio·size across, size along z
  CHECK(std::string(geometry("ball", "Sphere").attribute("radius").value()) == "2");
  CHECK(std::string(geometry("cone", "Cone").attribute("height").value()) == "2");
  CHECK(std::string(geometry("cone", "Cone").attribute("bottomRadius").value()) == "0.5");
  CHECK(std::string(geometry("cylinder", "Cylinder").attribute("radius").value()) == "0.5");
  CHECK(std::string(geometry("plane", "Coordinate").attribute("point").value()) == "-1 -0.25 0 1 -0.25 0 1 0.25 0 -1 0.25 0");

  // Textures as data: URIs holding the stored bytes; the plane carries front and back.
  auto plane_t = by_def(doc, "object_" + std::to_string(ids["plane"]));
  std::vector<std::string> urls;
  for (auto n : plane_t.select_nodes(".//ImageTexture")) urls.push_back(n.node().attribute("url").value());
  REQUIRE(urls.size() == 2);
  const std::string prefix = "\"data:image/jpeg;base64,";
  REQUIRE(urls[0].rfind(prefix, 0) == 0);
  CHECK(unbase64(urls[0].substr(prefix.size())) == jpeg);
  CHECK(!geometry("ball", "ImageTexture").empty());
  CHECK(geometry("cube", "ImageTexture").empty());
}

TEST_CASE("X3D with textures as files next to the document") {
  WmFixture f("x3d_files");
  auto wall = f.make("wall", 0, 2, 0);
  REQUIRE(f.model.update(wall.id, [](wm::Object& o) { o.shape = "plane"; o.size = 3; o.shape_ratio = 0.5; }).ok());
  auto jpeg = small_jpeg();
  REQUIRE(f.model.set_picture(wall.id, wm::PictureSide::Front, jpeg).ok());
  auto dir = std::filesystem::temp_directory_path() / ("wm_x3d_" + f.db.name());
  std::filesystem::remove_all(dir);
  wm::X3dOptions opt;
  opt.textures = wm::X3dOptions::Textures::Files;
  REQUIRE(wm::write_x3d(dir / "world.x3d", f.model.snapshot(true).value(), opt).ok());
  pugi::xml_document doc;
  REQUIRE(doc.load_file((dir / "world.x3d").c_str()));
  auto tex = doc.select_node("//ImageTexture").node();
  REQUIRE(tex);
  std::string file = "object_" + std::to_string(wall.id) + "_front.jpg";
  CHECK(std::string(tex.attribute("url").value()) == "\"" + file + "\"");
  std::ifstream in(dir / file, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(bytes == jpeg);
  std::filesystem::remove_all(dir);
}

// XML 1.0's Char production, checked here on the decoded output (issue 14, point 7).
namespace {
bool xml10_chars_only(const std::string& s, std::string& why) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t n = b < 0x80 ? 1 : b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC0 ? 2 : 0;
    if (n == 0 || i + n > s.size()) { why = "bad UTF-8 at " + std::to_string(i); return false; }
    std::uint32_t c = n == 1 ? b : n == 2 ? (b & 0x1F) : n == 3 ? (b & 0x0F) : (b & 0x07);
    for (std::size_t k = 1; k < n; ++k) {
      const auto cb = static_cast<unsigned char>(s[i + k]);
      if ((cb & 0xC0) != 0x80) { why = "bad UTF-8 at " + std::to_string(i); return false; }
      c = (c << 6) | (cb & 0x3F);
    }
    bool ok = c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD) ||
              (c >= 0x10000 && c <= 0x10FFFF);
    if (!ok) { why = "character U+" + std::to_string(c) + " at " + std::to_string(i); return false; }
    // A character reference to a forbidden character is forbidden too.
    if (s.compare(i, 2, "&#") == 0) {
      std::size_t end = s.find(';', i);
      std::string ref = s.substr(i + 2, end - i - 2);
      unsigned long v = ref[0] == 'x' ? std::stoul(ref.substr(1), nullptr, 16) : std::stoul(ref);
      if (v < 0x20 && v != 0x9 && v != 0xA && v != 0xD) { why = "reference &#" + ref + ";"; return false; }
    }
    i += n;
  }
  return true;
}
}  // namespace

TEST_CASE("names with control characters, NUL or broken UTF-8 never make the export unreadable") {
  wm::Snapshot snap;
  wm::Object world;
  world.id = 0;
  world.node = 0;
  wm::Object o;
  o.id = 7;
  o.node = 0;
  o.name = std::string("cu\x01p\x1b[31m\0tab\there", 18) + "\xff\xfe" + "\xef\xbf\xbe" + "caf\xc3\xa9";
  o.cls = "obj\x7f\x0c";
  snap.objects = {world, o};
  wm::X3dOptions opt;
  opt.title = "title\x02";
  auto doc = wm::to_x3d(snap, opt);
  std::string why;
  CHECK_MESSAGE(xml10_chars_only(doc.xml, why), why);
  pugi::xml_document parsed;
  REQUIRE(parsed.load_string(doc.xml.c_str()));
  auto name = parsed.find_node([](pugi::xml_node n) { return std::string(n.attribute("name").value()) == "name"; });
  REQUIRE(name);
  // Forbidden characters are dropped, broken bytes replaced, the rest (é, tab) kept.
  CHECK(std::string(name.attribute("value").value()) == "\"cup[31mtab\there\xef\xbf\xbd\xef\xbf\xbd" "caf\xc3\xa9\"");
}
