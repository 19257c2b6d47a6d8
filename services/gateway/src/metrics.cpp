#include "metrics.hpp"

#include <sstream>
#include <tuple>

namespace actionpool::gateway {

std::string prometheus_label(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

void Metrics::request(const std::string& route, const std::string& method, int status, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++requests_[{route, method, status}];
  Histogram& h = latency_[{route, method}];
  ++h.count;
  h.sum += seconds;
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    if (seconds <= kBuckets[i]) ++h.le[i];
}

void Metrics::pool_event(const std::string& pool, const std::string& kind) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++pool_events_[{pool, kind}];
}

void Metrics::count(const std::string& name, double by) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_[name] += by;
}

std::string Metrics::text(const std::string& extra) const {
  std::ostringstream o;
  std::lock_guard<std::mutex> lock(mutex_);
  o << "# HELP actionpool_http_requests_total HTTP requests served by the gateway.\n"
       "# TYPE actionpool_http_requests_total counter\n";
  for (const auto& [k, n] : requests_)
    o << "actionpool_http_requests_total{route=\"" << prometheus_label(std::get<0>(k)) << "\",method=\""
      << std::get<1>(k) << "\",status=\"" << std::get<2>(k) << "\"} " << n << '\n';
  o << "# HELP actionpool_http_request_duration_seconds Time to answer an HTTP request.\n"
       "# TYPE actionpool_http_request_duration_seconds histogram\n";
  for (const auto& [k, h] : latency_) {
    const std::string labels = "route=\"" + prometheus_label(k.first) + "\",method=\"" + k.second + "\"";
    for (std::size_t i = 0; i < kBuckets.size(); ++i)
      o << "actionpool_http_request_duration_seconds_bucket{" << labels << ",le=\"" << kBuckets[i] << "\"} " << h.le[i] << '\n';
    o << "actionpool_http_request_duration_seconds_bucket{" << labels << ",le=\"+Inf\"} " << h.count << '\n';
    o << "actionpool_http_request_duration_seconds_sum{" << labels << "} " << h.sum << '\n';
    o << "actionpool_http_request_duration_seconds_count{" << labels << "} " << h.count << '\n';
  }
  o << "# HELP actionpool_pool_events_total Pool events seen on the event stream, by kind "
       "(selected = selections, interrupted = interruptions).\n"
       "# TYPE actionpool_pool_events_total counter\n";
  for (const auto& [k, n] : pool_events_)
    o << "actionpool_pool_events_total{pool=\"" << prometheus_label(k.first) << "\",kind=\"" << prometheus_label(k.second)
      << "\"} " << n << '\n';
  for (const auto& [name, v] : counters_)
    o << "# TYPE actionpool_gateway_" << name << "_total counter\nactionpool_gateway_" << name << "_total " << v << '\n';
  o << extra;
  return o.str();
}

}  // namespace actionpool::gateway
