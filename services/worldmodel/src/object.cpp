#include "actionpool/worldmodel/object.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "actionpool/proto/text.hpp"
#include "geometry.hpp"

namespace actionpool::worldmodel {

namespace {
constexpr std::array<std::string_view, 6> kShapeNames{"cube", "box", "ball", "cone", "plane", "cylinder"};

Error invalid(std::string message) { return make_error(ErrorCode::InvalidArgument, std::move(message)); }

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);  // 1e+300, not 301 digits
  return buf;
}
}  // namespace

std::optional<Shape> parse_shape(std::string_view name) {
  for (std::size_t i = 0; i < kShapeNames.size(); ++i)
    if (kShapeNames[i] == name) return static_cast<Shape>(i);
  return std::nullopt;
}

std::string_view to_string(Shape shape) { return kShapeNames.at(static_cast<std::size_t>(shape)); }

Status validate(const Object& o) {
  if (o.id < 0) return invalid("id " + std::to_string(o.id) + " is negative");
  if (auto why = proto::check_text_field("name", o.name, kMaxNameChars, true)) return invalid(*why);
  if (auto why = proto::check_text_field("class", o.cls, kMaxClassChars)) return invalid(*why);
  if (auto why = proto::text_problem(o.shape)) return invalid("shape " + *why);
  for (const std::string& a : o.associations)
    if (auto why = proto::check_text_field("association", a, kMaxNameChars)) return invalid(*why);
  if (o.id != kWorldId && o.node < 0) return invalid("node " + std::to_string(o.node) + " is not an object id");
  if (!parse_shape(o.shape))
    return invalid("shape '" + o.shape + "' is not one of cube, box, ball, cone, plane, cylinder");

  const std::pair<const char*, double> finite[] = {
      {"placeX", o.place.x},         {"placeY", o.place.y},          {"placeZ", o.place.z},
      {"placeA", o.place.a},         {"placeB", o.place.b},          {"placeG", o.place.g},
      {"placeXY_var", o.place_var.xy}, {"placeXZ_var", o.place_var.xz}, {"placeYZ_var", o.place_var.yz},
      {"speedX", o.speed.x},         {"speedY", o.speed.y},          {"speedZ", o.speed.z},
      {"speedG", o.speed.g},         {"time", o.time}};
  for (auto& [field, v] : finite)
    if (!std::isfinite(v)) return invalid(std::string(field) + " is not a finite number (" + num(v) + ")");
  const std::pair<const char*, double> bounded[] = {
      {"placeX", o.place.x}, {"placeY", o.place.y}, {"placeZ", o.place.z},
      {"speedX", o.speed.x}, {"speedY", o.speed.y}, {"speedZ", o.speed.z}, {"speedG", o.speed.g}, {"time", o.time}};
  for (std::size_t i = 0; i < std::size(bounded); ++i) {
    const double limit = i < 3 ? kMaxCoordinate : i < 7 ? kMaxSpeed : kMaxTime;
    if (std::fabs(bounded[i].second) > limit)
      return invalid(std::string(bounded[i].first) + " is outside [-" + num(limit) + ", " + num(limit) + "] (" +
                     num(bounded[i].second) + ")");
  }

  const std::pair<const char*, double> non_negative[] = {
      {"placeX_var", o.place_var.x}, {"placeY_var", o.place_var.y}, {"placeZ_var", o.place_var.z},
      {"placeA_var", o.place_var.a}, {"placeB_var", o.place_var.b}, {"placeG_var", o.place_var.g},
      {"size", o.size},              {"size_var", o.size_var},      {"shape_ratio", o.shape_ratio},
      {"shape_ratio_var", o.shape_ratio_var}, {"weight_var", o.weight_var}, {"colour_var", o.colour_var}};
  for (auto& [field, v] : non_negative) {
    if (!std::isfinite(v)) return invalid(std::string(field) + " is not a finite number (" + num(v) + ")");
    if (v < 0) return invalid(std::string(field) + " is negative (" + num(v) + ")");
    if (v > kMaxMagnitude) return invalid(std::string(field) + " is larger than " + num(kMaxMagnitude) + " (" + num(v) + ")");
  }
  if (std::fabs(o.place_var.xy) > kMaxMagnitude || std::fabs(o.place_var.xz) > kMaxMagnitude ||
      std::fabs(o.place_var.yz) > kMaxMagnitude)
    return invalid("a covariance (placeXY_var .. placeYZ_var) is larger than " + num(kMaxMagnitude));
  if (o.weight && (!std::isfinite(*o.weight) || *o.weight < 0 || *o.weight > kMaxMagnitude))
    return invalid("weight must be a number from 0 to " + num(kMaxMagnitude) + " (" + num(*o.weight) + ")");
  if (!(o.colour >= 0 && o.colour <= 1)) return invalid("colour (hue) must be in [0, 1] (" + num(o.colour) + ")");
  if (!(o.existence >= 0 && o.existence <= 1))
    return invalid("existence must be a probability in [0, 1] (" + num(o.existence) + ")");
  if (o.associations.size() > 32) return invalid("more than 32 associations");
  if (!detail::is_covariance(detail::position_cov(o.place_var)))
    return invalid("the position covariance (placeX_var .. placeYZ_var) is not positive semi-definite");
  return {};
}

}  // namespace actionpool::worldmodel
