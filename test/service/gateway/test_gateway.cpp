// The REST gateway over real HTTP on an ephemeral port, with real ZeroMQ nodes where a service
// is needed (heartbeats, the event stream). Door checks (token, body size, rate, malformed
// input), the task library, problem responses, SSE resumption and fan-out, /healthz, /metrics,
// and the OpenAPI document against the routes the gateway serves.
#include <doctest/doctest.h>
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "actionpool/gateway/gateway.hpp"
#include "actionpool/runtime/node.hpp"

using namespace actionpool;
using Json = nlohmann::json;

namespace {

std::string source(const std::string& rel) { return std::string(ACTIONPOOL_SOURCE_DIR) + "/" + rel; }

proto::RobotConfig robot_with(const std::string& pool_requests, const std::string& pool_events) {
  auto loaded = proto::load_robot_config(source("tasks/robots/rolloottori.xml"));
  REQUIRE(loaded);
  proto::RobotConfig robot = *loaded.value;
  robot.resources.resize(1);
  robot.resources[0].endpoint = pool_requests;
  robot.resources[0].events = pool_events;
  robot.services.clear();  // only the pool: the other services are not running in these tests
  robot.service_events.clear();
  return robot;
}

struct Fixture {
  std::unique_ptr<gateway::Gateway> gw;
  std::unique_ptr<httplib::Client> http;
  explicit Fixture(gateway::GatewayOptions o) {
    o.port = 0;
    auto started = gateway::Gateway::start(std::move(o));
    REQUIRE(started.ok());
    gw = std::move(started.value());
    http = std::make_unique<httplib::Client>("127.0.0.1", gw->port());
    http->set_read_timeout(10, 0);
  }
};

gateway::GatewayOptions options_for(proto::RobotConfig robot) {
  gateway::GatewayOptions o;
  o.robot = std::move(robot);
  o.request_timeout = 0.3;
  o.request_retries = 0;
  o.sse_keepalive_s = 0.2;
  return o;
}

Json problem_of(const httplib::Result& r) {
  REQUIRE(r);
  CHECK(r->get_header_value("Content-Type") == "application/problem+json");
  Json j = Json::parse(r->body);
  CHECK(j["status"] == r->status);
  CHECK_FALSE(j["detail"].get<std::string>().empty());
  return j;
}

// Paths and methods of proto/openapi.yaml (its `paths:` section: "  /path:" then "    get:").
std::set<std::pair<std::string, std::string>> openapi_routes() {
  std::ifstream in(source("proto/openapi.yaml"));
  REQUIRE(in);
  std::set<std::pair<std::string, std::string>> out;
  std::string line, path;
  bool in_paths = false;
  const std::regex path_re(R"(^  (/\S*):\s*$)"), method_re(R"(^    (get|post|put|delete|patch):\s*$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (line == "paths:") {
      in_paths = true;
      continue;
    }
    if (!in_paths) continue;
    if (!line.empty() && line[0] != ' ') break;
    if (std::regex_match(line, m, path_re)) path = m[1];
    else if (std::regex_match(line, m, method_re)) {
      std::string method = m[1];
      for (auto& c : method) c = static_cast<char>(std::toupper(c));
      out.insert({method, path});
    }
  }
  return out;
}

}  // namespace

