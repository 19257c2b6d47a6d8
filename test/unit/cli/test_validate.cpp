// `actionpool validate`: the library function, and the real binary's exit codes.
#include <doctest/doctest.h>

#include <sys/wait.h>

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
