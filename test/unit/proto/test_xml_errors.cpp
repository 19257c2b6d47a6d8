// Every load error names file, line and what is wrong; each semantic check rejects its broken
// file (test/unit/proto/data); unknown tags and attributes are warnings.
#include <doctest/doctest.h>

#include <random>

#include "xml_test_util.hpp"

using namespace actionpool::proto;
using Sev = Diagnostic::Severity;

namespace {

// Loads any kind of file and resolves what it names against the shipped library.
Diagnostics check(const std::filesystem::path& file, bool* loaded_ok = nullptr) {
  auto loaded = load_document(file);
  Diagnostics d = loaded.diagnostics;
  if (loaded) {
    std::visit(
        [&](auto& doc) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(doc)>, Plan>) resolve(doc, xml_test::library(), d);
        },
        *loaded.value);
  }
  if (loaded_ok) *loaded_ok = static_cast<bool>(loaded);
  return d;
}

const Diagnostic* first_error(const Diagnostics& d) {
  for (const auto& item : d.items) {
    if (item.severity == Sev::Error) return &item;
  }
  return nullptr;
}

}  // namespace

TEST_CASE("each broken file is rejected with the right line and reason") {
  struct Case {
    const char* file;
    int line;
    const char* message;
  };
  const Case cases[] = {
      {"bad_order.xml", 6, "attribute 'order' of <Action> must be an integer, got \"x\""},
      {"malformed.xml", 6, "malformed XML: </Task> does not close <Action> opened at line 3"},
      {"malformed_attribute.xml", 2, "malformed XML"},
      {"unknown_type.xml", 3, "type \"Banana\" of <Parameter> is not one of Double, Float, Integer, Int, String, Unknown"},
      {"bad_remote.xml", 2, "attribute 'remote' of <Action> must be unmonitored, monitored or mutual, got \"sometimes\""},
      {"empty_task.xml", 1, "<Task> has no <Action> entries"},
      {"missing_action.xml", 4, "Action file \"NoSuchAction.xml\" not found in "},
      {"traversal.xml", 2, "refused: '..' is not allowed in library file names (path traversal)"},
      {"bad_el_type.xml", 2, "attribute 'type' of <ELheader> must be above or below, got \"sideways\""},
      {"bad_response.xml", 6, "unknown RESPONSE command \"explode\""},
      {"bad_number.xml", 2, "attribute 'location' of <Action> must be a list of numbers"},
      {"missing_el.xml", 4, "EL file \"NoSuchEL.xml\" not found in "},
      {"plan_connect_missing.xml", 14, "<Connect> To=\"9\": no SingleTask has id 9"},
      {"plan_no_start.xml", 3, "aPlan has no STARTSTATE node"},
      {"plan_two_starts.xml", 7, "second STARTSTATE (first at line 5)"},
      {"plan_no_final.xml", 3, "aPlan has no FINALSTATE node"},
      {"plan_if_one_exit.xml", 7, "node 1 (IF) needs both exits, FromPos 2 (true) and FromPos 3 (false); FromPos 3 is missing"},
      {"plan_duplicate_id.xml", 10, "SingleTask id 1 is used twice (first at line 7)"},
      {"plan_missing_worktask.xml", 5, "workTask file \"NoSuchWorkTask.xml\" not found in "},
      {"plan_bad_variable.xml", 8, "value \"var_nope\" of Parameter 'sleepTime' of node 1 (PS_uTaskSleep) is neither a Double nor a plan variable"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.file);
    const Diagnostics d = check(xml_test::data(c.file));
    INFO(d.str());
    CHECK(d.has_errors());
    const Diagnostic* e = first_error(d);
    REQUIRE(e);
    CHECK(e->line == c.line);
    CHECK(e->message.find(c.message) != std::string::npos);
    CHECK(e->file.find(c.file) != std::string::npos);
    CHECK(e->str().find(std::string(c.file) + ":" + std::to_string(c.line) + ": error: ") != std::string::npos);
  }
}

TEST_CASE("a file with errors gives no value; the broken Action file invalidates the Task's entry") {
  bool ok = true;
  check(xml_test::data("bad_order.xml"), &ok);
  CHECK_FALSE(ok);
  check(xml_test::data("missing_action.xml"), &ok);
  CHECK(ok);  // the Task itself parses; resolve reports the missing Action
}

