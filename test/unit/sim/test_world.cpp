// World files: the shipped worlds load, bad files give file:line errors, save/load round-trips.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "temp_dir.hpp"

#include "actionpool/rtl/planner.hpp"
#include "actionpool/sim/world.hpp"

using namespace actionpool;

namespace {
sim::World load_shipped(const std::string& name) {
  auto w = sim::load_world(std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/worlds/" + name);
  INFO(w.diagnostics.str());
  REQUIRE(w);
  CHECK(w.diagnostics.items.empty());  // not even a warning
  return *w.value;
}
std::string first_error(const proto::Loaded<sim::World>& w) {
  for (const auto& d : w.diagnostics.items)
    if (d.severity == proto::Diagnostic::Severity::Error) return d.str();
  return "";
}
}  // namespace

TEST_CASE("the office world has what the Rolloottori experiments need") {
  const sim::World w = load_shipped("office.xml");
  CHECK(w.name == "office");
  CHECK(w.wall_segments.size() >= 6);
  CHECK(w.places.size() >= 10);
  int drinks = 0;
  for (const auto& o : w.objects) drinks += o.cls == "drink";
  CHECK(drinks >= 4);  // water, coffee, tea in the kitchen, the corridor water point
  CHECK(w.object(205)->name == "stove");
  CHECK(w.place("stove_front") != nullptr);
  CHECK(w.humans.size() >= 2);
  CHECK(w.roadmap.nodes.size() > 20);
  for (const auto& s : w.wall_segments) CHECK(s.height() > 1.0);
  // The roadmap covers the office: every place is reachable from home for Rolloottori's radius,
  // and no roadmap edge crosses a wall or piece of furniture.
  const rtl::Planner planner(rtl::LineMap(w.obstacle_segments(), 0.5), w.roadmap, 0.28);
  CHECK(planner.dropped_edges() == 0);
  const auto* home = w.place("home");
  REQUIRE(home != nullptr);
  for (const auto& p : w.places) {
    CAPTURE(p.name);
    CHECK(planner.plan({home->x, home->y}, {p.x, p.y}).has_value());
  }
}

TEST_CASE("the MARY lab world: one room, a human crossing") {
  const sim::World w = load_shipped("mary_lab.xml");
  CHECK(w.humans.size() == 1);
  CHECK(w.humans[0].waypoints.size() == 2);
  CHECK(w.place("start") != nullptr);
  CHECK(w.place("goal") != nullptr);
}

TEST_CASE("save and load round-trip") {
  const sim::World w = load_shipped("office.xml");
  const std::string xml = sim::world_to_xml(w);
  auto again = sim::parse_world(xml, "<saved>");
  INFO(again.diagnostics.str());
  REQUIRE(again);
  const sim::World& v = *again.value;
  REQUIRE(v.walls.size() == w.walls.size());
  REQUIRE(v.wall_segments.size() == w.wall_segments.size());
  REQUIRE(v.objects.size() == w.objects.size());
  REQUIRE(v.places.size() == w.places.size());
  REQUIRE(v.humans.size() == w.humans.size());
  REQUIRE(v.roadmap.edges == w.roadmap.edges);
  for (std::size_t i = 0; i < w.wall_segments.size(); ++i) {
    CHECK(v.wall_segments[i].a == w.wall_segments[i].a);
    CHECK(v.wall_segments[i].name == w.wall_segments[i].name);
    CHECK(v.wall_segments[i].texture_seed == w.wall_segments[i].texture_seed);
  }
  for (std::size_t i = 0; i < w.humans.size(); ++i) {
    CHECK(v.humans[i].waypoints.size() == w.humans[i].waypoints.size());
    CHECK(v.humans[i].waypoints.back().p == w.humans[i].waypoints.back().p);
  }
  CHECK(v.objects[3].yaw == w.objects[3].yaw);  // 17 digits: bit-exact
  // Every field the format has: the reloaded world saves to the same text, and a changed field
  // shows (so this comparison can fail).
  CHECK(sim::world_to_xml(v) == xml);
  sim::World changed = v;
  changed.humans.at(0).waypoints.at(0).pause += 1e-9;
  CHECK(sim::world_to_xml(changed) != xml);
  const test::TempDir dir("world-roundtrip");
  REQUIRE(sim::save_world(w, dir / "saved.xml").ok());
  auto from_file = sim::load_world(dir / "saved.xml");
  REQUIRE(from_file);
  CHECK(sim::world_to_xml(*from_file.value) == xml);
  CHECK(from_file.value->folder == dir.path());
}

TEST_CASE("malformed XML names the line") {
  auto w = sim::parse_world("<World name=\"x\">\n  <Walls>\n    <Wall x1=\"0\"\n</World>\n", "bad.xml");
  CHECK_FALSE(w);
  CHECK(first_error(w).rfind("bad.xml:", 0) == 0);
  CHECK(first_error(w).find("malformed XML") != std::string::npos);
}

TEST_CASE("semantic errors name file:line and what is wrong") {
  auto w = sim::parse_world(R"(<World name="x">
  <WallSegments>
    <WallSegment id="5" name="a" x1="0" y1="0" x2="2" y2="0"/>
  </WallSegments>
  <Objects>
    <Object id="5" name="dup" x="1" y="1"/>
  </Objects>
</World>)",
                            "w.xml");
  CHECK_FALSE(w);
  CHECK(first_error(w) == "w.xml:6: error: id 5 is already used on line 3");

