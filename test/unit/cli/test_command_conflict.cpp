// Two subcommands with the same name (two cmd_*.cpp files disagreeing): the command refuses to
// guess. A separate executable, because the conflict stays registered for the process.
#include <doctest/doctest.h>

#include <sstream>

#include "actionpool/cli/command.hpp"

using namespace actionpool::cli;

namespace {
int first(std::span<const std::string>, std::ostream&, std::ostream&) { return 10; }
int second(std::span<const std::string>, std::ostream&, std::ostream&) { return 20; }
const Registrar a{{"twin", "first", "", &first}};
const Registrar b{{"twin", "second", "", &second}};
const Registrar c{{"help", "shadows the built-in", "", &second}};
}  // namespace

TEST_CASE("a second registration under a taken name is refused and reported") {
  CHECK(Registry::conflicts() == std::vector<std::string>{"twin", "help"});
  std::ostringstream out, err;
  const std::vector<std::string> args{"twin"};
  CHECK(dispatch(args, out, err) == kExitFailure);
  CHECK(err.str().find("subcommand 'twin' is registered twice") != std::string::npos);
  CHECK(out.str().empty());
}