TEST_CASE("the OpenAPI document lists exactly the routes the gateway serves") {
  Fixture f(options_for(robot_with("tcp://127.0.0.1:1", "")));
  std::set<std::pair<std::string, std::string>> served;
  for (const auto& r : f.gw->routes()) served.insert({r.method, r.path});
  const auto documented = openapi_routes();
  CHECK(documented.size() >= 30);
  for (const auto& r : served) {
    CAPTURE(r.first + " " + r.second);
    CHECK(documented.count(r) == 1);
  }
  for (const auto& r : documented) {
    CAPTURE(r.first + " " + r.second);
    CHECK(served.count(r) == 1);
  }
  // And each documented route answers as a route (never the "no route" problem).
  for (const auto& [method, path] : documented) {
    std::string concrete = std::regex_replace(path, std::regex(R"(\{kind\})"), "tasks");
    concrete = std::regex_replace(concrete, std::regex(R"(\{name\})"), "patrol");
    concrete = std::regex_replace(concrete, std::regex(R"(\{pool\})"), "base");
    concrete = std::regex_replace(concrete, std::regex(R"(\{[a-z_]+\})"), "1");
    if (concrete == "/api/v1/events") continue;  // a stream; tested below
    CAPTURE(method + " " + concrete);
    httplib::Result r = method == "GET"      ? f.http->Get(concrete)
                        : method == "POST"   ? f.http->Post(concrete, "{}", "application/json")
                        : method == "PUT"    ? f.http->Put(concrete, "{}", "application/json")
                                             : f.http->Delete(concrete);
    REQUIRE(r);
    if (r->status == 404) CHECK(Json::parse(r->body)["type"] != "/problems/no_route");
  }
}

TEST_CASE("an unknown route is a problem response that names it") {
  Fixture f(options_for(robot_with("tcp://127.0.0.1:1", "")));
  auto r = f.http->Get("/api/v1/nothing-here");
  REQUIRE(r);
  CHECK(r->status == 404);
  CHECK(problem_of(r)["detail"].get<std::string>().find("/api/v1/nothing-here") != std::string::npos);
}

TEST_CASE("with a token configured, a mutation without it is 401 and never reaches a service") {
  auto o = options_for(robot_with("tcp://127.0.0.1:1", ""));
  o.token = gateway::generate_token();
  CHECK(o.token->size() == 64);
  CHECK(gateway::generate_token() != *o.token);
  const std::string token = *o.token;
  Fixture f(std::move(o));
  const std::string body = R"({"name":"patrol"})";
  auto none = f.http->Post("/api/v1/tasks", body, "application/json");
  REQUIRE(none);
  CHECK(none->status == 401);
  CHECK(problem_of(none)["code"] == "unauthorized");
  httplib::Headers wrong = {{"Authorization", "Bearer nope"}};
  auto bad = f.http->Post("/api/v1/tasks", wrong, body, "application/json");
  REQUIRE(bad);
  CHECK(bad->status == 401);
  // Reads need no token, and validation changes nothing, so it needs none either.
  auto read = f.http->Get("/api/v1/library");
  REQUIRE(read);
  CHECK(read->status == 200);
  auto validate = f.http->Post("/api/v1/library/validate", "<Task/>", "application/xml");
  REQUIRE(validate);
  CHECK(validate->status == 200);
  // With the token, the request passes the door (and reaches the pool, which is not running).
  httplib::Headers right = {{"Authorization", "Bearer " + token}};
  auto passed = f.http->Post("/api/v1/tasks", right, body, "application/json");
  REQUIRE(passed);
  CHECK(passed->status == 504);
  // The metrics never show the token.
  auto metrics = f.http->Get("/metrics");
  REQUIRE(metrics);
  CHECK(metrics->body.find("nope") == std::string::npos);
}

TEST_CASE("a request for a service that is down answers 503 within its bound, naming the endpoint") {
  Fixture f(options_for(robot_with("tcp://127.0.0.1:1", "")));
  const auto start = std::chrono::steady_clock::now();
  auto r = f.http->Post("/api/v1/tasks", R"({"name":"patrol"})", "application/json");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  REQUIRE(r);
  CHECK(r->status == 504);
  const Json p = problem_of(r);
  CHECK(p["detail"].get<std::string>().find("tcp://127.0.0.1:1") != std::string::npos);
  CHECK(p["detail"].get<std::string>().find("actionpool up") != std::string::npos);
  CHECK(took < 5.0);
  auto tasks = f.http->Get("/api/v1/tasks");
  REQUIRE(tasks);
  CHECK(tasks->status == 200);  // a listing says which pool did not answer instead of failing
  CHECK(Json::parse(tasks->body)["errors"].size() == 1);
}

