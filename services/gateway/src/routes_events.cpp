// The live event stream (Server-Sent Events), /healthz and /metrics.
#include <sstream>

#include "gateway_impl.hpp"

namespace actionpool::gateway {

void Gateway::Impl::relay(const runtime::ReceivedEvent& e) {
  // Localisation comes at the sensor rate; the dashboard needs a few per second.
  if (e.event.stream == "hal.localization") {
    double& last = last_pose_time;  // relay runs on the backend's loop thread only
    if (last >= 0 && e.event.time - last < 0.2 && e.event.time >= last) return;
    last = e.event.time;
  }
  if (e.event.stream.rfind("pool.", 0) == 0) {
    const std::string kind = e.event.body.value("kind", std::string());
    metrics.pool_event(e.event.stream.substr(5), kind.rfind("pool.", 0) == 0 ? kind.substr(5) : kind);
  }
  Json data = {{"topic", e.topic},     {"type", e.event.type}, {"from", e.event.from}, {"stream", e.event.stream},
               {"seq", e.event.seq},   {"time", e.event.time}, {"body", e.event.body}};
  hub->push(e.event.type, data.dump(-1, ' ', false, Json::error_handler_t::replace));
}

void Gateway::Impl::install_event_routes() {
  on("GET", "/api/v1/events", false, [this](const httplib::Request& req, httplib::Response& res, const auto&) {
    if (sse_clients.load() >= options.max_sse_clients)
      return problem(res, 503, "unavailable", "Service Unavailable",
                     "the gateway serves at most " + std::to_string(options.max_sse_clients) +
                         " event streams at once; close one or raise the limit",
                     {{"code", "unavailable"}});
    std::string last = req.get_header_value("Last-Event-ID");
    if (last.empty() && req.has_param("last_event_id")) last = req.get_param_value("last_event_id");
    const EventHub::Resume resume = hub->resume_point(last);
    // Optional filter: ?stream=pool.base,el (prefixes of the wire topic).
    std::vector<std::string> prefixes;
    if (req.has_param("stream")) {
      std::stringstream ss(req.get_param_value("stream"));
      for (std::string s; std::getline(ss, s, ',');)
        if (!s.empty()) prefixes.push_back(s);
    }
    ++sse_clients;
    metrics.count("sse_connections");
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Accel-Buffering", "no");
    struct Cursor {
      std::uint64_t after;
      bool reset;
      bool hello = true;
    };
    auto cursor = std::make_shared<Cursor>(Cursor{resume.after, resume.reset});
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, cursor, prefixes](std::size_t, httplib::DataSink& sink) {
          std::string out;
          if (cursor->hello) {
            cursor->hello = false;
            out += "retry: 1000\n";
            if (cursor->reset)
              out += "id: " + hub->sse_id(cursor->after) + "\nevent: reset\ndata: {\"reason\":\"the events after your "
                     "Last-Event-ID are no longer kept: reload the state\"}\n\n";
            else
              out += ": actionpool event stream\n\n";
          }
          if (hub->closed()) return false;  // the gateway is stopping: end the stream
          const auto keepalive = std::chrono::milliseconds(static_cast<long>(options.sse_keepalive_s * 1000));
          auto events = hub->next(cursor->after, 256, out.empty() ? keepalive : std::chrono::milliseconds(0));
          for (const HubEvent& e : events) {
            cursor->after = e.id;
            bool wanted = prefixes.empty();
            for (const auto& p : prefixes)
              if (e.name.rfind(p, 0) == 0 || e.data.find("\"stream\":\"" + p) != std::string::npos) wanted = true;
            if (!wanted) continue;
            out += "id: " + hub->sse_id(e.id) + "\nevent: " + e.name + "\ndata: " + e.data + "\n\n";
          }
          if (out.empty()) out = ": keep-alive\n\n";  // also how a vanished client is noticed
          return sink.write(out.data(), out.size());   // false (client gone or not reading): the stream ends
        },
        [this](bool) { --sse_clients; });
  });

  on("GET", "/healthz", false, [this](const httplib::Request&, httplib::Response& res, const auto&) {
    Json services = Json::object();
    bool all = true;
    for (const auto& peer : backend->liveness()) {
      services[peer.node] = {{"alive", peer.alive}, {"stopped", peer.stopped}, {"pid", peer.pid},
                             {"restarts", peer.restarts}, {"beats", peer.beats}};
      all = all && peer.alive;
    }
    for (const auto& n : backend->unresolved()) {
      services[n] = {{"alive", false}, {"detail", "its endpoint is a placeholder (port 0): start the robot with `actionpool up`"}};
      all = false;
    }
    reply_json(res, all ? 200 : 503, {{"status", all ? "ok" : "degraded"}, {"services", services}});
  });

  on("GET", "/metrics", false, [this](const httplib::Request&, httplib::Response& res, const auto&) {
    std::ostringstream extra;
    extra << "# HELP actionpool_service_up Whether a service's heartbeats arrive.\n# TYPE actionpool_service_up gauge\n";
    for (const auto& peer : backend->liveness())
      extra << "actionpool_service_up{service=\"" << prometheus_label(peer.node) << "\"} " << (peer.alive ? 1 : 0) << '\n';
    extra << "# HELP actionpool_pool_actions Actions in a pool's queue.\n# TYPE actionpool_pool_actions gauge\n";
    extra << "# HELP actionpool_pool_tasks Tasks in a pool.\n# TYPE actionpool_pool_tasks gauge\n";
    for (const std::string& pool : backend->pools()) {
      auto r = backend->call(pool_node(pool), "pool.state", Json::object(), {}, 0.2);
      if (!r.ok()) continue;
      const Json& s = r.value().body;
      extra << "actionpool_pool_actions{pool=\"" << prometheus_label(pool) << "\"} "
            << (s.contains("actions") ? s["actions"].size() : 0) << '\n';
      extra << "actionpool_pool_tasks{pool=\"" << prometheus_label(pool) << "\"} "
            << (s.contains("tasks") ? s["tasks"].size() : 0) << '\n';
    }
    extra << "# HELP actionpool_sse_clients Connected event-stream clients.\n# TYPE actionpool_sse_clients gauge\n"
          << "actionpool_sse_clients " << sse_clients.load() << '\n'
          << "# HELP actionpool_events_relayed_total Events relayed to the event stream.\n"
             "# TYPE actionpool_events_relayed_total counter\nactionpool_events_relayed_total "
          << hub->pushed() << '\n';
    res.status = 200;
    res.set_content(metrics.text(extra.str()), "text/plain; version=0.0.4");
  });
}

}  // namespace actionpool::gateway
