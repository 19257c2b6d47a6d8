#include "hal_common.hpp"

#include <cmath>

namespace actionpool::utasks::hal_detail {

const proto::Value* Params::find(std::string_view name) const {
  auto it = ctx_.inputs.find(name);
  if (it == ctx_.inputs.end() || it->second.is_unknown()) return nullptr;
  // An empty string is "not given" too: unset plan variables often arrive as "".
  if (it->second.type() == proto::ValueType::String && it->second.as_string().empty()) return nullptr;
  return &it->second;
}

bool Params::has(std::string_view name) const { return find(name) != nullptr; }

void Params::missing(std::string_view name) {
  if (error_.empty()) error_ = utask_ + ": parameter '" + std::string(name) + "' is missing";
}

void Params::invalid(std::string_view name, const std::string& why) {
  if (error_.empty()) error_ = utask_ + ": parameter '" + std::string(name) + "' " + why;
}

std::optional<double> Params::number(std::string_view name) {
  const proto::Value* v = find(name);
  if (!v) return std::nullopt;
  auto d = v->as_double();
  if (!d || !std::isfinite(*d)) {
    invalid(name, "must be a number, got '" + v->as_string() + "'");
    return std::nullopt;
  }
  return d;
}

std::optional<double> Params::require_number(std::string_view name) {
  if (!has(name)) {
    missing(name);
    return std::nullopt;
  }
  return number(name);
}

std::optional<std::int64_t> Params::integer(std::string_view name) {
  const proto::Value* v = find(name);
  if (!v) return std::nullopt;
  auto i = v->as_int();
  if (!i) invalid(name, "must be an integer, got '" + v->as_string() + "'");
  return i;
}

std::optional<std::int64_t> Params::require_integer(std::string_view name) {
  if (!has(name)) {
    missing(name);
    return std::nullopt;
  }
  return integer(name);
}

std::optional<std::string> Params::text(std::string_view name) {
  const proto::Value* v = find(name);
  if (!v) return std::nullopt;
  return v->as_string();
}

std::optional<std::string> Params::require_text(std::string_view name) {
  if (!has(name)) {
    missing(name);
    return std::nullopt;
  }
  return text(name);
}

hal::Step fatal(std::string_view utask, const std::string& what) {
  return hal::Step::fail(std::string(utask) + ": " + what, proto::Severity::Fatal);
}

hal::Step from_error(std::string_view utask, const proto::Error& e) {
  return hal::Step::fail(std::string(utask) + ": " + e.message, e.severity);
}

hal::Resource* find_resource(hal::UTaskContext& ctx, Params& p, std::string_view fallback, std::string* name) {
  *name = p.text("resource").value_or(std::string(fallback));
  return ctx.robot.resource(*name);
}

std::optional<hal::Pose2> robot_pose(hal::Robot& robot) {
  if (auto* loc = robot.localization()) return loc->pose().pose;
  if (auto* base = robot.resource("base")) {
    const auto s = base->state();
    if (s.pose.size() >= 3) return hal::Pose2{s.pose[0], s.pose[1], s.pose[2]};
  }
  return std::nullopt;
}

void look_at(const hal::CameraGeometry& cam, const hal::Pose2& at, double x, double y, double z, double* pan, double* tilt) {
  const double c = std::cos(at.theta), s = std::sin(at.theta);
  const double px = at.x + c * cam.ptu_in_robot.x - s * cam.ptu_in_robot.y;
  const double py = at.y + s * cam.ptu_in_robot.x + c * cam.ptu_in_robot.y;
  const double dx = x - px, dy = y - py;
  *pan = std::remainder(std::atan2(dy, dx) - at.theta - cam.ptu_in_robot.theta, 2 * M_PI);
  *tilt = std::atan2(z - cam.height_above_floor, std::hypot(dx, dy));
}

void ReservationDriver::begin(hal::Resource& resource, const hal::Target& target, hal::UTaskContext& ctx) {
  cancel();
  auto state = std::make_shared<State>();
  state_ = state;
  auto wake = ctx.wake;
  reservation_ = resource.reserve(target, [state, wake](proto::Status status) {
    if (state->done) return;
    state->done = true;
    if (!status.ok()) state->error = status.error();
    if (wake) wake();
  });
}

void ReservationDriver::pause() {
  if (active()) reservation_->pause();
}

void ReservationDriver::resume() {
  if (active()) reservation_->resume();
}

void ReservationDriver::cancel() {
  if (reservation_ && !finished()) {
    state_->done = true;  // ignore a completion that races the cancel
    state_->error = proto::Error{"cancelled", proto::Severity::Recoverable, {}};
    reservation_->cancel();
  }
  reservation_.reset();
}

}  // namespace actionpool::utasks::hal_detail