TEST_CASE("unknown attributes and tags are warnings, the file stays valid") {
  bool ok = false;
  const Diagnostics d = check(xml_test::data("unknown_attribute.xml"), &ok);
  CHECK(ok);
  CHECK_FALSE(d.has_errors());
  REQUIRE(d.items.size() == 2);
  CHECK(d.items[0].str().find("unknown_attribute.xml:2: warning: unknown attribute 'colour' of <Task> (ignored)") != std::string::npos);
  CHECK(d.items[1].line == 4);
  CHECK(d.items[1].message == "unknown tag <Deadline> in <Task> (ignored)");
}

TEST_CASE("our additions load; a remote entry needs a pool") {
  bool ok = false;
  const Diagnostics d = check(xml_test::data("remote_ok.xml"), &ok);
  INFO(d.str());
  CHECK(ok);
  CHECK(d.items.empty());
  auto t = parse_task(R"(<Task name="r"><Action filename="Sleep.xml" order="0" remote="monitored"/></Task>)");
  REQUIRE(t);
  CHECK(t.value->entries[0].remote == RemoteKind::Monitored);
  Diagnostics r;
  resolve(*t.value, xml_test::library(), r);
  REQUIRE(r.has_errors());
  CHECK(r.items[0].message.find("remote Action entry needs the pool") != std::string::npos);
}

TEST_CASE("attribute errors name the attribute's own line in a multi-line start tag") {
  const auto a = parse_action("<Action name=\"A\"\n objectID=\"1\"\n\n lambda=\"2\">\n<Plan/></Action>", "A.xml");
  CHECK_FALSE(a);
  const Diagnostic* e = first_error(a.diagnostics);
  REQUIRE(e);
  CHECK(e->str() == "A.xml:4: error: attribute 'lambda' of <Action> (the update weight) must be in (0, 1], got \"2\"");
}

TEST_CASE("ids: empty means unset, negative or non-numeric is an error") {
  auto ok = parse_el(R"(<ELheader threshold="1" objectID="" exeFilename="k"/>)");
  REQUIRE(ok);
  CHECK_FALSE(ok.value->object_id);
  auto bad = parse_el(R"(<ELheader threshold="1" objectID="-3" exeFilename="k"/>)");
  CHECK_FALSE(bad);
  auto worse = parse_el(R"(<ELheader threshold="1" objectID="seven" exeFilename="k"/>)");
  CHECK_FALSE(worse);
  REQUIRE(first_error(worse.diagnostics));
  CHECK(first_error(worse.diagnostics)->message ==
        "attribute 'objectID' of <ELheader> must be a non-negative integer id, got \"seven\"");
}

TEST_CASE("the wrong root element is named") {
  const auto t = parse_task(R"(<Action name="x"/>)", "x.xml");
  CHECK_FALSE(t);
  CHECK(t.diagnostics.str() == "x.xml:1: error: root element is <Action>, expected <Task>\n");
  const auto any = parse_document("<Banana/>", "b.xml");
  CHECK_FALSE(any);
  CHECK(any.diagnostics.items.at(0).message == "root element is <Banana>, expected <Task>, <Action>, <ELheader> or <Plan>");
  CHECK_FALSE(parse_document("<Task name='a'><Action filename='S.xml' order='0'/></Task><Task/>"));
  CHECK_FALSE(parse_document(""));
}

TEST_CASE("only an unclosed <Target> is recovered; other unclosed elements stay errors") {
  const auto recovered = parse_task("<Task name='t'>\n<Target id='4'>\n<Action filename='S.xml' order='0'/>\n</Task>");
  REQUIRE(recovered);
  CHECK(recovered.value->targets.size() == 1);
  CHECK(recovered.value->entries.size() == 1);
  const auto param = parse_task("<Task name='t'>\n<Parameter name='p'>\n<Action filename='S.xml' order='0'/>\n</Task>");
  CHECK_FALSE(param);
  CHECK(param.diagnostics.items.at(0).line == 4);
  CHECK(param.diagnostics.items.at(0).message == "malformed XML: </Task> does not close <Parameter> opened at line 2");
  // A Target that is closed after swallowing entries is well-formed: the entries are lost, and said so.
  const auto swallowed = parse_task("<Task name='t'>\n<Target id='4'>\n<Action filename='S.xml' order='0'/>\n</Target>\n</Task>");
  CHECK_FALSE(swallowed);
  CHECK(swallowed.diagnostics.str().find(":3: warning: unknown tag <Action> in <Target> (ignored)") != std::string::npos);
}

