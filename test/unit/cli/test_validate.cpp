// `actionpool validate`: the library function, and the real binary's exit codes.
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "actionpool/cli/command.hpp"
#include "actionpool/cli/validate.hpp"

using namespace actionpool;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = ACTIONPOOL_SOURCE_DIR;
fs::path data(const char* name) { return kSource / "test/unit/proto/data" / name; }

struct Result {
  int code;
  std::vector<std::string> lines;
};
Result validate(std::vector<fs::path> files, const proto::Library& library) {
  std::ostringstream out;
  const int code = cli::validate_files(files, library, out);
  Result r{code, {}};
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) r.lines.push_back(line);
  return r;
}

// A scratch task library, removed at the end of the test.
struct TempLibrary {
  fs::path root;
  TempLibrary() {
    std::random_device rd;
    root = fs::temp_directory_path() / ("actionpool-cli-test-" + std::to_string(rd()));
    for (const char* d : {"tasks/actions", "tasks/els", "tasks/tasks", "tasks/worktasks"}) {
      fs::create_directories(root / d);
    }
  }
  ~TempLibrary() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  fs::path write(const std::string& relative, const std::string& text) const {
    std::ofstream(root / relative) << text;
    return root / relative;
  }
};

// A valid Action file: the shipped Sleep.xml.
std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}
std::string valid_action() { return read_text(kSource / "tasks/actions/Sleep.xml"); }

int run_binary(const std::string& args) {
  const std::string command = std::string("\"") + ACTIONPOOL_CLI_BINARY + "\" " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

}  // namespace

TEST_CASE("the shipped files are valid; warnings do not make them invalid") {
  const Result r = validate({kSource / "tasks/tasks/sampleTask.xml", kSource / "tasks/actions/Template.xml",
                             kSource / "tasks/actions/Sleep.xml", kSource / "tasks/els/ELtest.xml"},
                            proto::Library::shipped(kSource));
  CHECK(r.code == cli::kExitOk);
  REQUIRE(r.lines.size() == 3);
  CHECK(r.lines[0].find("sampleTask.xml:5: warning: <Target> is not closed") != std::string::npos);
  CHECK(r.lines[1].find("Template.xml:6: warning: unknown attribute 'comment' of <ADD>") != std::string::npos);
  CHECK(r.lines[2] == "4 files checked: 4 valid, 0 invalid (0 errors, 2 warnings)");
}

TEST_CASE("every file shipped in the library folders is valid (folders stand for their *.xml)") {
  std::ostringstream out;
  const std::vector<fs::path> folders{kSource / "tasks/tasks", kSource / "tasks/actions", kSource / "tasks/els",
                                      kSource / "tasks/worktasks"};
  const int code = cli::validate_files(folders, proto::Library::shipped(kSource), out);
  INFO(out.str());
  CHECK(code == cli::kExitOk);
  std::size_t xml_files = 0;
  for (const auto& folder : folders) {
    if (!fs::is_directory(folder)) continue;
    for (const auto& e : fs::recursive_directory_iterator(folder)) xml_files += e.path().extension() == ".xml";
  }
  REQUIRE(xml_files >= 4);
  const std::string n = std::to_string(xml_files);
  CHECK(out.str().find("\n" + n + " files checked: " + n + " valid, 0 invalid (0 errors,") != std::string::npos);
}

TEST_CASE("an invalid file makes the run fail, with file:line: error: lines") {
  const Result r = validate({data("bad_order.xml"), kSource / "tasks/actions/Sleep.xml", data("plan_no_start.xml")},
                            proto::Library::shipped(kSource));
  CHECK(r.code == cli::kExitFailure);
  REQUIRE(r.lines.size() == 3);
  CHECK(r.lines[0] == data("bad_order.xml").string() +
                          ":6: error: attribute 'order' of <Action> must be an integer, got \"x\"");
  CHECK(r.lines[1] == data("plan_no_start.xml").string() + ":3: error: aPlan has no STARTSTATE node");
  CHECK(r.lines[2] == "3 files checked: 1 valid, 2 invalid (2 errors, 0 warnings)");
}

TEST_CASE("a Task is invalid when an Action it names is; the Action's problem is printed once") {
  TempLibrary lib;
  lib.write("tasks/actions/Broken.xml", "<Action name=\"Broken\" lambda=\"7\"><Plan/></Action>\n");
  const auto t1 = lib.write("tasks/tasks/One.xml", "<Task name=\"One\"><Action filename=\"Broken.xml\" order=\"0\"/></Task>");
  const auto t2 = lib.write("tasks/tasks/Two.xml", "<Task name=\"Two\">\n<Action filename=\"Broken.xml\" order=\"0\"/></Task>");
  const auto library = cli::library_in(lib.root);
  REQUIRE(library);
  const Result r = validate({t1, t2}, *library);
  CHECK(r.code == cli::kExitFailure);
  int lambda_lines = 0;
  for (const auto& line : r.lines) lambda_lines += line.find("attribute 'lambda' of <Action>") != std::string::npos;
  CHECK(lambda_lines == 1);
  bool two_blamed = false;
  for (const auto& line : r.lines) {
    two_blamed |= line.rfind(t2.string() + ":2: error: Action file \"Broken.xml\"", 0) == 0;
  }
  CHECK(two_blamed);
  CHECK(r.lines.back().rfind("2 files checked: 0 valid, 2 invalid", 0) == 0);
}

