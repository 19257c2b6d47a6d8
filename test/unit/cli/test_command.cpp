// The subcommand registry and dispatcher behind `actionpool <sub> args...`.
#include <doctest/doctest.h>

#include <sstream>
#include <stdexcept>

#include "actionpool/cli/command.hpp"

using namespace actionpool::cli;

namespace {

std::vector<std::string> last_args;

int echo(std::span<const std::string> args, std::ostream& out, std::ostream&) {
  last_args.assign(args.begin(), args.end());
  out << "echoed " << args.size() << "\n";
  return args.empty() ? 0 : 3;
}
int boom(std::span<const std::string>, std::ostream&, std::ostream&) { throw std::runtime_error("kaputt"); }

const Registrar echo_registrar{{"test-echo", "echo the arguments (test)", "usage: actionpool test-echo ARG...", &echo}};
const Registrar boom_registrar{{"test-boom", "throw (test)", "usage: actionpool test-boom", &boom}};

struct Run {
  int code;
  std::string out, err;
};
Run run(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int code = dispatch(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace

TEST_CASE("registered subcommands are found and get the arguments after their name") {
  REQUIRE(Registry::find("test-echo"));
  CHECK_FALSE(Registry::find("nope"));
  const Run r = run({"test-echo", "a", "--b", "c d"});
  CHECK(r.code == 3);  // the subcommand's exit code is passed through
  CHECK(last_args == std::vector<std::string>{"a", "--b", "c d"});
  CHECK(run({"test-echo"}).code == 0);
}

TEST_CASE("help lists every registered subcommand, sorted") {
  const Run r = run({"help"});
  CHECK(r.code == kExitOk);
  const auto boom_at = r.out.find("test-boom");
  const auto echo_at = r.out.find("test-echo");
  REQUIRE(boom_at != std::string::npos);
  REQUIRE(echo_at != std::string::npos);
  CHECK(boom_at < echo_at);
  CHECK(r.out.find("echo the arguments (test)") != std::string::npos);
  CHECK(run({"--help"}).code == kExitOk);
  const Run usage = run({"help", "test-echo"});
  CHECK(usage.code == kExitOk);
  CHECK(usage.out == "usage: actionpool test-echo ARG...\n");
  CHECK(run({"test-echo", "--help"}).out == "usage: actionpool test-echo ARG...\n");
}

TEST_CASE("no subcommand or an unknown one is a usage error (exit 2)") {
  const Run none = run({});
  CHECK(none.code == kExitUsage);
  CHECK(none.err.find("usage: actionpool <subcommand>") != std::string::npos);
  const Run unknown = run({"frobnicate", "x"});
  CHECK(unknown.code == kExitUsage);
  CHECK(unknown.err.find("actionpool: unknown subcommand 'frobnicate'") == 0);
  CHECK(unknown.err.find("test-echo") != std::string::npos);  // and the list of known ones
  CHECK(run({"help", "frobnicate"}).code == kExitUsage);
}

TEST_CASE("an exception in a subcommand is reported, not a crash") {
  const Run r = run({"test-boom"});
  CHECK(r.code == kExitFailure);
  CHECK(r.err == "actionpool test-boom: internal error: kaputt\n");
}
