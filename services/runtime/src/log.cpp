#include "actionpool/runtime/log.hpp"

#include <cstdlib>
#include <string>
#include <unistd.h>

#include "actionpool/runtime/clock.hpp"

namespace actionpool::runtime {

namespace {

LogLevel level_from_env() {
  const char* v = std::getenv("ACTIONPOOL_LOG_LEVEL");
  const std::string s = v ? v : "";
  if (s == "debug") return LogLevel::Debug;
  if (s == "warn") return LogLevel::Warn;
  if (s == "error") return LogLevel::Error;
  return LogLevel::Info;
}

void write_stderr(std::string_view line) {
  std::string out(line);
  out.push_back('\n');
  std::size_t done = 0;
  while (done < out.size()) {  // one write(2) for the line in the normal case: lines do not interleave
    const ssize_t n = ::write(STDERR_FILENO, out.data() + done, out.size() - done);
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

std::string_view to_string(LogLevel level) {
  switch (level) {
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warn: return "warn";
    case LogLevel::Error: return "error";
  }
  return "info";
}

Log::Log(std::string service) : service_(std::move(service)), level_(level_from_env()), sink_(write_stderr) {}

void Log::write(LogLevel level, std::string_view event, const nlohmann::json& fields) const {
  if (!enabled(level)) return;
  nlohmann::ordered_json line;
  line["ts"] = Clock::wall_now();
  line["level"] = to_string(level);
  line["service"] = service_;
  line["event"] = event;
  if (fields.is_object())
    for (auto it = fields.begin(); it != fields.end(); ++it) line[it.key()] = it.value();
  sink_(line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

}  // namespace actionpool::runtime