namespace {

// One-node aPlan: START -> node -> FINAL, the node's XML given (line 4 of the Action file).
std::string action_xml(const std::string& name, const std::string& node, const std::string& plan_params = "",
                       const std::string& els = "") {
  return "<Action name=\"" + name + "\" objectID=\"1\">\n" + els +
         "<Plan>" + plan_params + "\n"
         "<SingleTask name=\"STARTSTATE\" category=\"FlowControl\" id=\"0\"/>\n" +
         node + "\n"
         "<SingleTask name=\"FINALSTATE\" category=\"FlowControl\" id=\"2\"/>\n"
         "<Connections><Connect From=\"0\" To=\"1\"/><Connect From=\"1\" To=\"2\"/></Connections>\n"
         "</Plan></Action>\n";
}

bool has_line(const Result& r, const std::string& prefix, const std::string& text) {
  for (const auto& line : r.lines)
    if (line.rfind(prefix, 0) == 0 && line.find(text) != std::string::npos) return true;
  return false;
}

std::string all(const Result& r) {
  std::string out;
  for (const auto& line : r.lines) out += line + "\n";
  return out;
}

}  // namespace

TEST_CASE("validate refuses what the engine refuses: unknown uTask, recursive workTask, negative sleepTime") {
  TempLibrary lib;
  const auto library = cli::library_in(lib.root);
  REQUIRE(library);
  SUBCASE("an unknown uTask, at its node's line") {
    const auto a = lib.write("tasks/actions/A.xml",
                             action_xml("A", "<SingleTask name=\"PS_uTaskNoSuch\" category=\"PS\" id=\"1\"/>"));
    const Result r = validate({a}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, a.string() + ":4: error: ", "node 1 (PS_uTaskNoSuch): unknown uTask"));
  }
  SUBCASE("a workTask that calls itself") {
    lib.write("tasks/worktasks/Loop.xml",
              "<Plan>\n<SingleTask name=\"STARTSTATE\" category=\"FlowControl\" id=\"0\"/>\n"
              "<SingleTask name=\"Loop\" category=\"WorkTask\" id=\"1\"/>\n"
              "<SingleTask name=\"FINALSTATE\" category=\"FlowControl\" id=\"2\"/>\n"
              "<Connections><Connect From=\"0\" To=\"1\"/><Connect From=\"1\" To=\"2\"/></Connections>\n</Plan>\n");
    const auto a = lib.write("tasks/actions/A.xml", action_xml("A", "<SingleTask name=\"Loop\" category=\"WorkTask\" id=\"1\"/>"));
    const Result r = validate({a}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, a.string() + ":4: error: ", "workTask recursion Loop > Loop"));
    // The workTask file itself too.
    const Result w = validate({lib.root / "tasks/worktasks/Loop.xml"}, *library);
    INFO(all(w));
    CHECK(w.code == cli::kExitFailure);
  }
  SUBCASE("a negative sleepTime: literal, plan Parameter, Task override") {
    const auto a = lib.write(
        "tasks/actions/A.xml",
        action_xml("A", "<SingleTask name=\"PS_uTaskSleep\" category=\"PS\" id=\"1\"><Parameter type=\"Double\" value=\"-1\" name=\"sleepTime\"/></SingleTask>"));
    Result r = validate({a}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, a.string() + ":4: error: ", "parameter sleepTime: '-1', below the least value 0 it takes"));
    const auto b = lib.write(
        "tasks/actions/B.xml",
        action_xml("B", "<SingleTask name=\"PS_uTaskSleep\" category=\"PS\" id=\"1\"><Parameter type=\"Double\" value=\"var_t\" name=\"sleepTime\"/></SingleTask>",
                   "<Parameter type=\"Double\" value=\"-2\" name=\"var_t\"/>"));
    r = validate({b}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, b.string() + ":4: error: ", "plan variable var_t is '-2', below the least value 0"));
    const auto t = lib.write("tasks/tasks/T.xml",
                             "<Task name=\"T\">\n<Action filename=\"Sleep.xml\" order=\"0\">\n"
                             "<Parameter type=\"Double\" value=\"-5\" name=\"var_sleepTime\"/></Action></Task>\n");
    std::ifstream shipped(kSource / "tasks/actions/Sleep.xml");
    std::stringstream text;
    text << shipped.rdbuf();
    lib.write("tasks/actions/Sleep.xml", text.str());
    r = validate({t, lib.root / "tasks/actions/Sleep.xml"}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, (lib.root / "tasks/actions/Sleep.xml").string() + ":13: error: ",
                   "plan variable var_sleepTime is '-5', below the least value 0"));
    CHECK(r.lines.back() == "2 files checked: 1 valid, 1 invalid (1 error, 0 warnings)");
  }
}

