// Library folders: file names are looked up inside them only (no absolute paths, no "..").
#include <doctest/doctest.h>

#include <fstream>

#include "temp_dir.hpp"
#include "xml_test_util.hpp"

using namespace actionpool::proto;

TEST_CASE("the shipped library has the thesis' folders") {
  const Library lib = xml_test::library();
  REQUIRE(lib.action_dirs.size() == 1);
  CHECK(lib.action_dirs[0] == xml_test::source_dir() / "tasks/actions");
  CHECK(lib.el_dirs[0] == xml_test::source_dir() / "tasks/els");
  CHECK(lib.task_dirs[0] == xml_test::source_dir() / "tasks/tasks");
  CHECK(lib.worktask_dirs[0] == xml_test::source_dir() / "tasks/worktasks");
  const auto sleep = lib.find(lib.action_dirs, "Sleep.xml");
  REQUIRE(sleep);
  CHECK(*sleep == xml_test::source_dir() / "tasks/actions/Sleep.xml");
  CHECK_FALSE(lib.find(lib.action_dirs, "NoSuch.xml"));
  CHECK_FALSE(lib.find(lib.el_dirs, "Sleep.xml"));  // Actions are not looked up among ELs
}

TEST_CASE("path traversal and absolute names are refused with a reason") {
  const Library lib = xml_test::library();
  for (const char* name : {"../actions/Sleep.xml", "../../../../etc/passwd", "x/../../Sleep.xml", "..", "/etc/passwd",
                           "/work/main/tasks/actions/Sleep.xml"}) {
    CAPTURE(name);
    CHECK_FALSE(lib.find(lib.action_dirs, name));
    REQUIRE(Library::refusal(name));
  }
  CHECK(Library::refusal("../x.xml")->find("path traversal") != std::string::npos);
  CHECK(Library::refusal("/etc/passwd")->find("absolute paths are not allowed") != std::string::npos);
  CHECK(Library::refusal(""));
  CHECK(Library::refusal(std::string_view("a\0b", 3)));
  CHECK_FALSE(Library::refusal("Sleep.xml"));
  CHECK_FALSE(Library::refusal("wall/TakeImage.xml"));  // subfolders are fine
  CHECK_FALSE(Library::refusal("a..b.xml"));            // only a ".." component is traversal
}

TEST_CASE("a Task naming an absolute Action path gets an error at the entry's line") {
  auto t = parse_task("<Task name='t'>\n\n<Action filename='/etc/passwd' order='0'/></Task>", "t.xml");
  REQUIRE(t);
  Diagnostics d;
  resolve(*t.value, xml_test::library(), d);
  REQUIRE(d.items.size() == 1);
  CHECK(d.items[0].str() ==
        "t.xml:3: error: Action file \"/etc/passwd\" refused: absolute paths are not allowed; name a file "
        "inside the library folders");
  CHECK_FALSE(t.value->entries[0].action);
}

TEST_CASE("a symbolic link out of the library is refused as traversal; one inside it may stay") {
  namespace fs = std::filesystem;
  const actionpool::test::TempDir scratch("symlinks");
  const fs::path& root = scratch.path();
  fs::create_directories(root / "lib/actions");
  fs::create_directories(root / "elsewhere");
  std::ofstream(root / "lib/actions/Inside.xml") << "<Action name='Inside'><Plan/></Action>";
  std::ofstream(root / "elsewhere/Outside.xml") << "<Action name='Outside'><Plan/></Action>";
  fs::create_symlink("Inside.xml", root / "lib/actions/Alias.xml");
  fs::create_symlink("/etc/passwd", root / "lib/actions/passwd.xml");
  fs::create_symlink("/proc/self/environ", root / "lib/actions/environ.xml");
  fs::create_symlink(root / "elsewhere", root / "lib/actions/tree");
  Library lib;
  lib.action_dirs = {root / "lib/actions"};
  CHECK(lib.find(lib.action_dirs, "Inside.xml"));
  CHECK(lib.find(lib.action_dirs, "Alias.xml"));
  CHECK_FALSE(lib.outside(lib.action_dirs, "Alias.xml"));
  for (const char* name : {"passwd.xml", "environ.xml", "tree/Outside.xml"}) {
    CAPTURE(name);
    CHECK_FALSE(lib.find(lib.action_dirs, name));
    CHECK(lib.outside(lib.action_dirs, name));
    auto t = parse_task(std::string("<Task name='t'>\n<Action filename='") + name + "' order='0'/></Task>", "t.xml");
    REQUIRE(t);
    Diagnostics d;
    resolve(*t.value, lib, d);
    REQUIRE(d.items.size() == 1);
    CHECK(d.items[0].line == 2);
    CHECK(d.items[0].message.find("refused: it is a symbolic link to") != std::string::npos);
    CHECK(d.items[0].message.find("(path traversal)") != std::string::npos);
  }
}
