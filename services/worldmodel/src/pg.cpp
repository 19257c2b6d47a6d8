#include "pg.hpp"

#include <nlohmann/json.hpp>


namespace actionpool::worldmodel::detail {

std::string with_connect_timeout(const std::string& url, std::chrono::seconds timeout) {
  if (url.find("connect_timeout") != std::string::npos || timeout.count() <= 0) return url;
  const std::string param = "connect_timeout=" + std::to_string(timeout.count());
  if (url.rfind("postgresql://", 0) == 0 || url.rfind("postgres://", 0) == 0)
    return url + (url.find('?') == std::string::npos ? "?" : "&") + param;
  return url.empty() ? param : url + " " + param;
}

Result<std::unique_ptr<pqxx::connection>> connect(const std::string& url, bool migrate_schema,
                                                  const DatabaseTimeouts& timeouts) {
  std::unique_ptr<pqxx::connection> c;
  try {
    c = std::make_unique<pqxx::connection>(with_connect_timeout(url, timeouts.connect));
    if (timeouts.statement.count() > 0 && url.find("statement_timeout") == std::string::npos) {
      pqxx::nontransaction w(*c);
      w.exec("SET statement_timeout = " + std::to_string(timeouts.statement.count()));
    }
  } catch (const std::exception& e) {
    return db_error(e, "connecting to the world-model database");
  }
  if (migrate_schema) {
    auto m = migrate_on(*c);
    if (!m.ok()) return m.error();
  }
  return c;
}

Error db_error(const std::exception& e, std::string_view doing) {
  std::string what = e.what();
  while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
  if (auto* sql = dynamic_cast<const pqxx::sql_error*>(&e)) {
    const std::string& state = sql->sqlstate();
    // Class 23: integrity constraint violation; 22: data exception; 54: program limit (index
    // row size). The library validates first, so these mean input it did not foresee: still the
    // caller's input, said in the library's words (raw server text names columns and bytes).
    auto refused = [&](const char* why) {
      return make_error(ErrorCode::InvalidArgument, std::string(doing) + ": refused: " + why);
    };
    if (state == "23502") return refused("a value is missing or not a number");
    if (state == "23505") return refused("it already exists");
    if (state == "23503") return refused("it refers to an object that does not exist");
    if (state.rfind("23", 0) == 0) return refused("a value breaks a rule of the world model");
    if (state == "22P05" || state == "22021") return refused("a text is not valid UTF-8 or contains NUL");
    if (state == "22003") return refused("a number is out of range");
    if (state.rfind("22", 0) == 0) return refused("a value is not valid for its field");
    if (state.rfind("54", 0) == 0) return refused("a value is too large to store");
    if (state == "57014") return unavailable(std::string(doing) + ": the database did not answer within the statement timeout");
  }
  return unavailable(std::string(doing) + ": " + what);
}

Error unavailable(std::string message) {
  return Error{std::move(message), proto::Severity::Recoverable, {}, ErrorCode::Unavailable};
}

namespace {
// Order matters: parse_object() reads by index.
constexpr const char* kColumns[] = {
    "id", "name", "class", "node",
    "place_x", "place_y", "place_z", "place_a", "place_b", "place_g",
    "place_x_var", "place_y_var", "place_z_var", "place_a_var", "place_b_var", "place_g_var",
    "place_xy_var", "place_xz_var", "place_yz_var",
    "shape", "size", "size_var", "shape_ratio", "shape_ratio_var", "weight", "weight_var",
    "colour", "colour_var", "speed_x", "speed_y", "speed_z", "speed_g", "time", "associations",
    "existence", "version",
    "world_x", "world_y", "world_z", "world_a", "world_b", "world_g",
    "world_xx_var", "world_yy_var", "world_zz_var", "world_xy_var", "world_xz_var", "world_yz_var",
    "world_a_var", "world_b_var", "world_g_var"};

std::string join_columns(const char* prefix) {
  std::string s;
  for (const char* c : kColumns) {
    if (!s.empty()) s += ", ";
    s += prefix;
    s += c;
  }
  return s;
}

std::string select_list() {
  std::string s;
  for (const char* c : kColumns) {
    if (!s.empty()) s += ", ";
    if (std::string_view(c) == "associations") s += "array_to_json(o.associations)::text";
    else s += std::string("o.") + c;
  }
  return s + ", o.pic_front IS NOT NULL, o.pic_back IS NOT NULL";
}
}  // namespace

std::string set_clause() {
  std::string lhs, rhs;
  for (const char* c : kColumns) {
    if (std::string_view(c) == "id") continue;
    if (!lhs.empty()) { lhs += ", "; rhs += ", "; }
    lhs += c;
    rhs += std::string("r.") + c;
  }
  return "(" + lhs + ") = (" + rhs + ")";
}

const std::string kObjectSelect = select_list();
const std::string kObjectSetClause = set_clause();
const std::string kObjectWriteColumns = join_columns("");

Object parse_object(const pqxx::row& r) {
  Object o;
  int i = 0;
  auto d = [&] { return r[i++].as<double>(); };
  o.id = r[i++].as<Id>();
  o.name = r[i++].as<std::string>();
  o.cls = r[i++].as<std::string>();
  o.node = r[i].is_null() ? 0 : r[i].as<Id>();
  ++i;
  o.place = Pose{d(), d(), d(), d(), d(), d()};
  o.place_var.x = d(); o.place_var.y = d(); o.place_var.z = d();
  o.place_var.a = d(); o.place_var.b = d(); o.place_var.g = d();
  o.place_var.xy = d(); o.place_var.xz = d(); o.place_var.yz = d();
  o.shape = r[i++].as<std::string>();
  o.size = d(); o.size_var = d(); o.shape_ratio = d(); o.shape_ratio_var = d();
  if (r[i].is_null()) { o.weight.reset(); ++i; } else o.weight = d();
  o.weight_var = d();
  o.colour = d(); o.colour_var = d();
  o.speed = Velocity{d(), d(), d(), d()};
  o.time = d();
  for (auto& a : nlohmann::json::parse(r[i++].c_str())) o.associations.push_back(a.get<std::string>());
  o.existence = d();
  o.version = r[i++].as<std::int64_t>();
  o.world.pose = Pose{d(), d(), d(), d(), d(), d()};
  double xx = d(), yy = d(), zz = d(), xy = d(), xz = d(), yz = d();
  o.world.position_cov = {xx, xy, xz, xy, yy, yz, xz, yz, zz};
  o.world.var_a = d(); o.world.var_b = d(); o.world.var_g = d();
  o.has_pic_front = r[i++].as<bool>();
  o.has_pic_back = r[i++].as<bool>();
  return o;
}

std::string rows_json(const std::vector<Object>& objects) {
  nlohmann::json rows = nlohmann::json::array();
  for (const Object& o : objects) {
    const auto& c = o.world.position_cov;
    nlohmann::json j = {
        {"id", o.id}, {"name", o.name}, {"class", o.cls},
        {"place_x", o.place.x}, {"place_y", o.place.y}, {"place_z", o.place.z},
        {"place_a", o.place.a}, {"place_b", o.place.b}, {"place_g", o.place.g},
        {"place_x_var", o.place_var.x}, {"place_y_var", o.place_var.y}, {"place_z_var", o.place_var.z},
        {"place_a_var", o.place_var.a}, {"place_b_var", o.place_var.b}, {"place_g_var", o.place_var.g},
        {"place_xy_var", o.place_var.xy}, {"place_xz_var", o.place_var.xz}, {"place_yz_var", o.place_var.yz},
        {"shape", o.shape}, {"size", o.size}, {"size_var", o.size_var},
        {"shape_ratio", o.shape_ratio}, {"shape_ratio_var", o.shape_ratio_var},
        {"weight_var", o.weight_var}, {"colour", o.colour}, {"colour_var", o.colour_var},
        {"speed_x", o.speed.x}, {"speed_y", o.speed.y}, {"speed_z", o.speed.z}, {"speed_g", o.speed.g},
        {"time", o.time}, {"associations", o.associations}, {"existence", o.existence},
        {"version", o.version},
        {"world_x", o.world.pose.x}, {"world_y", o.world.pose.y}, {"world_z", o.world.pose.z},
        {"world_a", o.world.pose.a}, {"world_b", o.world.pose.b}, {"world_g", o.world.pose.g},
        {"world_xx_var", c[0]}, {"world_yy_var", c[4]}, {"world_zz_var", c[8]},
        {"world_xy_var", c[1]}, {"world_xz_var", c[2]}, {"world_yz_var", c[5]},
        {"world_a_var", o.world.var_a}, {"world_b_var", o.world.var_b}, {"world_g_var", o.world.var_g}};
    j["node"] = o.id == kWorldId ? nlohmann::json(nullptr) : nlohmann::json(o.node);
    j["weight"] = o.weight ? nlohmann::json(*o.weight) : nlohmann::json(nullptr);
    rows.push_back(std::move(j));
  }
  return rows.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string id_array(const std::vector<Id>& ids) {
  std::string s = "{";
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(ids[i]);
  }
  return s + "}";
}

}  // namespace actionpool::worldmodel::detail
