// The Task's swimlane diagram (thesis §5.6.2), read back as XML: lanes, walls, alternatives,
// EL arrows and the start/final states come from the Task's structure, and hostile names cannot
// break the document.
#include <doctest/doctest.h>

#include <pugixml.hpp>

#include "actionpool/diagram/task_diagram.hpp"
#include "actionpool/proto/xml.hpp"

using namespace actionpool;

namespace {

proto::Task loaded(const std::string& xml) {
  auto t = proto::parse_task(xml, "t.xml");
  INFO(t.diagnostics.str());
  REQUIRE(t);
  proto::Diagnostics d;
  proto::resolve(*t.value, proto::Library::shipped(ACTIONPOOL_SOURCE_DIR), d);
  return *t.value;
}

struct Svg {
  pugi::xml_document doc;
  explicit Svg(const std::string& text) {
    auto r = doc.load_string(text.c_str());
    INFO(r.description());
    INFO(text.substr(0, 400));
    REQUIRE(r);
  }
  std::size_t count(const char* xpath) const { return doc.select_nodes(xpath).size(); }
  std::vector<std::string> texts(const char* cls) const {
    std::vector<std::string> out;
    for (auto n : doc.select_nodes((std::string("//*[@class='") + cls + "']").c_str())) out.push_back(n.node().text().get());
    return out;
  }
};

}  // namespace

TEST_CASE("fetchDrink: the alternatives stand side by side in one row, between walls, from start to final") {
  auto task = proto::load_task(std::string(ACTIONPOOL_SOURCE_DIR) + "/tasks/tasks/fetchDrink.xml");
  REQUIRE(task);
  proto::Diagnostics d;
  proto::resolve(*task.value, proto::Library::shipped(ACTIONPOOL_SOURCE_DIR), d);
  Svg svg(diagram::task_svg(*task.value));
  CHECK(svg.count("//*[@class='lane']") == 1);  // one pool
  CHECK(svg.count("//*[@class='ellane']") == 1);
  CHECK(svg.count("//*[@class='initial']") == 1);
  CHECK(svg.count("//*[@class='final']") == 1);
  CHECK(svg.count("//*[@class='wall']") == 2);           // two walls, the second one ends the Task
  CHECK(svg.count("//*[@class='alternatives']") == 1);  // water OR coffee
  CHECK(svg.count("//*[contains(@class,'action')]") == 3);
  // The two alternatives share a row (same y), the next set's Action is below both.
  std::vector<double> ys;
  for (auto n : svg.doc.select_nodes("//*[contains(@class,'action')]/*[@class='block']")) ys.push_back(n.node().attribute("y").as_double());
  REQUIRE(ys.size() == 3);
  CHECK(ys[0] == ys[1]);
  CHECK(ys[2] > ys[0]);
}

TEST_CASE("an Action in another pool gets that pool's lane, and EL adds are solid, removes dashed") {
  Svg svg(diagram::task_svg(loaded(R"(<Task name="two" priority="1">
    <Action filename="Template.xml" order="0"/>
    <Action filename="Sleep.xml" order="1" pool="ptu"/>
    <Action filename="" wall="1" order="2" last="1"/>
  </Task>)")));
  const auto names = svg.texts("lanename");
  REQUIRE(names.size() == 3);
  CHECK(names[0] == "AP base");
  CHECK(names[1] == "AP ptu");
  CHECK(names[2] == "EL");
  // Template.xml adds EL 1 before its aPlan, and after it adds EL 2 and removes EL 1.
  CHECK(svg.count("//*[@class='add']") == 2);
  CHECK(svg.count("//*[@class='remove']") == 1);
  CHECK(svg.count("//*[@class='elblock']") == 2);
}

TEST_CASE("an Action file that is not in the library is drawn, marked unresolved") {
  Svg svg(diagram::task_svg(loaded(R"(<Task name="t"><Action filename="Missing.xml" order="0"/></Task>)")));
  CHECK(svg.count("//*[@class='action unresolved']") == 1);
  CHECK(svg.count("//*[@class='final']") == 0);  // no last="1": the Task has no final state drawn
}

TEST_CASE("names with markup and control characters cannot break the SVG") {
  proto::Task t;
  t.name = "<script>alert(1)</script> & \"q\" \x01\x02 'x'";
  proto::TaskEntry e;
  e.filename = "a<b>&.xml";
  t.entries.push_back(e);
  const std::string text = diagram::task_svg(t, {"po<ol>", ""});
  Svg svg(text);
  CHECK(text.find("<script>") == std::string::npos);
  CHECK(svg.doc.child("svg").child("title").text().get() == std::string("<script>alert(1)</script> & \"q\"  'x'"));
  CHECK(diagram::xml_text(std::string(100, 'a'), 10) == std::string(10, 'a') + "…");
  CHECK(diagram::xml_text("äöü", 2) == "äö…");
}
