#include "actionpool/runtime/clock.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

namespace actionpool::runtime {

namespace {

double monotonic_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// System time at a monotonic instant, sampled once per process.
struct Anchor {
  double system;
  double monotonic;
  Anchor() {
    using namespace std::chrono;
    monotonic = monotonic_seconds();
    system = duration<double>(system_clock::now().time_since_epoch()).count();
  }
};

const Anchor& anchor() {
  static const Anchor a;
  return a;
}

std::optional<double> number(const char* text) {
  if (!text || !*text) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

Clock::Clock(double epoch, double time_scale) : epoch_(epoch), scale_(time_scale > 0 ? time_scale : 1.0) {}

double Clock::wall_now() { return anchor().system + (monotonic_seconds() - anchor().monotonic); }

proto::Result<Clock> Clock::from_environment(double default_time_scale) {
  double epoch = wall_now();
  double scale = default_time_scale;
  if (const char* e = std::getenv(kEpochEnv); e && *e) {
    auto v = number(e);
    if (!v || *v < 0)
      return proto::make_error(proto::ErrorCode::InvalidArgument,
                               std::string(kEpochEnv) + "='" + e + "' is not a time in seconds since 1970", "clock");
    epoch = *v;
  }
  if (const char* s = std::getenv(kTimeScaleEnv); s && *s) {
    auto v = number(s);
    if (!v || *v <= 0)
      return proto::make_error(proto::ErrorCode::InvalidArgument,
                               std::string(kTimeScaleEnv) + "='" + s + "' is not a positive number", "clock");
    scale = *v;
  }
  if (!(scale > 0))
    return proto::make_error(proto::ErrorCode::InvalidArgument, "time_scale must be positive, got " + text(scale), "clock");
  return Clock(epoch, scale);
}

std::vector<std::pair<std::string, std::string>> Clock::environment() const {
  return {{kEpochEnv, text(epoch_)}, {kTimeScaleEnv, text(scale_)}};
}

}  // namespace actionpool::runtime