  w = sim::parse_world(R"(<World name="x"><Places><Place id="1" name="p" x="0" y="0"/></Places></World>)", "w.xml");
  CHECK(first_error(w) == "w.xml:1: error: id 1 is reserved (0 = world, 1 = robot)");

  w = sim::parse_world("<World>\n<Walls>\n<Wall x1=\"a\" y1=\"0\" x2=\"1\" y2=\"0\"/></Walls></World>", "w.xml");
  CHECK(first_error(w) == "w.xml:3: error: <Wall> attribute 'x1': 'a' is not a number");

  w = sim::parse_world("<World>\n<Roadmap><Node id=\"1\" x=\"0\" y=\"0\"/>\n<Edge from=\"1\" to=\"7\"/></Roadmap></World>", "w.xml");
  CHECK(first_error(w) == "w.xml:3: error: <Edge> 1 -> 7 names a node that does not exist");

  w = sim::parse_world("<World>\n<Humans><Human id=\"9\" name=\"h\"/></Humans></World>", "w.xml");
  CHECK(first_error(w) == "w.xml:2: error: <Human> 'h' needs at least one <Waypoint>");

  w = sim::parse_world("<Wrld/>", "w.xml");
  CHECK(first_error(w) == "w.xml:1: error: root element must be <World>, got <Wrld>");

  w = sim::load_world("/nonexistent/world.xml");
  CHECK(first_error(w) == "/nonexistent/world.xml: error: file not found");
}

TEST_CASE("unknown tags and attributes are warnings, not errors") {
  auto w = sim::parse_world("<World>\n<Walls>\n<Wall x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\" colour=\"red\"/></Walls>\n<Furniture/></World>",
                            "w.xml");
  REQUIRE(w);
  REQUIRE(w.diagnostics.items.size() == 2);
  CHECK(w.diagnostics.items[0].str() == "w.xml:3: warning: unknown attribute 'colour' on <Wall>");
  CHECK(w.diagnostics.items[1].str() == "w.xml:4: warning: unknown element <Furniture> in <World>");
}

TEST_CASE("polylines and places without ids") {
  auto w = sim::parse_world(R"(<World>
  <Walls><Polyline points="0,0 4,0 4,3" closed="1"/></Walls>
  <Objects><Object id="10" name="o" x="1" y="1"/></Objects>
  <Places><Place name="a" x="1" y="1"/><Place name="b" x="2" y="1"/></Places>
</World>)");
  INFO(w.diagnostics.str());
  REQUIRE(w);
  CHECK(w.value->walls.size() == 3);
  CHECK(w.value->places[0].id == 11);
  CHECK(w.value->places[1].id == 12);
}

