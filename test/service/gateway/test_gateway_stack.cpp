// The gateway in front of real services: hal, the base pool and the gateway as processes over
// ipc:// (the pool) and HTTP on a free port (the gateway), started as `actionpool up` starts
// them. A Task started over REST runs in the pool; pausing, resuming and removing it over REST
// reach the pool; a mutation without the token changes nothing.
#include <doctest/doctest.h>
#include <httplib.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "service_stack.hpp"

using namespace actionpool;
using Json = nlohmann::json;

namespace {

std::pair<std::string, int> host_port(const std::string& url) {  // http://127.0.0.1:PORT
  const auto colon = url.rfind(':');
  return {url.substr(7, colon - 7), std::stoi(url.substr(colon + 1))};
}

template <class F>
bool eventually(F f, double seconds = 20) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return f();
}

Json tasks_of(httplib::Client& http) {
  auto r = http.Get("/api/v1/tasks?pool=base");
  REQUIRE(r);
  REQUIRE(r->status == 200);
  return Json::parse(r->body)["tasks"];
}

}  // namespace

TEST_CASE("a Task started over REST runs in the pool service; pause, resume and remove reach it") {
  test::ServiceStackOptions so;
  so.time_scale = 5.0;
  test::ServiceStack stack(test::shipped_robot("rolloottori"), so);
  stack.start("hal", ACTIONPOOL_BIN_DIR "/actionpool-hal");
  stack.start("pool.base", ACTIONPOOL_BIN_DIR "/actionpool-pool", {"--resource", "base"});
  const std::string token_file = (stack.dir() / "token").string();
  const std::string ready = stack.start("gateway", ACTIONPOOL_BIN_DIR "/actionpool-gateway", {"--token-file", token_file});
  // "ready gateway http://HOST:PORT"
  const std::string url = ready.substr(ready.rfind(' ') + 1);
  const auto [host, port] = host_port(url);
  std::ifstream tf(token_file);
  std::string token;
  std::getline(tf, token);
  REQUIRE(token.size() == 64);
  std::filesystem::perms p = std::filesystem::status(token_file).permissions();
  CHECK((p & (std::filesystem::perms::group_all | std::filesystem::perms::others_all)) == std::filesystem::perms::none);

  httplib::Client http(host, port);
  http.set_read_timeout(10, 0);
  const httplib::Headers auth = {{"Authorization", "Bearer " + token}};

  const std::size_t before = tasks_of(http).size();
  auto refused = http.Post("/api/v1/tasks", R"({"name":"sampleTask","pool":"base"})", "application/json");
  REQUIRE(refused);
  CHECK(refused->status == 401);
  CHECK(tasks_of(http).size() == before);  // nothing changed

  auto started = http.Post("/api/v1/tasks", auth, R"({"name":"sampleTask","pool":"base","priority":0.7})", "application/json");
  REQUIRE(started);
  INFO(started->body);
  REQUIRE(started->status == 201);
  const auto task = Json::parse(started->body)["task"].get<std::int64_t>();
  CHECK(task > 0);
  bool listed = false;
  for (const auto& t : tasks_of(http)) listed = listed || t["id"] == task;
  CHECK(listed);
  auto one = http.Get("/api/v1/tasks/" + std::to_string(task) + "?pool=base");
  REQUIRE(one);
  CHECK(one->status == 200);
  CHECK(Json::parse(one->body)["name"] == "sampleTask");

  auto paused = http.Post("/api/v1/tasks/" + std::to_string(task) + "/pause?pool=base", auth, "", "application/json");
  REQUIRE(paused);
  CHECK(paused->status == 200);
  CHECK(eventually([&] {
    auto r = http.Get("/api/v1/tasks/" + std::to_string(task) + "?pool=base");
    return r && r->status == 200 && Json::parse(r->body).value("status", std::string()) == "paused";
  }));
  auto resumed = http.Post("/api/v1/tasks/" + std::to_string(task) + "/resume?pool=base", auth, "", "application/json");
  REQUIRE(resumed);
  CHECK(resumed->status == 200);

  auto unknown = http.Delete("/api/v1/tasks/999999?pool=base", auth);
  REQUIRE(unknown);
  CHECK(unknown->status == 404);
  CHECK(unknown->get_header_value("Content-Type") == "application/problem+json");

  auto removed = http.Delete("/api/v1/tasks/" + std::to_string(task) + "?pool=base", auth);
  REQUIRE(removed);
  CHECK(removed->status == 200);
  CHECK(eventually([&] {
    for (const auto& t : tasks_of(http))
      if (t["id"] == task && t.value("status", std::string()) != "removed") return false;
    return true;
  }));

  auto pools = http.Get("/api/v1/pools");
  REQUIRE(pools);
  CHECK(pools->status == 200);
  CHECK(Json::parse(pools->body)["pools"][0]["reachable"] == true);
  auto health = http.Get("/healthz");
  REQUIRE(health);
  const Json h = Json::parse(health->body);
  CHECK(h["services"]["pool.base"]["alive"] == true);
  CHECK(h["services"]["hal"]["alive"] == true);
}
