#pragma once
// Structured logs (issue 13 §2): one JSON object per line on stderr, with the wall time, the
// level, the service, the event and its fields; a request's log lines carry its request id, so
// one grep follows a request across services. ACTIONPOOL_LOG_LEVEL (debug|info|warn|error)
// filters; the default is info.
#include <functional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace actionpool::runtime {

enum class LogLevel { Debug, Info, Warn, Error };
std::string_view to_string(LogLevel level);

class Log {
 public:
  using Sink = std::function<void(std::string_view line)>;  // one line, without the newline
  explicit Log(std::string service);

  const std::string& service() const { return service_; }
  bool enabled(LogLevel level) const { return level >= level_; }
  void set_level(LogLevel level) { level_ = level; }
  // Tests capture lines here; the default sink writes each line with one write(2) to stderr.
  void set_sink(Sink sink) { sink_ = std::move(sink); }

  // {"ts":…,"level":…,"service":…,"event":…, …fields}. Fields must be a JSON object.
  void write(LogLevel level, std::string_view event, const nlohmann::json& fields = nlohmann::json::object()) const;
  void debug(std::string_view event, const nlohmann::json& fields = nlohmann::json::object()) const { write(LogLevel::Debug, event, fields); }
  void info(std::string_view event, const nlohmann::json& fields = nlohmann::json::object()) const { write(LogLevel::Info, event, fields); }
  void warn(std::string_view event, const nlohmann::json& fields = nlohmann::json::object()) const { write(LogLevel::Warn, event, fields); }
  void error(std::string_view event, const nlohmann::json& fields = nlohmann::json::object()) const { write(LogLevel::Error, event, fields); }

 private:
  std::string service_;
  LogLevel level_;
  Sink sink_;
};

}  // namespace actionpool::runtime
