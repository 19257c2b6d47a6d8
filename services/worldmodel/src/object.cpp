#include "actionpool/worldmodel/object.hpp"

#include <array>
#include <cmath>
#include <string>

#include "geometry.hpp"

namespace actionpool::worldmodel {

namespace {
constexpr std::array<std::string_view, 6> kShapeNames{"cube", "box", "ball", "cone", "plane", "cylinder"};

Error invalid(std::string message) { return make_error(ErrorCode::InvalidArgument, std::move(message)); }

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  return std::to_string(v);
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
  if (o.name.size() > 200) return invalid("name is longer than 200 characters");
  if (o.cls.empty() || o.cls.size() > 100) return invalid("class must have 1 to 100 characters");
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

  const std::pair<const char*, double> non_negative[] = {
      {"placeX_var", o.place_var.x}, {"placeY_var", o.place_var.y}, {"placeZ_var", o.place_var.z},
      {"placeA_var", o.place_var.a}, {"placeB_var", o.place_var.b}, {"placeG_var", o.place_var.g},
      {"size", o.size},              {"size_var", o.size_var},      {"shape_ratio", o.shape_ratio},
      {"shape_ratio_var", o.shape_ratio_var}, {"weight_var", o.weight_var}, {"colour_var", o.colour_var}};
  for (auto& [field, v] : non_negative) {
    if (!std::isfinite(v)) return invalid(std::string(field) + " is not a finite number (" + num(v) + ")");
    if (v < 0) return invalid(std::string(field) + " is negative (" + num(v) + ")");
  }
  if (o.weight && (!std::isfinite(*o.weight) || *o.weight < 0))
    return invalid("weight must be a finite number >= 0 (" + num(*o.weight) + ")");
  if (!(o.colour >= 0 && o.colour <= 1)) return invalid("colour (hue) must be in [0, 1] (" + num(o.colour) + ")");
  if (!(o.existence >= 0 && o.existence <= 1))
    return invalid("existence must be a probability in [0, 1] (" + num(o.existence) + ")");
  if (o.associations.size() > 32) return invalid("more than 32 associations");
  if (!detail::is_covariance(detail::position_cov(o.place_var)))
    return invalid("the position covariance (placeX_var .. placeYZ_var) is not positive semi-definite");
  return {};
}

}  // namespace actionpool::worldmodel