TEST_CASE("a tree from a failed parse is never used: past a few recovered <Target>s the file is malformed") {
  // 17 unclosed Targets, garbage and a second root: the recovery bound must not leave the partial tree.
  std::string many = "<Task name='t'>\n<Action filename='S.xml' order='0'/>\n";
  for (int i = 0; i < 17; ++i) many += "<Target id='" + std::to_string(i) + "'>\n";
  many += "</Task>\n<<garbage & <Task name='second'/>";
  const auto t = parse_task(many);
  CHECK_FALSE(t);
  const Diagnostic* et = first_error(t.diagnostics);
  REQUIRE(et);
  CHECK(et->message.rfind("malformed XML", 0) == 0);
  // A few unclosed Targets in an otherwise well-formed file are still recovered (the thesis needs one).
  std::string two = "<Task name='t'>\n<Target id='1'>\n<Target id='2'>\n<Action filename='S.xml' order='0'/>\n</Task>";
  const auto r = parse_task(two);
  INFO(r.diagnostics.str());
  CHECK(r);
  // Past the bound: refused, with the bound named.
  std::string five = "<Task name='t'>\n<Action filename='S.xml' order='0'/>\n";
  for (int i = 0; i < 5; ++i) {
    five += "<Target id='" + std::to_string(i) + "'>\n<Action filename='S.xml' order='" + std::to_string(i) + "'/>\n";
  }
  five += "</Task>";
  const auto f = parse_task(five);
  CHECK_FALSE(f);
  const Diagnostic* ef = first_error(f.diagnostics);
  REQUIRE(ef);
  CHECK(ef->message.find("unclosed <Target>") != std::string::npos);
}

TEST_CASE("RESPONSE needs what its command needs") {
  auto el = [](const std::string& response) {
    return parse_el("<ELheader threshold='1' exeFilename='k'>" + response + "</ELheader>");
  };
  CHECK(el("<RESPONSE command='pauseTask' taskID='3'/>"));
  CHECK(el("<RESPONSE command='setPriority' priority='0.7'/>"));
  CHECK_FALSE(el("<RESPONSE command='setPriority'/>"));
  CHECK_FALSE(el("<RESPONSE command='addTask'/>"));
  CHECK_FALSE(el("<RESPONSE command='AddAction' filename='S.xml'/>"));  // commands are case-sensitive
  CHECK_FALSE(el("<RESPONSE/>"));
}

TEST_CASE("hostile input gives an error, never a crash") {
  SUBCASE("10000 levels of nesting") {
    std::string deep = "<Task name='deep'>";
    for (int i = 0; i < 10000; ++i) deep += "<a>";
    for (int i = 0; i < 10000; ++i) deep += "</a>";
    deep += "</Task>";
    const auto t = parse_task(deep);
    CHECK_FALSE(t);  // unknown tag (warning) and no entries (error)
    // One valid entry first, so only the malformed XML can make it fail.
    std::string unclosed = "<Task name='deep'><Action filename='S.xml' order='0'/>";
    for (int i = 0; i < 10000; ++i) unclosed += "<Target id='1'>";
    const auto u = parse_task(unclosed);
    CHECK_FALSE(u);
    const Diagnostic* e = first_error(u.diagnostics);
    REQUIRE(e);
    CHECK(e->message.rfind("malformed XML", 0) == 0);
    std::string plan = "<Plan>";
    for (int i = 0; i < 10000; ++i) plan += "<SingleTask name='x' id='1'>";
    CHECK_FALSE(parse_plan(plan));
  }
  SUBCASE("a 10 MB attribute") {
    const std::string huge(10u * 1024u * 1024u, '7');
    const auto t = parse_task("<Task name='t' priority='" + huge + "x'><Action filename='S.xml' order='0'/></Task>");
    CHECK_FALSE(t);
    REQUIRE(first_error(t.diagnostics));
    CHECK(first_error(t.diagnostics)->message.size() < 200);  // the value is shortened in the message
    const auto big_name = parse_task("<Task name='" + huge + "'><Action filename='S.xml' order='0'/></Task>");
    CHECK(big_name);
  }
  SUBCASE("binary garbage") {
    std::mt19937 rng(42);
    for (int round = 0; round < 20; ++round) {
      std::string junk(4096, '\0');
      for (char& c : junk) c = static_cast<char>(rng() & 0xff);
      if (round % 2) junk = "<Task name='g'>" + junk;
      const auto d = parse_document(junk, "junk.bin");
      CHECK_FALSE(d);
      CHECK(d.diagnostics.has_errors());
      CHECK(d.diagnostics.items.size() <= 101);
    }
    const auto nul = parse_task(std::string("<Task name='t'><Action filename='S.xml' order='0'/></Task>\0junk", 63));
    CHECK_FALSE(nul);
    CHECK(nul.diagnostics.items.at(0).message == "not an XML text file: contains a NUL byte");
    const auto utf16 = parse_task(std::string("\xff\xfe<\0T\0", 6));
    CHECK(utf16.diagnostics.items.at(0).message == "UTF-16 files are not supported; save the file as UTF-8");
  }
  SUBCASE("a million unknown attributes are reported, but not a million times") {
    std::string many = "<Task name='t'";
    many.reserve(16u * 1000000u);
    for (int i = 0; i < 1000000; ++i) many += " a" + std::to_string(i) + "='1'";
    many += "><Action filename='S.xml' order='0'/></Task>";
    const auto t = parse_task(many);
    CHECK(t);  // warnings only
    CHECK(t.diagnostics.items.size() <= 101);
    CHECK(t.diagnostics.suppressed_warnings == 1000000 - Diagnostics::kMaxPerFile);
  }
}

