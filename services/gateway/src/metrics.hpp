#pragma once
// What /metrics says (Prometheus text format 0.0.4): HTTP requests by route and status with a
// latency histogram per route, and the robot's own counters as the event stream shows them
// (selections, interruptions, completions and failures per pool). Queue lengths are read from
// the pools when /metrics is scraped. Thread-safe. Never holds a secret: routes are recorded by
// their pattern, not their path, and no header is recorded.
#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace actionpool::gateway {

class Metrics {
 public:
  static constexpr std::array<double, 12> kBuckets{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                    0.05,   0.1,   0.25,   0.5,   1.0,  2.5};

  void request(const std::string& route, const std::string& method, int status, double seconds);
  void pool_event(const std::string& pool, const std::string& kind);
  void count(const std::string& name, double by = 1);  // gateway_<name>_total

  // The text, with `extra` (gauges computed at scrape time) appended.
  std::string text(const std::string& extra) const;

 private:
  struct Histogram {
    std::array<std::uint64_t, kBuckets.size()> le{};
    std::uint64_t count = 0;
    double sum = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;  // route, method, status
  std::map<std::pair<std::string, std::string>, Histogram> latency_;            // route, method
  std::map<std::pair<std::string, std::string>, std::uint64_t> pool_events_;    // pool, kind
  std::map<std::string, double> counters_;
};

// A label value escaped for the text format (backslash, quote, newline).
std::string prometheus_label(const std::string& value);

}  // namespace actionpool::gateway
