// save_* writes the formats load_* reads: load(save(x)) == x for every field (lines and file
// names aside), undefined ids as empty attributes, our additions only when set.
#include <doctest/doctest.h>

#include "xml_test_util.hpp"

using namespace actionpool::proto;
using xml_test::stripped;

TEST_CASE("the shipped files round-trip") {
  SUBCASE("sampleTask, resolved: saving the Task keeps the tPlan") {
    auto t = load_task(xml_test::shipped("tasks/sampleTask.xml"));
    REQUIRE(t);
    const std::string text = save_task(*t.value);
    CHECK(text.find("<Target id=\"1\" name=\"sleeper\" description=\"pseudo db id \" />") != std::string::npos);
    CHECK(text.find("pool=") == std::string::npos);    // our additions only when set
    CHECK(text.find("remote=") == std::string::npos);
    auto again = parse_task(text);
    INFO(again.diagnostics.str());
    REQUIRE(again);
    CHECK(again.diagnostics.items.empty());  // the saved form needs no recovery
    CHECK(stripped(*again.value) == stripped(*t.value));
  }
  SUBCASE("Template (Appendix B), before and after resolve") {
    auto a = load_action(xml_test::shipped("actions/Template.xml"));
    REQUIRE(a);
    const std::string text = save_action(*a.value);
    CHECK(text.find("<RM taskID=\"\" actionID=\"\" EL_ID=\"1\" />") != std::string::npos);
    auto again = parse_action(text);
    INFO(again.diagnostics.str());
    REQUIRE(again);
    CHECK(stripped(*again.value) == stripped(*a.value));

    Diagnostics d;
    resolve(*a.value, xml_test::library(), d);
    REQUIRE_FALSE(d.has_errors());
    auto resolved = parse_action(save_action(*a.value));  // the resolved EL is saved inline
    REQUIRE(resolved);
    CHECK(stripped(*resolved.value) == stripped(*a.value));
    CHECK(resolved.value->el_final[0].filename == "ELtest.xml");
  }
  SUBCASE("Sleep, ELtest and a standalone Plan") {
    auto s = load_action(xml_test::shipped("actions/Sleep.xml"));
    REQUIRE(s);
    auto s2 = parse_action(save_action(*s.value));
    REQUIRE(s2);
    CHECK(stripped(*s2.value) == stripped(*s.value));
    auto el = load_el(xml_test::shipped("els/ELtest.xml"));
    REQUIRE(el);
    const std::string el_text = save_el(*el.value);
    CHECK(el_text.find("type=") == std::string::npos);
    CHECK(el_text.find("rate_hz=") == std::string::npos);
    auto el2 = parse_el(el_text);
    REQUIRE(el2);
    CHECK(stripped(*el2.value) == stripped(*el.value));
    auto plan = parse_plan(save_plan(s.value->plan));
    INFO(plan.diagnostics.str());
    REQUIRE(plan);
    CHECK(stripped(*plan.value) == stripped(s.value->plan));
  }
}

TEST_CASE("every field, our additions included, survives save and load") {
  ElDef el;
  el.threshold = -1.5e-7;
  el.object_id = 42;
  el.exe_filename = "human_too_close";
  el.description = "quotes \" & <angles> and 'apostrophes'  ";
  el.type = TriggerType::Below;
  el.rate_hz = 12.5;
  el.responses.push_back({"setPriority", "", "base", std::nullopt, 7, std::nullopt, 0.1 + 0.2, 0});
  el.responses.push_back({"removeEL", "", "ptu", 3, std::nullopt, 4, std::nullopt, 0});
  el.responses.push_back({"addTask", "Photo.xml", "ptu", std::nullopt, std::nullopt, std::nullopt, 0.9, 0});

  Action a;
  a.name = "TakeImage";
  a.object_id = std::nullopt;
  a.id = 7;
  a.task_id = 0;
  a.priority = std::nullopt;
  a.location = {1.0 / 3.0, -2.5, 1e10};
  a.sigma = {0.01, 0.02, 0.0};
  a.lambda = 0.25;
  a.time_mean = 1.0 / 7.0;
  a.time_var = 0;
  a.description = "";
  a.version = "2";
  a.pool = "ptu";
  a.el_start.push_back({ElInteraction::Kind::Add, std::nullopt, 9, 3, "Photo.xml", el, 0});
  a.el_final.push_back({ElInteraction::Kind::Remove, 5, std::nullopt, 3, "", std::nullopt, 0});
  a.plan.parameters.push_back({"var_pan", ValueType::Double, "0.5", "pan [rad]", 0});
  a.plan.return_values.push_back({"var_img", ValueType::String, "", "", 0});
  a.plan.block = Block{"Action", 1.5, -2, "i", "e", "n", "r"};
  a.plan.nodes.push_back({0, "STARTSTATE", "FlowControl", "", "", {}, {}, std::nullopt, 0});
  a.plan.nodes.push_back({1, "PTU_uTaskPoint", "PTU", "NORMAL", "point",
                          {{"pan", ValueType::Double, "var_pan", "", 0}},
                          {{"image", ValueType::String, "var_img", "", 0}}, std::nullopt, 0});
  a.plan.nodes.push_back({2, "IF", "FlowControl", "", "", {{"IFINPUT", ValueType::Integer, "1", "", 0}}, {}, std::nullopt, 0});
  a.plan.nodes.push_back({3, "FINALSTATE", "FlowControl", "", "", {}, {}, Block{"Final", 0, 0, "", "", "", ""}, 0});
  a.plan.connections = {{0, 3, 1, 1, 0}, {1, 3, 2, 1, 0}, {2, 2, 3, 1, 0}, {2, 3, 1, 2, 0}};

  SUBCASE("Action") {
    const std::string text = save_action(a);
    auto again = parse_action(text);
    INFO(text << again.diagnostics.str());
    REQUIRE(again);
    CHECK(again.diagnostics.items.empty());
    CHECK(stripped(*again.value) == stripped(a));
    CHECK(again.value->el_start[0].header->responses[0].priority == 0.1 + 0.2);  // exact, not approximate
  }
  SUBCASE("Task") {
    Task t;
    t.name = "photo";
    t.id = std::nullopt;
    t.priority = 0.7;
    t.permanent = true;
    t.replay = true;
    t.description = "d";
    t.targets.push_back({5, "wall", "the wall segment", 0});
    t.parameters.push_back({"var_x", ValueType::Integer, "-4", "", 0});
    t.entries.push_back({"TakeImage.xml", 0, false, false, {{"var_pan", ValueType::Double, "1", "", 0}}, "ptu", RemoteKind::Mutual, std::nullopt, 0});
    t.entries.push_back({"Goto.xml", 0, false, false, {}, std::nullopt, RemoteKind::Unmonitored, std::nullopt, 0});
    t.entries.push_back({"", 1, true, true, {}, std::nullopt, RemoteKind::None, std::nullopt, 0});
    auto again = parse_task(save_task(t));
    INFO(again.diagnostics.str());
    REQUIRE(again);
    CHECK(stripped(*again.value) == stripped(t));
  }
}