TEST_CASE("validate refuses what the engine refuses: overrides, duplicate Targets and EL_IDs, negative order") {
  TempLibrary lib;
  const auto library = cli::library_in(lib.root);
  REQUIRE(library);
  std::ifstream shipped(kSource / "tasks/actions/Sleep.xml");
  std::stringstream text;
  text << shipped.rdbuf();
  lib.write("tasks/actions/Sleep.xml", text.str());
  SUBCASE("an override of a plan variable that does not exist") {
    const auto t = lib.write("tasks/tasks/T.xml",
                             "<Task name=\"T\">\n<Action filename=\"Sleep.xml\" order=\"0\">\n"
                             "<Parameter type=\"Double\" value=\"2\" name=\"var_sleeptime\"/></Action></Task>\n");
    const Result r = validate({t}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, t.string() + ":3: error: ", "<Parameter> 'var_sleeptime' overrides no plan variable of Action Sleep"));
  }
  SUBCASE("two Targets with one id") {
    const auto t = lib.write("tasks/tasks/T.xml",
                             "<Task name=\"T\">\n<Target id=\"7\" name=\"a\"/>\n<Target id=\"7\" name=\"b\"/>\n"
                             "<Action filename=\"Sleep.xml\" order=\"0\"/></Task>\n");
    const Result r = validate({t}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, t.string() + ":3: error: ", "<Target> id 7 is given twice (first at line 2)"));
  }
  SUBCASE("a negative order") {
    const auto t = lib.write("tasks/tasks/T.xml", "<Task name=\"T\">\n<Action filename=\"Sleep.xml\" order=\"-1\"/></Task>\n");
    const Result r = validate({t}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, t.string() + ":2: error: ", "order -1 of <Action> is negative"));
  }
  SUBCASE("one EL_ID added twice by an ELstart") {
    lib.write("tasks/els/E.xml", "<ELheader threshold=\"1\" exeFilename=\"test_EL\"/>\n");
    const auto a = lib.write(
        "tasks/actions/A.xml",
        action_xml("A", "<SingleTask name=\"PS_uTaskSleep\" category=\"PS\" id=\"1\"><Parameter type=\"Double\" value=\"1\" name=\"sleepTime\"/></SingleTask>",
                   "", "<ELstart><ADD EL_ID=\"3\" filename=\"E.xml\"/>\n<ADD EL_ID=\"3\" filename=\"E.xml\"/></ELstart>\n"));
    const Result r = validate({a}, *library);
    INFO(all(r));
    CHECK(r.code == cli::kExitFailure);
    CHECK(has_line(r, a.string() + ":3: error: ", "ELstart adds EL_ID 3 twice (first at line 2)"));
  }
}

TEST_CASE("the library is found in a checkout or a tasks folder, and above a start folder") {
  TempLibrary lib;
  REQUIRE(cli::library_in(lib.root));
  CHECK(cli::library_in(lib.root)->action_dirs.at(0) == lib.root / "tasks/actions");
  REQUIRE(cli::library_in(lib.root / "tasks"));
  CHECK(cli::library_in(lib.root / "tasks")->el_dirs.at(0) == lib.root / "tasks/els");
  CHECK_FALSE(cli::library_in(lib.root / "tasks/els"));
  fs::create_directories(lib.root / "build/deep/er");
  const auto found = cli::find_library({lib.root / "build/deep/er"});
  REQUIRE(found);
  CHECK(found->action_dirs.at(0) == lib.root / "tasks/actions");
  CHECK_FALSE(cli::find_library({fs::path("/proc/self")}));
}

TEST_CASE("the actionpool binary: exit 0 valid, 1 invalid, 2 usage error") {
  CHECK(run_binary("validate \"" + (kSource / "tasks/tasks/sampleTask.xml").string() + "\"") == 0);
  CHECK(run_binary("validate \"" + data("bad_order.xml").string() + "\"") == 1);
  CHECK(run_binary("validate --library \"" + kSource.string() + "\" \"" + data("malformed.xml").string() + "\"") == 1);
  CHECK(run_binary("validate") == 2);
  CHECK(run_binary("validate --no-such-option x.xml") == 2);
  CHECK(run_binary("validate --library /nonexistent x.xml") == 2);
  CHECK(run_binary("no-such-subcommand") == 2);
  CHECK(run_binary("help") == 0);
}