TEST_CASE("hostile bodies are 4xx problems: malformed JSON, wrong shape, 10 MB, 100,000 levels deep") {
  Fixture f(options_for(robot_with("tcp://127.0.0.1:1", "")));
  auto malformed = f.http->Post("/api/v1/tasks", "{\"name\": ", "application/json");
  REQUIRE(malformed);
  CHECK(malformed->status == 400);
  problem_of(malformed);
  auto array = f.http->Post("/api/v1/tasks", "[1,2]", "application/json");
  REQUIRE(array);
  CHECK(array->status == 400);
  auto pool_type = f.http->Post("/api/v1/tasks", R"({"name":"patrol","pool":7})", "application/json");
  REQUIRE(pool_type);
  CHECK(pool_type->status == 400);
  CHECK(problem_of(pool_type)["detail"].get<std::string>().find("/pool") != std::string::npos);
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  auto nested = f.http->Post("/api/v1/tasks", deep, "application/json");
  REQUIRE(nested);
  CHECK(nested->status == 400);
  const std::string huge(10u << 20, 'x');
  auto big = f.http->Post("/api/v1/tasks", huge, "application/json");
  if (big) {  // the server may also close the connection on an oversized body
    CHECK(big->status == 413);
  }
  auto id = f.http->Get("/api/v1/tasks/abc");
  REQUIRE(id);
  CHECK(id->status == 400);
  CHECK(problem_of(id)["detail"].get<std::string>().find("abc") != std::string::npos);
  auto near = f.http->Get("/api/v1/world/near?x=nan&y=0");
  REQUIRE(near);
  CHECK(near->status == 400);
}

TEST_CASE("the task library: list, get, refuse names that lead out, validate with file:line") {
  Fixture f(options_for(robot_with("tcp://127.0.0.1:1", "")));
  auto list = f.http->Get("/api/v1/library");
  REQUIRE(list);
  REQUIRE(list->status == 200);
  const Json lib = Json::parse(list->body);
  CHECK(std::find(lib["tasks"].begin(), lib["tasks"].end(), "patrol.xml") != lib["tasks"].end());
  CHECK(std::find(lib["actions"].begin(), lib["actions"].end(), "Template.xml") != lib["actions"].end());
  auto xml = f.http->Get("/api/v1/library/tasks/patrol");
  REQUIRE(xml);
  CHECK(xml->status == 200);
  CHECK(xml->get_header_value("Content-Type") == "application/xml");
  std::ifstream shipped(source("tasks/tasks/patrol.xml"));
  std::stringstream text;
  text << shipped.rdbuf();
  CHECK(xml->body == text.str());
  for (const char* evil : {"/api/v1/library/tasks/..%2F..%2Frobots%2Frolloottori.xml", "/api/v1/library/tasks/%2Fetc%2Fpasswd",
                           "/api/v1/library/tasks/..", "/api/v1/library/secrets/patrol"}) {
    CAPTURE(evil);
    auto r = f.http->Get(evil);
    REQUIRE(r);
    CHECK(r->status >= 400);
    CHECK(r->status < 500);
    CHECK(r->body.find("<Robot") == std::string::npos);
    CHECK(r->body.find("root:") == std::string::npos);
  }
  auto missing = f.http->Get("/api/v1/library/tasks/nosuchtask");
  REQUIRE(missing);
  CHECK(missing->status == 404);

  auto good = f.http->Post("/api/v1/library/validate", text.str(), "application/xml");
  REQUIRE(good);
  CHECK(good->status == 200);
  CHECK(Json::parse(good->body)["valid"] == true);
  auto broken = f.http->Post("/api/v1/library/validate", R"({"name":"mine.xml","xml":"<Task>\n<Bogus/>\n"})", "application/json");
  REQUIRE(broken);
  const Json d = Json::parse(broken->body);
  CHECK(d["valid"] == false);
  REQUIRE_FALSE(d["diagnostics"].empty());
  CHECK(d["diagnostics"][0]["text"].get<std::string>().rfind("mine.xml:", 0) == 0);
  // An entity bomb is not expanded: the document is refused, quickly, and the answer is small.
  const std::string bomb = "<?xml version=\"1.0\"?><!DOCTYPE t [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">"
                           "<!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\"><!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\">]><Task name=\"&d;&d;&d;\"/>";
  auto b = f.http->Post("/api/v1/library/validate", bomb, "application/xml");
  REQUIRE(b);
  CHECK(b->status == 200);
  CHECK(Json::parse(b->body)["valid"] == false);
  CHECK(b->body.size() < 100000);
}