TEST_CASE("a world file must be a regular file within the size limit") {
  // /dev/zero grew to 1.1 GB before ending in bad_alloc; a FIFO hung.
  auto dev = sim::load_world("/dev/zero");
  CHECK_FALSE(dev);
  CHECK(first_error(dev) == "/dev/zero: error: not a regular file");
  const test::TempDir dir("world");
  const auto fifo = dir / "fifo.xml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  auto f = sim::load_world(fifo);
  CHECK_FALSE(f);
  CHECK(first_error(f) == fifo.string() + ": error: not a regular file");
  const auto big = dir / "big.xml";
  {
    std::ofstream out(big);
    out << "<World>";
    out << std::string(sim::kMaxWorldFileBytes, ' ');
    out << "</World>";
  }
  auto b = sim::load_world(big);
  CHECK_FALSE(b);
  CHECK(first_error(b).find("error: file is too large") != std::string::npos);
}

TEST_CASE("polyline points are parsed strictly, like <Wall> numbers") {
  for (const char* points : {"nan,nan 1,1", "0,0 inf,1", "1abc,2xyz 3,4", "0,0 1,", "0,0 ,1", "0,0 1,1,1", "0x1,0 1,1"}) {
    CAPTURE(points);
    auto w = sim::parse_world(std::string("<World>\n<Walls><Polyline points=\"") + points + "\"/></Walls></World>", "w.xml");
    CHECK_FALSE(w);
    CHECK(first_error(w).rfind("w.xml:2: error: <Polyline> point '", 0) == 0);
  }
  CHECK(sim::parse_world("<World><Walls><Polyline points=\"0,0 1.5,-2e1\"/></Walls></World>"));
}

TEST_CASE("ids are range-checked before any conversion") {
  auto w = sim::parse_world("<World>\n<Objects><Object id=\"1e300\" name=\"o\" x=\"0\" y=\"0\"/></Objects></World>", "w.xml");
  CHECK_FALSE(w);
  CHECK(first_error(w).rfind("w.xml:2: error: <Object> attribute 'id' must be an integer from", 0) == 0);
  w = sim::parse_world("<World>\n<Objects><Object id=\"99999999999999999999\" name=\"o\" x=\"0\" y=\"0\"/></Objects></World>", "w.xml");
  CHECK_FALSE(w);
  // Roadmap ids are ints: 4294967297 used to wrap to 1.
  w = sim::parse_world("<World>\n<Roadmap><Node id=\"1\" x=\"0\" y=\"0\"/><Node id=\"2\" x=\"1\" y=\"0\"/>\n"
                       "<Node id=\"4294967297\" x=\"2\" y=\"0\"/>\n<Edge from=\"4294967297\" to=\"2\"/></Roadmap></World>",
                       "w.xml");
  CHECK_FALSE(w);
  CHECK(first_error(w) == "w.xml:3: error: <Node> attribute 'id' must be an integer from 0 to 2147483647, got '4294967297'");
  w = sim::parse_world("<World>\n<WallSegments><WallSegment id=\"5\" name=\"a\" x1=\"0\" y1=\"0\" x2=\"1\" y2=\"0\" "
                       "texture_seed=\"-1\"/></WallSegments></World>", "w.xml");
  CHECK_FALSE(w);
  CHECK(first_error(w).find("'texture_seed' must be an integer from 0 to 4294967295") != std::string::npos);
  auto ok = sim::parse_world("<World><Objects><Object id=\"7.0\" name=\"o\" x=\"0\" y=\"0\"/></Objects></World>");
  REQUIRE(ok);
  CHECK(ok.value->objects.at(0).id == 7);
}