TEST_CASE("the diagnostic cap works both ways: every kind is capped, and its notice is no error") {
  // 101 unknown attributes are warnings, so the file stays valid; the notice says more are not shown.
  std::string many = "<Task name='t'";
  for (int i = 0; i < 101; ++i) many += " a" + std::to_string(i) + "='1'";
  many += "><Action filename='Sleep.xml' order='0'/></Task>";
  const auto t = parse_task(many, "many.xml");
  INFO(t.diagnostics.str());
  CHECK(t);
  CHECK_FALSE(t.diagnostics.has_errors());
  CHECK(xml_test::count(t.diagnostics, Sev::Error) == 0);
  CHECK(t.diagnostics.items.size() == Diagnostics::kMaxPerFile + 1);
  CHECK(t.diagnostics.items.back().message.find("not shown") != std::string::npos);
  // A suppressed error still makes the file invalid.
  std::string then_error = many;
  then_error.replace(then_error.find("order='0'"), 9, "order='x'");
  CHECK_FALSE(parse_task(then_error));
  // Resolution errors are capped too: a Task naming 5000 missing Action files.
  std::string task = "<Task name='t'>";
  for (int i = 0; i < 5000; ++i) task += "<Action filename='Missing" + std::to_string(i) + ".xml' order='0'/>";
  task += "</Task>";
  auto big = parse_task(task, "big.xml");
  REQUIRE(big);
  Diagnostics d;
  resolve(*big.value, xml_test::library(), d);
  CHECK(d.has_errors());
  CHECK(d.items.size() <= Diagnostics::kMaxPerFile + 1);
  CHECK(d.suppressed_errors == 5000 - Diagnostics::kMaxPerFile);
}

TEST_CASE("files that cannot be read are errors naming the file") {
  const auto missing = load_task(xml_test::data("no_such_file.xml"));
  CHECK_FALSE(missing);
  CHECK(missing.diagnostics.items.at(0).str().find("no_such_file.xml: error: file not found") != std::string::npos);
  const auto dir = load_action(xml_test::data(""));
  CHECK_FALSE(dir);
}

TEST_CASE("a workTask node names <name>.xml in the workTask folders") {
  auto plan_with = [](const std::string& name) {
    return parse_plan("<Plan><SingleTask name='STARTSTATE' id='0'/>\n<SingleTask name='" + name +
                          "' category='workTask' id='1'/><SingleTask name='FINALSTATE' id='2'/><Connections>"
                          "<Connect From='0' To='1'/><Connect From='1' To='2'/></Connections></Plan>",
                      "p.xml");
  };
  Library lib;
  lib.worktask_dirs = {xml_test::data("")};
  const auto missing = plan_with("Sub");
  REQUIRE(missing);
  Diagnostics d1;
  check_worktasks(*missing.value, "p.xml", lib, d1);
  REQUIRE(d1.items.size() == 1);
  CHECK(d1.items[0].str().rfind("p.xml:2: error: workTask file \"Sub.xml\" not found in ", 0) == 0);
  const auto present = plan_with("plan_no_start");  // data/plan_no_start.xml exists
  REQUIRE(present);
  Diagnostics d2;
  check_worktasks(*present.value, "p.xml", lib, d2);
  CHECK(d2.items.empty());
  const auto hostile = plan_with("../../../etc/passwd");
  REQUIRE(hostile);
  Diagnostics d3;
  check_worktasks(*hostile.value, "p.xml", lib, d3);
  REQUIRE(d3.items.size() == 1);
  CHECK(d3.items[0].message.find("path traversal") != std::string::npos);
}