TEST_CASE("the request rate per client is limited with 429 and Retry-After") {
  auto o = options_for(robot_with("tcp://127.0.0.1:1", ""));
  o.rate_per_s = 5;
  o.rate_burst = 10;
  Fixture f(std::move(o));
  int limited = 0, ok = 0;
  for (int i = 0; i < 40; ++i) {
    auto r = f.http->Get("/api/v1/library");
    REQUIRE(r);
    if (r->status == 429) {
      ++limited;
      CHECK(r->get_header_value("Retry-After") == "1");
    } else if (r->status == 200) {
      ++ok;
    }
  }
  CHECK(ok >= 10);
  CHECK(ok < 20);
  CHECK(limited > 0);
}

namespace {
// A real node standing in for the pool's publisher: its heartbeats feed /healthz, its events the stream.
struct Publisher {
  runtime::Loop loop;
  std::unique_ptr<runtime::Node> node;
  std::thread thread;
  Publisher() {
    runtime::NodeOptions o;
    o.name = "pool.base";
    o.requests = "tcp://127.0.0.1:*";
    o.events = "tcp://127.0.0.1:*";
    o.heartbeat_interval = 0.05;
    auto n = runtime::Node::create(loop, o);
    REQUIRE(n.ok());
    node = std::move(n.value());
    thread = std::thread([this] { loop.run(); });
  }
  ~Publisher() {
    runtime::call_on_loop(loop, [this] { node.reset(); }).get();
    loop.stop();
    thread.join();
  }
  void publish(int n) {
    runtime::call_on_loop(loop, [this, n] {
      node->publish("pool.base", "pool.event", "selected", Json{{"kind", "pool.selected"}, {"n", n}});
    }).get();
  }
};

// Reads an SSE stream on a thread of its own, collecting (id, event, data) until told to stop.
struct SseReader {
  struct Item {
    std::string id, event, data;
  };
  std::mutex m;
  std::condition_variable cv;
  std::vector<Item> items;
  std::atomic<bool> stop{false};
  std::thread thread;
  int status = 0;
  SseReader(int port, std::string last_event_id, bool read = true) {
    thread = std::thread([this, port, last_event_id, read] {
      httplib::Client c("127.0.0.1", port);
      c.set_read_timeout(30, 0);
      httplib::Headers h;
      if (!last_event_id.empty()) h.emplace("Last-Event-ID", last_event_id);
      std::string buffer;
      c.Get("/api/v1/events", h,
            [this](const httplib::Response& r) {
              status = r.status;
              return true;
            },
            [&](const char* data, std::size_t n) {
              if (!read) {
                while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a client that never reads
                return false;
              }
              buffer.append(data, n);
              for (std::size_t end; (end = buffer.find("\n\n")) != std::string::npos;) {
                Item it;
                std::stringstream block(buffer.substr(0, end));
                buffer.erase(0, end + 2);
                for (std::string line; std::getline(block, line);) {
                  if (line.rfind("id: ", 0) == 0) it.id = line.substr(4);
                  else if (line.rfind("event: ", 0) == 0) it.event = line.substr(7);
                  else if (line.rfind("data: ", 0) == 0) it.data = line.substr(6);
                }
                if (it.event.empty()) continue;
                std::lock_guard<std::mutex> lock(m);
                items.push_back(it);
                cv.notify_all();
              }
              return !stop.load();
            });
    });
  }
  bool wait_for(std::size_t n, double seconds = 10) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return items.size() >= n; });
  }
  ~SseReader() {
    stop = true;
    thread.join();
  }
};
}  // namespace

