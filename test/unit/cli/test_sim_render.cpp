// `actionpool sim render`: numbers on the command line are checked (NaN and inf are usage errors),
// and a world the loader accepts renders in bounded memory.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = ACTIONPOOL_SOURCE_DIR;

int run_binary(const std::string& args) {
  const std::string command = std::string("\"") + ACTIONPOOL_CLI_BINARY + "\" " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

}  // namespace

TEST_CASE("sim render refuses NaN and infinite --width and --time with a usage error") {
  const actionpool::test::TempDir dir("render");
  const std::string world = "--world \"" + (kSource / "tasks/worlds/mary_lab.xml").string() + "\"";
  const std::string out = " --out \"" + (dir / "map.png").string() + "\"";
  for (const char* bad : {"--width nan", "--width NaN", "--width inf", "--width -inf", "--width 99", "--width 8001",
                          "--time nan", "--time inf", "--time -inf", "--time 1x"}) {
    CAPTURE(bad);
    CHECK(run_binary("sim render " + world + " " + bad + out) == 2);
    CHECK_FALSE(fs::exists(dir / "map.png"));
  }
  CHECK(run_binary("sim render " + world + " --width 400 --time 3" + out) == 0);
  CHECK(fs::is_regular_file(dir / "map.png"));
}

TEST_CASE("sim render: a 1 mm wide building and a 1 m x 10 km one render in bounded memory") {
  const actionpool::test::TempDir dir("render-extent");
  for (const char* walls : {R"(<Wall x1="0" y1="0" x2="0.001" y2="0"/><Wall x1="0.001" y1="0" x2="0.001" y2="2"/>)",
                            R"(<Wall x1="0" y1="0" x2="1" y2="0"/><Wall x1="1" y1="0" x2="1" y2="10000"/>)"}) {
    CAPTURE(walls);
    std::ofstream(dir / "w.xml") << "<World name=\"thin\"><Walls>" << walls << "</Walls></World>\n";
    fs::remove(dir / "map.png");
    CHECK(run_binary("sim render --world \"" + (dir / "w.xml").string() + "\" --out \"" + (dir / "map.png").string() +
                     "\"") == 0);
    CHECK(fs::is_regular_file(dir / "map.png"));
  }
}
