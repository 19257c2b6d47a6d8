// The command-line client against a running stack (`actionpool up` with the stand-in services,
// whose pools and listener answer like the real ones, test/support/launcher/fake_pool.hpp): it
// finds the stack from the state file, prints tables and --json, exits 0 / 1 (refused) / 2
// (usage or unreachable), says in one line which endpoint did not answer, and tails events.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "up_fixture.hpp"

using namespace actionpool;
namespace fs = std::filesystem;
using test::run_command;

namespace {

struct Stack {
  test::Up up;
  std::vector<std::pair<std::string, std::string>> env;
  Stack() {
    up.start();
    REQUIRE(up.expect("all 6 services up"));
    env = {{"ACTIONPOOL_RUN_DIR", up.run.string()}};
  }
  test::CommandResult cli(const std::vector<std::string>& args) {
    auto r = run_command(ACTIONPOOL_CLI_BINARY, args, env);
    MESSAGE("actionpool " << [&] { std::string s; for (auto& a : args) s += a + " "; return s; }() << "-> " << r.status
                          << "\n" << r.out << r.err);
    return r;
  }
};

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("cli: tasks and pools against the stack up started, found without options") {
  Stack s;
  auto pools = s.cli({"pools"});
  CHECK(pools.status == 0);
  CHECK(pools.out.find("POOL") == 0);
  CHECK(pools.out.find("base ") != std::string::npos);
  CHECK(pools.out.find("ptu ") != std::string::npos);
  CHECK(pools.out.find("running") != std::string::npos);

  auto start = s.cli({"tasks", "start", "patrol", "--priority", "3", "--param", "speed=0.4", "--target", "cup=12"});
  CHECK(start.status == 0);
  CHECK(start.out == "started Task 1 (patrol) in pool base\n");
  auto list = s.cli({"tasks", "list"});
  CHECK(list.status == 0);
  CHECK(list.out.find("patrol") != std::string::npos);
  CHECK(lines(list.out) == 2);  // header + one Task

  auto json = s.cli({"tasks", "list", "--json"});
  REQUIRE(json.status == 0);
  auto j = nlohmann::json::parse(json.out);
  REQUIRE(j["tasks"].size() == 1);
  CHECK(j["tasks"][0]["name"] == "patrol");
  CHECK(j["tasks"][0]["pool"] == "base");
  CHECK(j["tasks"][0]["priority"] == 3.0);

  CHECK(s.cli({"tasks", "pause", "1"}).status == 0);
  auto shown = s.cli({"tasks", "show", "1", "--json"});
  REQUIRE(shown.status == 0);
  CHECK(nlohmann::json::parse(shown.out)["status"] == "paused");
  CHECK(s.cli({"tasks", "resume", "1"}).status == 0);
  CHECK(s.cli({"pools", "pause", "base"}).status == 0);
  auto paused = s.cli({"pools", "--json"});
  REQUIRE(paused.status == 0);
  CHECK(nlohmann::json::parse(paused.out)["pools"][0]["paused"] == true);
  CHECK(s.cli({"pools", "policy", "base", "roulette"}).status == 0);

  auto removed = s.cli({"tasks", "remove", "1"});
  CHECK(removed.status == 0);
  CHECK(removed.out == "removed Task 1 in pool base\n");
  CHECK(s.cli({"tasks", "list"}).out.find("no Tasks") == 0);
}

TEST_CASE("cli: refusals exit 1 with the service's message, usage errors exit 2") {
  Stack s;
  auto unknown = s.cli({"tasks", "start", "nope"});
  CHECK(unknown.status == 1);
  CHECK(unknown.out.empty());
  CHECK(unknown.err.find("no Task file 'nope'") != std::string::npos);
  CHECK(unknown.err.find("(not_found)") != std::string::npos);
  CHECK(lines(unknown.err) == 1);
  auto gone = s.cli({"tasks", "remove", "7"});
  CHECK(gone.status == 1);
  auto json = s.cli({"tasks", "remove", "7", "--json"});
  CHECK(json.status == 1);
  CHECK(nlohmann::json::parse(json.err)["error"]["code"] == "not_found");
  // A policy the wire does not know is refused by the pool's decoder: bad_request, exit 1.
  auto policy = s.cli({"pools", "policy", "base", "fastest"});
  CHECK(policy.status == 1);
  CHECK(policy.err.find("/body/policy") != std::string::npos);

  CHECK(s.cli({"tasks", "frobnicate"}).status == 2);
  CHECK(s.cli({"tasks", "start"}).status == 2);
  CHECK(s.cli({"tasks", "pause", "x"}).status == 2);
  CHECK(s.cli({"tasks", "start", "patrol", "--param", "novalue"}).status == 2);
  CHECK(s.cli({"tasks"}).status == 2);
  CHECK(s.cli({"tasks", "--help"}).status == 0);
}

TEST_CASE("cli: listeners shows the ELs with value and threshold; events tails the pools' events") {
  Stack s;
  auto els = s.cli({"listeners"});
  CHECK(els.status == 0);
  CHECK(els.out.find("base/1/1") != std::string::npos);
  CHECK(els.out.find("human_too_close") != std::string::npos);
  CHECK(els.out.find("2.25") != std::string::npos);
  CHECK(els.out.find("1.5") != std::string::npos);

  // The tail joins late (PUB/SUB): keep starting Tasks until it has printed what it was asked for.
  test::ChildProcess tail(ACTIONPOOL_CLI_BINARY, {"events", "--stream", "pool.base", "--count", "2", "--for", "20"}, s.env);
  std::vector<std::string> got;
  for (int i = 0; i < 200 && got.size() < 2; ++i) {
    (void)s.cli({"tasks", "start", "patrol"});
    while (got.size() < 2) {
      auto l = tail.read_line(0.1);
      if (!l) break;
      got.push_back(*l);
    }
  }
  REQUIRE(got.size() == 2);
  CHECK(got[0].find("pool.base  pool.task_added  task ") != std::string::npos);
  CHECK(got[0].find("patrol") != std::string::npos);
  auto st = tail.wait(5);
  REQUIRE(st.has_value());
  CHECK(WEXITSTATUS(*st) == 0);
}

TEST_CASE("cli: nothing answering is one actionable line naming the endpoint, exit 2") {
  const fs::path dir = test::make_temp_dir();
  const std::string nowhere = "ipc://" + (dir / "nobody.req").string();
  auto r = run_command(ACTIONPOOL_CLI_BINARY, {"pools", "--endpoint", nowhere});
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK(r.err == "actionpool: no pool answered at " + nowhere + " within 1 s — is `actionpool up` running?\n");
  // No stack up: the state file is missing, and the message says what to do.
  auto none = run_command(ACTIONPOOL_CLI_BINARY, {"tasks", "list"}, {{"ACTIONPOOL_RUN_DIR", (dir / "run").string()}});
  CHECK(none.status == 2);
  CHECK(lines(none.err) == 1);
  CHECK(none.err.find("no stack is up") != std::string::npos);
  CHECK(none.err.find("is `actionpool up` running?") != std::string::npos);
  auto world = run_command(ACTIONPOOL_CLI_BINARY, {"world", "list", "--endpoint", nowhere, "--timeout", "0.3"});
  CHECK(world.status == 2);
  CHECK(world.err.find("no world model answered at " + nowhere + " within 0.3 s") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("up --task: the Task is started once every service is up, then what to try is printed") {
  test::Up up;
  up.launcher = up.start_launcher({"--task", "patrol", "--task", "nope@ptu", "--task", "patrol@arm"});
  REQUIRE(up.expect("all 6 services up"));
  REQUIRE(up.expect("try, in another terminal:"));
  auto has = [&](const std::string& text) {
    return std::any_of(up.lines.begin(), up.lines.end(), [&](const std::string& l) { return l.find(text) != std::string::npos; });
  };
  CHECK(has("task        started Task 1 (patrol) in pool base"));
  CHECK(has("task        nope in pool ptu refused: no Task file 'nope'"));
  CHECK(has("task        patrol: the robot has no pool 'arm'"));
  REQUIRE(up.expect("Ctrl-C stops the robot."));
  CHECK(has("actionpool tasks list"));
  auto r = run_command(ACTIONPOOL_CLI_BINARY, {"tasks", "list", "--json"}, {{"ACTIONPOOL_RUN_DIR", up.run.string()}});
  REQUIRE(r.status == 0);
  CHECK(nlohmann::json::parse(r.out)["tasks"].size() == 1);
}