TEST_CASE("/healthz follows the services' heartbeats") {
  auto pub = std::make_unique<Publisher>();
  Fixture f(options_for(robot_with(pub->node->request_endpoint(), pub->node->event_endpoint())));
  bool alive = false;
  for (int i = 0; i < 200 && !alive; ++i) {  // heartbeats every 50 ms: bounded by 200 polls
    auto r = f.http->Get("/healthz");
    REQUIRE(r);
    alive = r->status == 200 && Json::parse(r->body)["services"]["pool.base"]["alive"] == true;
    if (!alive) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  CHECK(alive);
  pub.reset();  // its last heartbeat says it stopped
  bool down = false;
  for (int i = 0; i < 200 && !down; ++i) {
    auto r = f.http->Get("/healthz");
    REQUIRE(r);
    down = r->status == 503;
    if (!down) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  CHECK(down);
}

TEST_CASE("the event stream relays every event, and a reconnect with Last-Event-ID loses none") {
  Publisher pub;
  auto o = options_for(robot_with(pub.node->request_endpoint(), pub.node->event_endpoint()));
  Fixture f(std::move(o));
  // Wait until the gateway's subscription is connected: publish until the first one arrives.
  auto first = std::make_unique<SseReader>(f.gw->port(), "");
  for (int i = 0; i < 400; ++i) {
    pub.publish(-1);
    if (first->wait_for(1, 0.025)) break;
  }
  REQUIRE(first->wait_for(1, 1));
  const std::size_t warmup = first->items.size();
  for (int i = 0; i < 50; ++i) pub.publish(i);
  REQUIRE(first->wait_for(warmup + 50));
  std::string last_id;
  {
    std::lock_guard<std::mutex> lock(first->m);
    last_id = first->items[warmup + 19].id;  // the client saw up to n=19, then went away
    CHECK(Json::parse(first->items[warmup + 19].data)["body"]["n"] == 19);
    CHECK(first->items[warmup].event == "pool.event");
  }
  first.reset();
  for (int i = 50; i < 60; ++i) pub.publish(i);
  SseReader again(f.gw->port(), last_id);
  REQUIRE(again.wait_for(40));  // n = 20 … 59, in order, none missing
  std::lock_guard<std::mutex> lock(again.m);
  for (int i = 0; i < 40; ++i) CHECK(Json::parse(again.items[static_cast<std::size_t>(i)].data)["body"]["n"] == 20 + i);
  // An id from another run of the gateway: told to reload.
  SseReader stranger(f.gw->port(), "ffffffff-3");
  REQUIRE(stranger.wait_for(1));
  CHECK(stranger.items[0].event == "reset");

  auto metrics = f.http->Get("/metrics");
  REQUIRE(metrics);
  CHECK(metrics->body.find("actionpool_pool_events_total{pool=\"base\",kind=\"selected\"}") != std::string::npos);
  CHECK(metrics->body.find("actionpool_http_request_duration_seconds_bucket") != std::string::npos);
}

TEST_CASE("more event-stream clients than the HTTP pool's default threads, one never reading: GETs still answer") {
  Publisher pub;
  auto o = options_for(robot_with(pub.node->request_endpoint(), pub.node->event_endpoint()));
  o.http_threads = 4;
  o.max_sse_clients = 24;
  Fixture f(std::move(o));
  std::vector<std::unique_ptr<SseReader>> readers;
  for (int i = 0; i < 20; ++i) readers.push_back(std::make_unique<SseReader>(f.gw->port(), "", i != 0));
  for (int i = 0; i < 400; ++i) {
    pub.publish(i);
    bool all = true;
    for (std::size_t k = 1; k < readers.size(); ++k) all = all && readers[k]->wait_for(1, 0.0);
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (std::size_t k = 1; k < readers.size(); ++k) CHECK(readers[k]->wait_for(1, 5));
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 20; ++i) {
    auto r = f.http->Get("/api/v1/library");
    REQUIRE(r);
    CHECK(r->status == 200);
  }
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 5.0);
}
