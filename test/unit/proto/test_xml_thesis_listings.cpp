// The two XML listings of the thesis load verbatim: the sampleTask of §6.2.1 (tasks/tasks/
// sampleTask.xml) and the Action of Appendix B (tasks/actions/Template.xml, with only the PDF
// extraction artefacts removed, see proto/XML.md).
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "xml_test_util.hpp"

using namespace actionpool::proto;
using xml_test::count;
using Sev = Diagnostic::Severity;

namespace {
std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("the sampleTask listing is the thesis' text, unclosed <Target> included") {
  const std::string text = read(xml_test::shipped("tasks/sampleTask.xml"));
  CHECK(text.find("<Target id=\"1\" name=\"sleeper\" description=\"pseudo db id \">") != std::string::npos);
  CHECK(text.find("</Target>") == std::string::npos);
  CHECK(text.find("\n\npermanent=\"0\"") != std::string::npos);  // the blank lines are kept too
}

TEST_CASE("the Appendix B fixture is the listing minus the PDF-extraction artefacts only") {
  const std::string text = read(xml_test::shipped("actions/Template.xml"));
  CHECK(text.find("```") == std::string::npos);
  CHECK(text.find("</pre>") == std::string::npos);
  CHECK(text.find("comment= \"IDs will get actions\n   IDs, 0s will be independent\">") != std::string::npos);
  CHECK(text.find("name=\"varName1\"\ndescription=\"Pseudo variable 1\"/>") != std::string::npos);
  CHECK(text.rfind("<Action name=\"Template\" objectID=\"1\" id=\"123\" taskID=\"123\"\n", 0) == 0);
  CHECK(std::count(text.begin(), text.end(), '\n') == 73);
}

TEST_CASE("sampleTask (§6.2.1) loads with every Table 6.2 attribute in the model") {
  const auto loaded = load_task(xml_test::shipped("tasks/sampleTask.xml"));
  INFO(loaded.diagnostics.str());
  REQUIRE(loaded);
  // The only diagnostic: the recovered <Target>, a warning naming its line.
  REQUIRE(loaded.diagnostics.items.size() == 1);
  const Diagnostic& d = loaded.diagnostics.items[0];
  CHECK(d.severity == Sev::Warning);
  CHECK(d.line == 5);
  CHECK(d.message == "<Target> is not closed; treated as empty, as in the thesis' sampleTask listing");
  CHECK(d.str().find("sampleTask.xml:5: warning: <Target> is not closed") != std::string::npos);

  const Task& t = *loaded.value;
  CHECK(t.name == "sampleTask");
  CHECK(t.id == 12345);
  CHECK(t.priority == doctest::Approx(0.123));
  CHECK_FALSE(t.permanent);
  CHECK_FALSE(t.replay);
  CHECK(t.description == "does consecutive sleeps");
  CHECK(t.line == 1);
  REQUIRE(t.targets.size() == 1);
  CHECK(t.targets[0].id == 1);
  CHECK(t.targets[0].name == "sleeper");
  CHECK(t.targets[0].description == "pseudo db id ");
  CHECK(t.targets[0].line == 5);
  CHECK(t.parameters.empty());

  REQUIRE(t.entries.size() == 5);
  const int lines[] = {7, 15, 17, 19, 21};
  const char* files[] = {"Sleep.xml", "", "Sleep.xml", "", ""};
  const bool walls[] = {false, true, false, true, true};
  for (int i = 0; i < 5; ++i) {
    CAPTURE(i);
    CHECK(t.entries[i].order == i);
    CHECK(t.entries[i].filename == files[i]);
    CHECK(t.entries[i].wall == walls[i]);
    CHECK(t.entries[i].last == (i == 4));
    CHECK(t.entries[i].line == lines[i]);
    CHECK_FALSE(t.entries[i].pool);
    CHECK(t.entries[i].remote == RemoteKind::None);
    CHECK_FALSE(t.entries[i].action);  // filled only by resolve()
  }
  REQUIRE(t.entries[0].parameters.size() == 1);
  const Parameter& p = t.entries[0].parameters[0];
  CHECK(p.type == ValueType::Integer);  // "Int"
  CHECK(p.value == "5");
  CHECK(p.name == "var_sleepTime");
  CHECK(p.description == "time to sleep");
  CHECK(p.line == 9);
  CHECK(t.entries[2].parameters.empty());
}

TEST_CASE("sampleTask resolves its Action files from the shipped library") {
  auto loaded = load_task(xml_test::shipped("tasks/sampleTask.xml"));
  REQUIRE(loaded);
  Diagnostics diagnostics;
  resolve(*loaded.value, xml_test::library(), diagnostics);
  INFO(diagnostics.str());
  CHECK(diagnostics.items.empty());
  const Task& t = *loaded.value;
  REQUIRE(t.entries[0].action);
  REQUIRE(t.entries[2].action);
  CHECK_FALSE(t.entries[1].action);
  const Action& sleep = *t.entries[0].action;
  CHECK(sleep.name == "Sleep");
  CHECK(sleep.object_id == 1);  // the robot: no reservation
  REQUIRE(sleep.plan.nodes.size() == 3);
  CHECK(sleep.plan.nodes[1].name == "PS_uTaskSleep");
  REQUIRE(sleep.plan.nodes[1].parameters.size() == 1);
  CHECK(sleep.plan.nodes[1].parameters[0].name == "sleepTime");
  CHECK(sleep.plan.nodes[1].parameters[0].value == "var_sleepTime");  // bound to the plan variable
  REQUIRE(sleep.plan.parameters.size() == 1);
  CHECK(sleep.plan.parameters[0].name == "var_sleepTime");  // what the Task's parameter overrides
  CHECK(*t.entries[2].action == sleep);
}

TEST_CASE("the Appendix B Action loads with every Table 6.3 and 6.4 attribute in the model") {
  const auto loaded = load_action(xml_test::shipped("actions/Template.xml"));
  INFO(loaded.diagnostics.str());
  REQUIRE(loaded);
  // `comment` on ADD is not in Table 6.3: a warning on its line, not an error.
  REQUIRE(loaded.diagnostics.items.size() == 1);
  CHECK(loaded.diagnostics.items[0].severity == Sev::Warning);
  CHECK(loaded.diagnostics.items[0].line == 6);
  CHECK(loaded.diagnostics.items[0].message == "unknown attribute 'comment' of <ADD> (ignored)");

  const Action& a = *loaded.value;
  CHECK(a.name == "Template");
  CHECK(a.object_id == 1);
  CHECK(a.id == 123);
  CHECK(a.task_id == 123);
  REQUIRE(a.priority);
  CHECK(*a.priority == doctest::Approx(0.345));
  CHECK(a.location == std::vector<double>{0.5, 0.3, 0.4});
  CHECK(a.sigma == std::vector<double>{0.1, 0.2, 0.8});
  CHECK(a.lambda == doctest::Approx(0.08));
  CHECK(a.time_mean == doctest::Approx(123.4));
  CHECK(a.time_var == doctest::Approx(40.5));
  CHECK(a.description == "Does nothing");
  CHECK(a.version == "0.1");
  CHECK_FALSE(a.pool);
  CHECK(a.line == 1);

  REQUIRE(a.el_start.size() == 1);
  const ElInteraction& add1 = a.el_start[0];
  CHECK(add1.kind == ElInteraction::Kind::Add);
  CHECK_FALSE(add1.task_id);  // taskID="" : undefined, filled from the Action
  CHECK_FALSE(add1.action_id);
  CHECK(add1.el_id == 1);
  CHECK(add1.filename.empty());
  CHECK(add1.line == 6);
  REQUIRE(add1.header);
  CHECK(add1.header->threshold == doctest::Approx(0.9));
  CHECK_FALSE(add1.header->object_id);
  CHECK(add1.header->exe_filename == "test_EL.py");
  CHECK(add1.header->description == "randomly cause an event");
  CHECK(add1.header->type == TriggerType::Above);
  CHECK_FALSE(add1.header->rate_hz);
  CHECK(add1.header->line == 8);
  REQUIRE(add1.header->responses.size() == 1);
  const Response& r = add1.header->responses[0];
  CHECK(r.command == "addAction");
  CHECK(r.filename == "Sleep.xml");
  CHECK(r.pool == "PS");
  CHECK(r.action_id == 999);
  CHECK_FALSE(r.task_id);
  CHECK_FALSE(r.el_id);
  CHECK_FALSE(r.priority);
  CHECK(r.line == 10);

  REQUIRE(a.el_final.size() == 2);
  CHECK(a.el_final[0].kind == ElInteraction::Kind::Add);
  CHECK(a.el_final[0].task_id == 0);  // independent EL
  CHECK(a.el_final[0].action_id == 0);
  CHECK(a.el_final[0].el_id == 2);
  CHECK(a.el_final[0].filename == "ELtest.xml");
  CHECK_FALSE(a.el_final[0].header);  // resolve() loads it
  CHECK(a.el_final[1].kind == ElInteraction::Kind::Remove);
  CHECK_FALSE(a.el_final[1].task_id);
  CHECK(a.el_final[1].el_id == 1);

  const Plan& plan = a.plan;
  REQUIRE(plan.parameters.size() == 2);
  CHECK(plan.parameters[0].type == ValueType::String);
  CHECK(plan.parameters[0].value == "Plan param");
  CHECK(plan.parameters[0].name == "var_Name1");
  CHECK(plan.parameters[0].description == "Pseudo variable for plan");
  CHECK(plan.parameters[1].type == ValueType::Integer);
  CHECK(plan.parameters[1].value == "1");
  REQUIRE(plan.return_values.size() == 1);
  CHECK(plan.return_values[0].type == ValueType::Unknown);
  CHECK(plan.return_values[0].name == "RETURNVALUE0");
  REQUIRE(plan.block);
  CHECK(plan.block->ui_block_type == "Action");

  REQUIRE(plan.nodes.size() == 5);
  const int ids[] = {0, 1, 2, 4, 5};
  const char* names[] = {"STARTSTATE", "PS_uTaskTemplate", "PS_uTaskSleep", "IF", "FINALSTATE"};
  const char* categories[] = {"FlowControl", "PS", "PS", "FlowControl", "FlowControl"};
  for (int i = 0; i < 5; ++i) {
    CAPTURE(i);
    CHECK(plan.nodes[i].id == ids[i]);
    CHECK(plan.nodes[i].name == names[i]);
    CHECK(plan.nodes[i].category == categories[i]);
    CHECK(plan.nodes[i].block);
  }
  const PlanNode& tpl = plan.nodes[1];
  CHECK(tpl.priority == "NORMAL");
  CHECK(tpl.description == "Template to help writing micro tasks");
  REQUIRE(tpl.parameters.size() == 3);
  CHECK(tpl.parameters[0].type == ValueType::String);
  CHECK(tpl.parameters[0].value == "var_Name1");
  CHECK(tpl.parameters[0].name == "varName1");
  CHECK(tpl.parameters[0].description == "Pseudo variable 1");  // across the removed fence split
  CHECK(tpl.parameters[1].type == ValueType::Integer);
  CHECK(tpl.parameters[1].value == "12");
  CHECK(tpl.parameters[2].type == ValueType::Double);
  CHECK(tpl.parameters[2].value == "1.2");
  REQUIRE(tpl.return_values.size() == 1);
  CHECK(tpl.return_values[0].type == ValueType::Integer);
  CHECK(tpl.return_values[0].value == "var_Name2");
  CHECK(tpl.return_values[0].name == "retName1");
  CHECK(tpl.block->ui_block_type == "MicroTask");
  CHECK(tpl.block->ui_pos_x == -346);
  CHECK(tpl.block->ui_pos_y == -911);
  REQUIRE(plan.nodes[2].parameters.size() == 1);
  CHECK(plan.nodes[2].parameters[0].type == ValueType::Double);  // "Float"
  CHECK(plan.nodes[2].parameters[0].value == "5.0");
  CHECK(plan.nodes[2].description == "non busy Sleep/wait for given time, good for cooling down CPU");
  CHECK(plan.nodes[3].priority == "Normal");
  CHECK(plan.nodes[3].description == "STARTING IF");  // the line that had "</pre>" glued to it
  CHECK(plan.nodes[3].parameters[0].name == "IFINPUT");
  CHECK(plan.nodes[3].block->ui_block_type == "If");
  CHECK(plan.nodes[3].block->ui_pos_x == -164);
  CHECK(plan.nodes[3].block->ui_pos_y == 251);
  CHECK(plan.nodes[4].block->ui_block_type == "Final");

  REQUIRE(plan.connections.size() == 5);
  const int expected[5][4] = {{0, 3, 1, 1}, {1, 3, 2, 1}, {2, 3, 4, 1}, {4, 2, 5, 1}, {4, 3, 2, 2}};
  for (int i = 0; i < 5; ++i) {
    CAPTURE(i);
    CHECK(plan.connections[i].from == expected[i][0]);
    CHECK(plan.connections[i].from_pos == expected[i][1]);
    CHECK(plan.connections[i].to == expected[i][2]);
    CHECK(plan.connections[i].to_pos == expected[i][3]);
  }
  CHECK(plan.connections[3].line == 69);
}

TEST_CASE("the Appendix B Action resolves ELtest.xml and its RESPONSE files") {
  auto loaded = load_action(xml_test::shipped("actions/Template.xml"));
  REQUIRE(loaded);
  Diagnostics diagnostics;
  resolve(*loaded.value, xml_test::library(), diagnostics);
  INFO(diagnostics.str());
  CHECK(diagnostics.items.empty());
  const ElInteraction& add2 = loaded.value->el_final[0];
  REQUIRE(add2.header);
  CHECK(add2.header->exe_filename == "test_EL");
  CHECK(add2.header->threshold == doctest::Approx(0.9));
  CHECK(add2.header->source_file.find("ELtest.xml") != std::string::npos);
  REQUIRE(add2.header->responses.size() == 2);
  CHECK(add2.header->responses[0].command == "addAction");
  CHECK(add2.header->responses[1].command == "removeEL");
  CHECK(add2.header->responses[1].el_id == 2);
  // The inline header stays as written.
  CHECK(loaded.value->el_start[0].header->exe_filename == "test_EL.py");
}
