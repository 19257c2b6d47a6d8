// The robot's routes: status, pools, Tasks, Actions, Event Listeners and world-model objects.
// Each becomes one wire request (or one per pool) to the node that owns the state; the gateway
// keeps none. REST bodies are documented in proto/openapi.yaml.
#include <charconv>

#include "gateway_impl.hpp"

namespace actionpool::gateway {

namespace {

std::optional<std::int64_t> parse_int(const std::string& text) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<double> parse_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

void bad_request(httplib::Response& res, const std::string& detail) {
  problem(res, proto::make_error(proto::ErrorCode::InvalidArgument, detail, "gateway"));
}

// A path id, or a 400 naming it.
std::optional<std::int64_t> id_param(httplib::Response& res, const std::string& what, const std::string& text) {
  auto v = parse_int(text);
  if (!v || *v < 0) bad_request(res, what + " '" + text + "' is not a non-negative integer id");
  return v;
}

}  // namespace

void Gateway::Impl::install_routes() {
  // ---- the robot ------------------------------------------------------------------------------
  on("GET", "/api/v1/status", false, [this](const httplib::Request&, httplib::Response& res, const auto&) {
    Json pools = Json::array();
    for (const std::string& pool : backend->pools()) {
      auto r = backend->call(pool_node(pool), "pool.state", Json::object());
      Json p = {{"name", pool}, {"reachable", r.ok()}};
      if (r.ok()) {
        const Json& s = r.value().body;
        p["paused"] = s.value("paused", false);
        p["running"] = s.contains("running") ? s["running"] : Json();
        p["tasks"] = s.contains("tasks") ? s["tasks"].size() : 0;
        p["actions"] = s.contains("actions") ? s["actions"].size() : 0;
      } else {
        p["error"] = r.error().message;
      }
      pools.push_back(std::move(p));
    }
    Json services = Json::object();
    for (const auto& peer : backend->liveness())
      services[peer.node] = {{"alive", peer.alive}, {"stopped", peer.stopped}, {"restarts", peer.restarts}};
    reply_json(res, 200, {{"robot", options.robot.name}, {"time_scale", options.robot.time_scale}, {"pools", pools},
                          {"services", services}, {"unresolved", backend->unresolved()}});
  });
  for (const char* verb : {"pause", "resume"}) {
    on("POST", std::string("/api/v1/") + verb, true, [this, verb](const httplib::Request&, httplib::Response& res, const auto&) {
      Json done = Json::array();
      for (const std::string& pool : backend->pools()) {
        if (!forward(res, pool_node(pool), std::string("pool.") + verb, Json::object())) return;
        done.push_back(pool);
      }
      reply_json(res, 200, {{"pools", done}, {verb, true}});
    });
  }

  // ---- pools ----------------------------------------------------------------------------------
  on("GET", "/api/v1/pools", false, [this](const httplib::Request&, httplib::Response& res, const auto&) {
    Json out = Json::array();
    for (const auto& r : options.robot.resources) {
      auto s = backend->call(pool_node(r.name), "pool.state", Json::object());
      Json p = {{"name", r.name}, {"parent", r.parent}, {"aliases", r.aliases}, {"reachable", s.ok()}};
      if (s.ok()) p["state"] = s.value().body;
      else p["error"] = s.error().message;
      out.push_back(std::move(p));
    }
    reply_json(res, 200, {{"pools", out}});
  });
  on("GET", "/api/v1/pools/{pool}", false, [this](const httplib::Request&, httplib::Response& res, const auto& p) {
    Json body;
    if (forward(res, pool_node(p[0]), "pool.state", Json::object(), &body)) reply_json(res, 200, body);
  });
  on("GET", "/api/v1/pools/{pool}/actions", false, [this](const httplib::Request&, httplib::Response& res, const auto& p) {
    Json body;
    if (forward(res, pool_node(p[0]), "pool.list_actions", Json::object(), &body)) reply_json(res, 200, body);
  });
  on("GET", "/api/v1/pools/{pool}/actions/{id}", false, [this](const httplib::Request&, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "Action id", p[1]);
    Json body;
    if (id && forward(res, pool_node(p[0]), "pool.get_action", {{"action", *id}}, &body)) reply_json(res, 200, body);
  });
  for (const char* verb : {"pause", "resume"}) {
    on("POST", std::string("/api/v1/pools/{pool}/") + verb, true,
       [this, verb](const httplib::Request&, httplib::Response& res, const auto& p) {
         if (forward(res, pool_node(p[0]), std::string("pool.") + verb, Json::object()))
           reply_json(res, 200, {{"pool", p[0]}, {verb, true}});
       });
  }
  on("PUT", "/api/v1/pools/{pool}/policy", true, [this](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto body = json_body(req);
    if (!body.ok()) return problem(res, body.error());
    if (!body.value().contains("policy")) return bad_request(res, "the body needs \"policy\" (a selection policy's name)");
    if (forward(res, pool_node(p[0]), "pool.set_policy", {{"policy", body.value()["policy"]}}))
      reply_json(res, 200, {{"pool", p[0]}, {"policy", body.value()["policy"]}});
  });