TEST_CASE("the diagnostic cap: 2000 missing Action files print about a hundred lines; 101 warnings stay valid") {
  TempLibrary lib;
  std::string task = "<Task name=\"Many\">\n";
  for (int i = 0; i < 2000; ++i) task += "<Action filename=\"Missing" + std::to_string(i) + ".xml\" order=\"0\"/>\n";
  const auto many = lib.write("tasks/tasks/Many.xml", task + "</Task>\n");
  std::string attrs = "<Task name=\"Attrs\"";
  for (int i = 0; i < 101; ++i) attrs += " a" + std::to_string(i) + "=\"1\"";
  const auto warned = lib.write("tasks/tasks/Attrs.xml", attrs + "><Action filename=\"A.xml\" order=\"0\"/></Task>\n");
  lib.write("tasks/actions/A.xml", valid_action());
  const auto library = cli::library_in(lib.root);
  REQUIRE(library);
  const Result r = validate({many}, *library);
  CHECK(r.code == cli::kExitFailure);
  CHECK(r.lines.size() <= proto::Diagnostics::kMaxPerFile + 2);
  CHECK(r.lines.back() == "1 file checked: 0 valid, 1 invalid (2000 errors, 0 warnings)");
  const Result w = validate({warned}, *library);
  INFO(w.lines.back());
  CHECK(w.code == cli::kExitOk);
  CHECK(w.lines.back() == "1 file checked: 1 valid, 0 invalid (0 errors, 101 warnings)");
}

TEST_CASE("a folder walk reports what it could not read, goes on, and fails") {
  // Permissions do not bind root: the binary then runs as nobody (setpriv), which they do bind.
  TempLibrary lib;
  fs::permissions(lib.root, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                fs::perms::others_read | fs::perms::others_exec);
  lib.write("tasks/actions/A.xml", valid_action());
  lib.write("tasks/tasks/Good.xml", "<Task name=\"Good\"><Action filename=\"A.xml\" order=\"0\"/></Task>\n");
  fs::create_directories(lib.root / "tasks/tasks/closed");
  lib.write("tasks/tasks/closed/Hidden.xml", "<Task name=\"Hidden\"/>\n");
  const auto secret = lib.write("tasks/tasks/Secret.xml", "<Task name=\"S\"><Action filename=\"A.xml\" order=\"0\"/></Task>\n");
  fs::permissions(lib.root / "tasks/tasks/closed", fs::perms::none);
  fs::permissions(secret, fs::perms::none);
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const fs::path log = lib.root / "out.txt";
  const std::string command = as_user + "\"" + ACTIONPOOL_CLI_BINARY + "\" validate --library \"" + lib.root.string() +
                              "\" \"" + (lib.root / "tasks/tasks").string() + "\" >\"" + log.string() + "\" 2>&1";
  const int status = std::system(command.c_str());
  fs::permissions(lib.root / "tasks/tasks/closed", fs::perms::owner_all);
  REQUIRE(WIFEXITED(status));
  const std::string text = read_text(log);
  INFO(text);
  CHECK(WEXITSTATUS(status) == cli::kExitFailure);
  CHECK(text.find((lib.root / "tasks/tasks/closed").string() + ": error: cannot read folder: Permission denied") !=
        std::string::npos);
  CHECK(text.find(secret.string() + ": error: cannot read file: Permission denied") != std::string::npos);
  CHECK(text.find("file not found") == std::string::npos);
  CHECK(text.find("2 files checked: 1 valid, 1 invalid (2 errors, 0 warnings); 1 entry not read") != std::string::npos);
}

TEST_CASE("a folder walk refuses a linked file whose real path is outside the folder") {
  TempLibrary lib;
  lib.write("tasks/actions/A.xml", valid_action());
  fs::create_symlink("/etc/passwd", lib.root / "tasks/actions/passwd.xml");
  fs::create_symlink("A.xml", lib.root / "tasks/actions/Alias.xml");
  const auto library = cli::library_in(lib.root);
  REQUIRE(library);
  const Result r = validate({lib.root / "tasks/actions"}, *library);
  CHECK(r.code == cli::kExitFailure);
  REQUIRE(r.lines.size() == 2);
  CHECK(r.lines[0] == (lib.root / "tasks/actions/passwd.xml").string() +
                          ": error: refused: it is a symbolic link to \"/etc/passwd\", outside " +
                          (lib.root / "tasks/actions").string() + " (path traversal)");
  CHECK(r.lines[1] == "2 files checked: 2 valid, 0 invalid (1 error, 0 warnings); 1 entry not read");
}