  // ---- Tasks ----------------------------------------------------------------------------------
  on("POST", "/api/v1/tasks", true, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    auto parsed = json_body(req);
    if (!parsed.ok()) return problem(res, parsed.error());
    Json body = parsed.value();
    std::string pool = options.robot.resources.empty() ? "base" : options.robot.resources.front().name;
    if (body.contains("pool")) {
      if (!body["pool"].is_string()) return bad_request(res, "/pool must be a resource name (a string)");
      pool = body["pool"].get<std::string>();
      body.erase("pool");
    }
    if (body.contains("targets") && body["targets"].is_object()) {  // {"cup": 12} → [{"name":"cup","id":12}]
      Json list = Json::array();
      for (auto& [name, id] : body["targets"].items()) list.push_back({{"name", name}, {"id", id}});
      body["targets"] = list;
    }
    Json reply;
    if (!forward(res, pool_node(pool), "pool.add_task", body, &reply)) return;
    reply["pool"] = pool;
    res.set_header("Location", "/api/v1/tasks/" + std::to_string(reply.value("task", 0)) + "?pool=" + pool);
    reply_json(res, 201, reply);
  });
  on("GET", "/api/v1/tasks", false, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    Json tasks = Json::array(), errors = Json::array();
    for (const std::string& pool : backend->pools()) {
      if (req.has_param("pool") && req.get_param_value("pool") != pool) continue;
      auto r = backend->call(pool_node(pool), "pool.list_tasks", Json::object());
      if (!r.ok()) {
        errors.push_back({{"pool", pool}, {"detail", r.error().message}});
        continue;
      }
      for (Json t : r.value().body.value("tasks", Json::array())) {
        t["pool"] = pool;
        tasks.push_back(std::move(t));
      }
    }
    reply_json(res, 200, {{"tasks", tasks}, {"errors", errors}});
  });
  auto task_pool = [this](const httplib::Request& req) {
    if (req.has_param("pool")) return req.get_param_value("pool");
    return options.robot.resources.empty() ? std::string("base") : options.robot.resources.front().name;
  };
  on("GET", "/api/v1/tasks/{id}", false, [this, task_pool](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "Task id", p[0]);
    Json body;
    if (id && forward(res, pool_node(task_pool(req)), "pool.get_task", {{"task", *id}}, &body)) {
      body["pool"] = task_pool(req);
      reply_json(res, 200, body);
    }
  });
  for (const char* verb : {"pause", "resume"}) {
    on("POST", std::string("/api/v1/tasks/{id}/") + verb, true,
       [this, verb, task_pool](const httplib::Request& req, httplib::Response& res, const auto& p) {
         auto id = id_param(res, "Task id", p[0]);
         if (id && forward(res, pool_node(task_pool(req)), std::string("pool.") + verb + "_task", {{"task", *id}}))
           reply_json(res, 200, {{"task", *id}, {"pool", task_pool(req)}, {verb, true}});
       });
  }
  on("DELETE", "/api/v1/tasks/{id}", true, [this, task_pool](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "Task id", p[0]);
    if (id && forward(res, pool_node(task_pool(req)), "pool.remove_task", {{"task", *id}}))
      reply_json(res, 200, {{"task", *id}, {"pool", task_pool(req)}, {"removed", true}});
  });
  on("PUT", "/api/v1/tasks/{id}/priority", true, [this, task_pool](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "Task id", p[0]);
    if (!id) return;
    auto body = json_body(req);
    if (!body.ok()) return problem(res, body.error());
    if (!body.value().contains("priority")) return bad_request(res, "the body needs \"priority\" (a finite number)");
    if (forward(res, pool_node(task_pool(req)), "pool.set_priority", {{"task", *id}, {"priority", body.value()["priority"]}}))
      reply_json(res, 200, {{"task", *id}, {"priority", body.value()["priority"]}});
  });

  // ---- single Actions -------------------------------------------------------------------------
  on("POST", "/api/v1/actions", true, [this, task_pool](const httplib::Request& req, httplib::Response& res, const auto&) {
    auto parsed = json_body(req);
    if (!parsed.ok()) return problem(res, parsed.error());
    Json body = parsed.value();
    std::string pool = task_pool(req);
    if (body.contains("pool")) {
      if (!body["pool"].is_string()) return bad_request(res, "/pool must be a resource name (a string)");
      pool = body["pool"].get<std::string>();
      body.erase("pool");
    }
    Json reply;
    if (!forward(res, pool_node(pool), "pool.add_action", body, &reply)) return;
    reply["pool"] = pool;
    reply_json(res, 201, reply);
  });
  on("DELETE", "/api/v1/actions/{id}", true, [this, task_pool](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "Action id", p[0]);
    if (id && forward(res, pool_node(task_pool(req)), "pool.remove_action", {{"action", *id}}))
      reply_json(res, 200, {{"action", *id}, {"pool", task_pool(req)}, {"removed", true}});
  });

  // ---- Event Listeners ------------------------------------------------------------------------
  on("GET", "/api/v1/listeners", false, [this](const httplib::Request&, httplib::Response& res, const auto&) {
    Json body;
    if (forward(res, "listener", "listener.list", Json::object(), &body)) reply_json(res, 200, body);
  });
  on("POST", "/api/v1/listeners", true, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    auto body = json_body(req);
    if (!body.ok()) return problem(res, body.error());
    Json reply;
    if (forward(res, "listener", "listener.add_el", body.value(), &reply)) reply_json(res, 201, reply);
  });
  auto el_key = [](httplib::Response& res, const std::vector<std::string>& p) -> std::optional<Json> {
    auto task = id_param(res, "Task id", p[1]);
    if (!task) return std::nullopt;
    auto el = id_param(res, "EL_ID", p[2]);
    if (!el) return std::nullopt;
    return Json{{"pool", p[0]}, {"task", *task}, {"el", *el}};
  };
  on("DELETE", "/api/v1/listeners/{pool}/{task}/{el}", true, [this, el_key](const httplib::Request&, httplib::Response& res, const auto& p) {
    auto key = el_key(res, p);
    if (key && forward(res, "listener", "listener.remove_el", {{"key", *key}})) reply_json(res, 200, {{"key", *key}, {"removed", true}});
  });
  on("PUT", "/api/v1/listeners/{pool}/{task}/{el}/threshold", true,
     [this, el_key](const httplib::Request& req, httplib::Response& res, const auto& p) {
       auto key = el_key(res, p);
       if (!key) return;
       auto body = json_body(req);
       if (!body.ok()) return problem(res, body.error());
       if (!body.value().contains("threshold")) return bad_request(res, "the body needs \"threshold\" (a number)");
       if (forward(res, "listener", "listener.set_threshold", {{"key", *key}, {"threshold", body.value()["threshold"]}}))
         reply_json(res, 200, {{"key", *key}, {"threshold", body.value()["threshold"]}});
     });

  // ---- the world model ------------------------------------------------------------------------
  on("GET", "/api/v1/world/objects", false, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    Json q = Json::object();
    if (req.has_param("class")) q["class"] = req.get_param_value("class");
    if (req.has_param("name")) q["name"] = req.get_param_value("name");
    if (req.has_param("parent")) {
      auto parent = parse_int(req.get_param_value("parent"));
      if (!parent) return bad_request(res, "parent '" + req.get_param_value("parent") + "' is not an object id");
      q["parent"] = *parent;
    }
    Json body;
    if (forward(res, "worldmodel", "wm.list", q, &body)) reply_json(res, 200, body);
  });
  on("GET", "/api/v1/world/near", false, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    Json point = Json::object();
    for (const char* k : {"x", "y", "z"}) {
      if (!req.has_param(k)) {
        if (std::string(k) == "z") continue;
        return bad_request(res, std::string("the query needs ") + k + " (metres, world frame)");
      }
      auto v = parse_number(req.get_param_value(k));
      if (!v) return bad_request(res, std::string(k) + " '" + req.get_param_value(k) + "' is not a finite number");
      point[k] = *v;
    }
    if (!point.contains("z")) point["z"] = 0.0;
    auto radius = parse_number(req.has_param("radius") ? req.get_param_value("radius") : "1");
    if (!radius || *radius < 0) return bad_request(res, "radius must be a non-negative finite number of metres");
    Json q = {{"point", point}, {"radius", *radius}};
    if (req.has_param("class")) q["class"] = req.get_param_value("class");
    Json body;
    if (forward(res, "worldmodel", "wm.near", q, &body)) reply_json(res, 200, body);
  });
  on("GET", "/api/v1/world/objects/{id}", false, [this](const httplib::Request&, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "object id", p[0]);
    Json body;
    if (id && forward(res, "worldmodel", "wm.get", {{"id", *id}}, &body)) reply_json(res, 200, body);
  });
  on("POST", "/api/v1/world/objects", true, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    auto body = json_body(req);
    if (!body.ok()) return problem(res, body.error());
    Json reply;
    if (forward(res, "worldmodel", "wm.create", {{"object", body.value()}}, &reply)) reply_json(res, 201, reply);
  });
  on("PUT", "/api/v1/world/objects/{id}", true, [this](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "object id", p[0]);
    if (!id) return;
    auto body = json_body(req);
    if (!body.ok()) return problem(res, body.error());
    Json object = body.value();
    object["id"] = *id;
    Json q = {{"object", object}};
    if (req.has_param("version")) {
      auto v = parse_int(req.get_param_value("version"));
      if (!v) return bad_request(res, "version '" + req.get_param_value("version") + "' is not a number");
      q["version"] = *v;
    }
    Json reply;
    if (forward(res, "worldmodel", "wm.update", q, &reply)) reply_json(res, 200, reply);
  });
  on("DELETE", "/api/v1/world/objects/{id}", true, [this](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "object id", p[0]);
    if (id && forward(res, "worldmodel", "wm.delete", {{"id", *id}, {"subtree", req.get_param_value("subtree") == "true"}}))
      reply_json(res, 200, {{"id", *id}, {"deleted", true}});
  });
  on("GET", "/api/v1/world/objects/{id}/picture", false, [this](const httplib::Request& req, httplib::Response& res, const auto& p) {
    auto id = id_param(res, "object id", p[0]);
    if (!id) return;
    Json q = {{"id", *id}};
    if (req.has_param("side")) q["side"] = req.get_param_value("side");
    auto r = backend->call("worldmodel", "wm.get_picture", q);
    if (!r.ok()) return problem(res, r.error());
    if (r.value().frames.empty()) return problem(res, proto::make_error(proto::ErrorCode::NotFound, "object has no picture", "worldmodel"));
    const std::string format = r.value().body.value("format", "jpeg");
    const auto& f = r.value().frames.front();
    res.status = 200;
    res.set_content(std::string(f.begin(), f.end()), format == "png" ? "image/png" : "image/jpeg");
  });
  on("GET", "/api/v1/world/x3d", false, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    auto r = backend->call("worldmodel", "wm.x3d", {{"textures", req.get_param_value("textures") != "false"}});
    if (!r.ok()) return problem(res, r.error());
    if (r.value().frames.empty()) return problem(res, proto::make_error(proto::ErrorCode::Internal, "no X3D in the reply", "worldmodel"));
    const auto& f = r.value().frames.front();
    res.status = 200;
    res.set_content(std::string(f.begin(), f.end()), "model/x3d+xml");
  });

  install_library_routes();
  install_event_routes();
}

}  // namespace actionpool::gateway
