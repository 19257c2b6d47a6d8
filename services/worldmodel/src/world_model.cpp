#include "actionpool/worldmodel/world_model.hpp"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "geometry.hpp"
#include "pg.hpp"

namespace actionpool::worldmodel {

using namespace detail;

namespace {

Error not_found(Id id) { return make_error(ErrorCode::NotFound, "object " + std::to_string(id) + " does not exist"); }
Error invalid(std::string m) { return make_error(ErrorCode::InvalidArgument, std::move(m)); }
Error conflict(std::string m) { return make_error(ErrorCode::Conflict, std::move(m)); }

double system_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

template <class F>
auto guard(std::string_view doing, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    return db_error(e, doing);
  }
}

// A write transaction: takes the writer lock (held until commit, see pg.hpp) and records the
// changes, which get their sequence numbers and the notification at commit.
class WriteTx {
 public:
  WriteTx(pqxx::connection& c, bool durable, std::int64_t keep_changes) : w(c), keep_(keep_changes) {
    std::string s = durable ? "" : "SET LOCAL synchronous_commit = off; ";
    w.exec(s + "SELECT pg_advisory_xact_lock(" + std::to_string(kWriterLock) + ")");
  }

  void changed(Id id, ChangeKind kind, std::int64_t version) { changes_.push_back(Change{0, id, kind, version}); }

  void commit() {
    if (!changes_.empty()) {
      nlohmann::json rows = nlohmann::json::array();
      std::int64_t ord = 0;
      for (const Change& c : changes_)
        rows.push_back({{"ord", ++ord}, {"object_id", c.object}, {"kind", to_string(c.kind)}, {"version", c.version}});
      const auto n = static_cast<std::int64_t>(changes_.size());
      auto r = w.exec_params1(
          "WITH s AS (UPDATE wm_state SET seq = seq + $2 RETURNING seq - $2 AS base),"
          " ins AS (INSERT INTO wm_changes (seq, object_id, kind, version)"
          "  SELECT s.base + r.ord, r.object_id, r.kind, r.version"
          "  FROM s, json_to_recordset($1::json) AS r(ord bigint, object_id bigint, kind text, version bigint)"
          "  RETURNING seq)"
          " SELECT max(seq), pg_notify('" + std::string(kChangeChannel) + "', max(seq)::text) FROM ins",
          rows.dump(), n);
      // Prune about every 1000 changes, not on every commit.
      const std::int64_t last = r[0].as<std::int64_t>();
      if (keep_ > 0 && last > keep_ && last / 1000 != (last - n) / 1000)
        w.exec_params("DELETE FROM wm_changes WHERE seq <= $1", last - keep_);
    }
    w.commit();
  }

  pqxx::work w;

 private:
  std::int64_t keep_;
  std::vector<Change> changes_;
};

std::map<Id, Object> load(pqxx::transaction_base& w, const std::vector<Id>& ids) {
  std::map<Id, Object> out;
  if (ids.empty()) return out;
  for (const auto& row : w.exec_prepared("wm_load", id_array(ids))) {
    Object o = parse_object(row);
    out.emplace(o.id, std::move(o));
  }
  return out;
}

std::optional<Object> load_one(pqxx::transaction_base& w, Id id) {
  auto m = load(w, {id});
  if (m.empty()) return std::nullopt;
  return std::move(m.begin()->second);
}

// Everything below the given objects (not the objects themselves).
std::vector<Object> descendants(pqxx::work& w, const std::vector<Id>& ids) {
  std::vector<Object> out;
  for (const auto& row : w.exec_prepared("wm_descendants", id_array(ids))) out.push_back(parse_object(row));
  return out;
}

// The object and its ancestors up to the world.
std::vector<Id> ancestors(pqxx::work& w, Id id) {
  std::vector<Id> out;
  for (const auto& row : w.exec_params(
           "WITH RECURSIVE a(id, node) AS (SELECT id, node FROM objects WHERE id = $1"
           " UNION ALL SELECT o.id, o.node FROM objects o JOIN a ON o.id = a.node) SELECT id FROM a",
           id))
    out.push_back(row[0].as<Id>());
  return out;
}

// Objects with all their ancestors, as a write changes them. World poses are resolved through
// this copy with the full pose covariance (geometry.hpp), so an observation sees the frames as the
// observations before it in the batch left them (issue 14, point 1), and the correlations along
// the tree survive (point 3).
class WorkingTree {
 public:
  explicit WorkingTree(std::map<Id, Object> objects) : objs_(std::move(objects)) {}

  Object* find(Id id) {
    auto it = objs_.find(id);
    return it == objs_.end() ? nullptr : &it->second;
  }
  const PoseCov& world(Id id) {
    if (auto it = world_.find(id); it != world_.end()) return it->second;
    PoseCov w;
    if (id != kWorldId) {
      const Object& o = objs_.at(id);
      w = compose(world(o.node), o.place, local_cov(o.place_var));
    }
    return world_.emplace(id, w).first->second;
  }
  // `from`'s frame in `to`'s frame. Only the local poses on the path between them through their
  // lowest common ancestor contribute: what is above it moves both alike.
  PoseCov relative(Id to, Id from) {
    std::vector<Id> up_to = path(to), up_from = path(from);
    std::set<Id> on_to(up_to.begin(), up_to.end());
    Id common = kWorldId;
    for (Id id : up_from)
      if (on_to.count(id)) {
        common = id;
        break;
      }
    PoseCov a = chain(common, to), b = chain(common, from);
    return compose(inverse(a), b.pose, b.cov);
  }
  // An object changed: every memoised world pose may depend on it.
  void touched() { world_.clear(); }

 private:
  std::vector<Id> path(Id id) {  // id, its parent, ..., the world
    std::vector<Id> out{id};
    while (id != kWorldId) {
      id = objs_.at(id).node;
      out.push_back(id);
    }
    return out;
  }
  PoseCov chain(Id ancestor, Id id) {
    if (id == ancestor) return PoseCov{};
    const Object& o = objs_.at(id);
    return compose(chain(ancestor, o.node), o.place, local_cov(o.place_var));
  }

  std::map<Id, Object> objs_;
  std::map<Id, PoseCov> world_;
};

std::map<Id, Object> lineage(pqxx::transaction_base& w, const std::vector<Id>& ids) {
  std::map<Id, Object> out;
  if (ids.empty()) return out;
  for (const auto& row : w.exec_prepared("wm_lineage", id_array(ids))) {
    Object o = parse_object(row);
    out.emplace(o.id, std::move(o));
  }
  return out;
}

// Writes the objects (created ones inserted) and re-resolves the world frame of them and of
// everything below them; every written object is recorded as a change.
std::map<Id, Object> commit_objects(WriteTx& tx, std::map<Id, Object> objs, const std::set<Id>& created) {
  std::vector<Id> roots;
  for (const auto& [id, o] : objs)
    if (!created.count(id)) roots.push_back(id);
  if (!roots.empty())
    for (Object& d : descendants(tx.w, roots))
      if (!objs.count(d.id)) {
        d.version += 1;
        objs.emplace(d.id, std::move(d));
      }

  std::vector<Id> outside;
  for (const auto& [id, o] : objs)
    if (id != kWorldId && !objs.count(o.node)) outside.push_back(o.node);
  std::map<Id, Object> all = lineage(tx.w, outside);
  for (const auto& [id, o] : objs) all.insert_or_assign(id, o);
  WorkingTree tree(std::move(all));
  std::vector<Object> inserts, updates;
  for (auto& [id, o] : objs) {
    o.world = id == kWorldId ? world_origin() : to_world_pose(tree.world(id));
    (created.count(id) ? inserts : updates).push_back(o);
  }
  if (!inserts.empty())
    tx.w.exec_params("INSERT INTO objects (" + kObjectWriteColumns + ") SELECT " + kObjectWriteColumns +
                         " FROM json_populate_recordset(NULL::objects, $1::json)",
                     rows_json(inserts));
  if (!updates.empty())
    tx.w.exec_prepared("wm_update", rows_json(updates));
  for (const auto& [id, o] : objs) tx.changed(id, created.count(id) ? ChangeKind::Created : ChangeKind::Updated, o.version);
  return objs;
}

Eigen::Matrix3d world_rotation(const WorldPose& w) { return rotation(w.pose.a, w.pose.b, w.pose.g); }

PoseVariance with_position_cov(PoseVariance v, const Eigen::Matrix3d& c) {
  v.x = c(0, 0); v.y = c(1, 1); v.z = c(2, 2);
  v.xy = c(0, 1); v.xz = c(0, 2); v.yz = c(1, 2);
  return v;
}

const char* picture_column(PictureSide side) { return side == PictureSide::Front ? "pic_front" : "pic_back"; }

}  // namespace

struct WorldModel::Impl {
  std::unique_ptr<pqxx::connection> conn;
  Options opt;

  Result<Object> modify(Id id, std::string_view doing, const std::function<Status(Object&, pqxx::work&)>& change);
};

WorldModel::WorldModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WorldModel::WorldModel(WorldModel&&) noexcept = default;
WorldModel& WorldModel::operator=(WorldModel&&) noexcept = default;
WorldModel::~WorldModel() = default;

Result<WorldModel> WorldModel::open(const std::string& url, Options options) {
  auto c = connect(url, options.migrate, options.timeouts);
  if (!c.ok()) return c.error();
  auto impl = std::make_unique<Impl>();
  impl->conn = std::move(c.value());
  impl->opt = std::move(options);
  try {
    auto& conn = *impl->conn;
    conn.prepare("wm_load", "SELECT " + kObjectSelect + " FROM objects o WHERE o.id = ANY($1::bigint[])");
    conn.prepare("wm_descendants",
                 "WITH RECURSIVE d(id) AS (SELECT id FROM objects WHERE node = ANY($1::bigint[])"
                 " UNION SELECT o.id FROM objects o JOIN d ON o.node = d.id)"
                 " SELECT " + kObjectSelect + " FROM objects o JOIN d ON o.id = d.id");
    conn.prepare("wm_lineage",
                 "WITH RECURSIVE a(id, node) AS (SELECT id, node FROM objects WHERE id = ANY($1::bigint[])"
                 " UNION SELECT o.id, o.node FROM objects o JOIN a ON o.id = a.node)"
                 " SELECT " + kObjectSelect + " FROM objects o JOIN a ON o.id = a.id");
    conn.prepare("wm_update", "UPDATE objects o SET " + kObjectSetClause +
                                  " FROM json_populate_recordset(NULL::objects, $1::json) r WHERE o.id = r.id");
    // Candidates from the GiST index on point(world_x, world_y), then the exact sphere test.
    auto typed = [](std::string sql) {  // every parameter typed, so the operators resolve
      for (const char* p : {"$1", "$2", "$3", "$4", "$6", "$7"})
        for (auto at = sql.find(p); at != std::string::npos; at = sql.find(p, at + 10))
          sql.replace(at, 2, std::string(p) + "::float8");
      return sql;
    };
    conn.prepare("wm_near", typed(
                 "SELECT " + kObjectSelect + " FROM objects o"
                 " WHERE point(o.world_x, o.world_y) <@ box(point($1 - $6, $2 - $6), point($1 + $6, $2 + $6))"
                 " AND (o.world_x - $1) * (o.world_x - $1) + (o.world_y - $2) * (o.world_y - $2)"
                 "   + (o.world_z - $3) * (o.world_z - $3) <= $4 * $4"
                 " AND o.id <> 0 AND ($5::text = '' OR o.class = $5::text) AND o.existence >= $7"
                 " ORDER BY (o.world_x - $1) * (o.world_x - $1) + (o.world_y - $2) * (o.world_y - $2)"
                 "   + (o.world_z - $3) * (o.world_z - $3), o.id"));
  } catch (const std::exception& e) {
    return db_error(e, "preparing the world-model statements");
  }
  return WorldModel(std::move(impl));
}

double WorldModel::now() const { return impl_->opt.clock ? impl_->opt.clock() : system_now(); }
const WorldModel::Options& WorldModel::options() const { return impl_->opt; }

// ---- objects ------------------------------------------------------------------------------------

Result<Object> WorldModel::create(const Object& in) {
  auto r = create_all(std::span<const Object>(&in, 1));
  if (!r.ok()) return r.error();
  return std::move(r->front());
}

Result<std::vector<Object>> WorldModel::create_all(std::span<const Object> batch) {
  return guard("creating objects", [&]() -> Result<std::vector<Object>> {
    std::vector<Object> objs(batch.begin(), batch.end());
    std::set<Id> explicit_ids;
    auto which = [&](std::size_t i) { return objs.size() > 1 ? "object #" + std::to_string(i) + " of the batch: " : std::string(); };
    for (std::size_t i = 0; i < objs.size(); ++i) {
      Object& o = objs[i];
      if (o.time == 0) o.time = now();
      if (o.id == kRobotId) return conflict(which(i) + "object id 1 is reserved for the robot (0 = world)");
      // Explicit ids share the sequence with generated ones; bounded, they cannot exhaust it.
      if (o.id > kMaxExplicitId)
        return invalid(which(i) + "explicit object id " + std::to_string(o.id) + " is above " +
                       std::to_string(kMaxExplicitId) + " (give 0 to have one assigned)");
      if (auto e = validate(o); !e.ok()) return make_error(e.error().code, which(i) + e.error().message);
      if (o.id != 0 && !explicit_ids.insert(o.id).second)
        return conflict(which(i) + "object id " + std::to_string(o.id) + " appears twice");
    }
    WriteTx tx(*impl_->conn, true, impl_->opt.keep_changes);
    std::vector<Id> wanted(explicit_ids.begin(), explicit_ids.end());
    for (const Object& o : objs) wanted.push_back(o.node);
    auto existing = load(tx.w, wanted);
    for (Id id : explicit_ids)
      if (existing.count(id)) return conflict("object id " + std::to_string(id) + " already exists");
    std::set<Id> known;  // parents available to the objects that follow
    for (const auto& [id, o] : existing) known.insert(id);
    // Explicit ids first move the sequence past them, so generated ids never collide.
    if (!explicit_ids.empty())
      tx.w.exec_params("SELECT setval('objects_id_seq', greatest($1, (SELECT last_value FROM objects_id_seq)))",
                       *explicit_ids.rbegin());
    std::size_t autos = std::count_if(objs.begin(), objs.end(), [](const Object& o) { return o.id == 0; });
    std::vector<Id> fresh;
    if (autos > 0)
      for (const auto& row : tx.w.exec_params("SELECT nextval('objects_id_seq') FROM generate_series(1, $1)",
                                              static_cast<std::int64_t>(autos)))
        fresh.push_back(row[0].as<Id>());
    std::size_t next_fresh = 0;
    for (std::size_t i = 0; i < objs.size(); ++i) {
      Object& o = objs[i];
      if (!known.count(o.node)) return invalid(which(i) + "parent node " + std::to_string(o.node) + " does not exist");
      if (o.id == 0) o.id = fresh.at(next_fresh++);
      known.insert(o.id);
      if (o.name.empty()) o.name = "object" + std::to_string(o.id);
      o.version = 1;
      o.has_pic_front = o.has_pic_back = false;
    }
    std::map<Id, Object> by_id;
    std::set<Id> created;
    for (const Object& o : objs) {
      by_id.emplace(o.id, o);
      created.insert(o.id);
    }
    auto out = commit_objects(tx, std::move(by_id), created);
    tx.commit();
    std::vector<Object> result;
    result.reserve(objs.size());
    for (const Object& o : objs) result.push_back(out.at(o.id));
    return result;
  });
}

Result<Object> WorldModel::get(Id id) {
  return guard("reading an object", [&]() -> Result<Object> {
    pqxx::nontransaction w(*impl_->conn);
    auto o = load_one(w, id);
    if (!o) return not_found(id);
    return *o;
  });
}

Result<Object> WorldModel::Impl::modify(Id id, std::string_view doing,
                                        const std::function<Status(Object&, pqxx::work&)>& change) {
  return guard(doing, [&]() -> Result<Object> {
    if (id == kWorldId) return conflict("the world (id 0) is the fixed root frame and cannot be changed");
    WriteTx tx(*conn, true, opt.keep_changes);
    auto cur = load_one(tx.w, id);
    if (!cur) return not_found(id);
    Object o = *cur;
    if (auto e = change(o, tx.w); !e.ok()) return e.error();
    if (o.id != id)
      return invalid("an update cannot change the id (" + std::to_string(id) + " -> " + std::to_string(o.id) + ")");
    o.version = cur->version + 1;
    o.world = cur->world;
    o.has_pic_front = cur->has_pic_front;
    o.has_pic_back = cur->has_pic_back;
    if (auto e = validate(o); !e.ok()) return e.error();
    if (o.node != cur->node) {
      if (!load_one(tx.w, o.node)) return invalid("parent node " + std::to_string(o.node) + " does not exist");
      auto up = ancestors(tx.w, o.node);
      if (std::find(up.begin(), up.end(), id) != up.end())
        return conflict("moving object " + std::to_string(id) + " under " + std::to_string(o.node) +
                        " would make a cycle (" + std::to_string(o.node) + " is the object itself or below it)");
    }
    auto out = commit_objects(tx, {{id, o}}, {});
    tx.commit();
    return out.at(id);
  });
}

Result<Object> WorldModel::update(Id id, const std::function<void(Object&)>& edit) {
  return impl_->modify(id, "updating object " + std::to_string(id), [&](Object& o, pqxx::work&) -> Status {
    edit(o);
    return {};
  });
}

Result<Object> WorldModel::reparent(Id id, Id new_parent, bool keep_world_pose) {
  return impl_->modify(id, "moving object " + std::to_string(id), [&](Object& o, pqxx::work& w) -> Status {
    if (keep_world_pose && new_parent != o.node) {
      auto parent = load_one(w, new_parent);
      if (!parent) return invalid("parent node " + std::to_string(new_parent) + " does not exist");
      // Same world pose; the local covariance turned from the old parent's axes into the new one's.
      Eigen::Matrix3d r_old = world_rotation(o.world) * rotation(o.place.a, o.place.b, o.place.g).transpose();
      Eigen::Matrix3d r = world_rotation(parent->world).transpose() * r_old;
      o.place = relative_to(parent->world, o.world.pose);
      o.place_var = with_position_cov(o.place_var, r * position_cov(o.place_var) * r.transpose());
    }
    o.node = new_parent;
    return {};
  });
}

Status WorldModel::remove(Id id, RemoveMode mode) {
  return guard("removing object " + std::to_string(id), [&]() -> Status {
    if (id == kWorldId || id == kRobotId)
      return conflict("object " + std::to_string(id) + " is reserved (0 = world, 1 = robot) and cannot be removed");
    WriteTx tx(*impl_->conn, true, impl_->opt.keep_changes);
    auto cur = load_one(tx.w, id);
    if (!cur) return not_found(id);
    auto below = descendants(tx.w, {id});
    if (!below.empty() && mode == RemoveMode::Refuse)
      return conflict("object " + std::to_string(id) + " has " + std::to_string(below.size()) +
                      " objects below it; remove them first or remove the subtree");
    below.push_back(*cur);
    std::vector<Id> ids;
    for (const Object& o : below) ids.push_back(o.id);
    tx.w.exec_params("DELETE FROM objects WHERE id = ANY($1::bigint[])", id_array(ids));
    for (const Object& o : below) tx.changed(o.id, ChangeKind::Deleted, o.version + 1);
    tx.commit();
    return {};
  });
}

// ---- queries ------------------------------------------------------------------------------------

namespace {
std::vector<Object> parse_all(const pqxx::result& r) {
  std::vector<Object> out;
  out.reserve(r.size());
  for (const auto& row : r) out.push_back(parse_object(row));
  return out;
}
}  // namespace

Result<std::vector<Object>> WorldModel::by_name(std::string_view name) {
  return guard("finding objects by name", [&]() -> Result<std::vector<Object>> {
    pqxx::nontransaction w(*impl_->conn);
    return parse_all(w.exec_params("SELECT " + kObjectSelect + " FROM objects o WHERE o.name = $1 ORDER BY o.id",
                                   std::string(name)));
  });
}

Result<std::vector<Object>> WorldModel::by_class(std::string_view cls, double min_existence) {
  if (!(min_existence >= 0 && min_existence <= 1)) return invalid("by_class: min_existence must be in [0, 1]");
  return guard("finding objects by class", [&]() -> Result<std::vector<Object>> {
    pqxx::nontransaction w(*impl_->conn);
    return parse_all(w.exec_params("SELECT " + kObjectSelect +
                                       " FROM objects o WHERE o.class = $1 AND o.existence >= $2 ORDER BY o.id",
                                   std::string(cls), min_existence));
  });
}

Result<std::vector<Object>> WorldModel::children(Id id) {
  return guard("listing children", [&]() -> Result<std::vector<Object>> {
    pqxx::work w(*impl_->conn);
    if (!load_one(w, id)) return not_found(id);
    return parse_all(
        w.exec_params("SELECT " + kObjectSelect + " FROM objects o WHERE o.node = $1 ORDER BY o.id", id));
  });
}

Result<std::vector<Object>> WorldModel::near(const Point3& p, double radius, std::string_view cls,
                                             double min_existence) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    return invalid("near: the point is not finite");
  if (std::abs(p.x) > kMaxNearRadius || std::abs(p.y) > kMaxNearRadius || std::abs(p.z) > kMaxNearRadius)
    return invalid("near: the point is more than 1e100 m from the origin");
  if (std::isnan(radius) || radius < 0) return invalid("near: the radius must be a finite number >= 0");
  if (!(min_existence >= 0 && min_existence <= 1)) return invalid("near: min_existence must be in [0, 1]");
  radius = std::min(radius, kMaxNearRadius);  // +inf too: it covers every world, and r² stays finite
  // The index box gets slack: its corners p ± r are rounded and could leave out an object the
  // exact sphere test admits (1 ulp inside the radius). The sphere test decides.
  const double box = radius * (1 + 1e-12) + 1e-12 * (1 + std::max(std::abs(p.x), std::abs(p.y)));
  return guard("finding objects near a point", [&]() -> Result<std::vector<Object>> {
    pqxx::nontransaction w(*impl_->conn);
    return parse_all(w.exec_prepared("wm_near", p.x, p.y, p.z, radius, std::string(cls), box, min_existence));
  });
}

Result<std::size_t> WorldModel::archive(double max_existence, double min_age) {
  if (!(max_existence >= 0 && max_existence <= 1)) return invalid("archive: max_existence must be in [0, 1]");
  if (!std::isfinite(min_age) || min_age < 0) return invalid("archive: min_age must be a finite number >= 0");
  return guard("archiving objects", [&]() -> Result<std::size_t> {
    WriteTx tx(*impl_->conn, true, impl_->opt.keep_changes);
    auto gone = tx.w.exec_params(
        "WITH gone AS (DELETE FROM objects o WHERE o.id > 1 AND o.existence <= $1 AND o.time <= $2"
        "  AND NOT EXISTS (SELECT 1 FROM objects c WHERE c.node = o.id) RETURNING o.*)"
        " INSERT INTO objects_archive (" + kObjectWriteColumns + ") SELECT " + kObjectWriteColumns +
            " FROM gone RETURNING id, version",
        max_existence, now() - min_age);
    for (const auto& row : gone) tx.changed(row[0].as<Id>(), ChangeKind::Deleted, row[1].as<std::int64_t>() + 1);
    tx.commit();
    return gone.size();
  });
}

Result<std::int64_t> WorldModel::count() {
  return guard("counting objects", [&]() -> Result<std::int64_t> {
    pqxx::nontransaction w(*impl_->conn);
    return w.exec1("SELECT count(*) FROM objects")[0].as<std::int64_t>();
  });
}

// ---- pictures -----------------------------------------------------------------------------------

Status WorldModel::set_picture(Id id, PictureSide side, std::span<const std::uint8_t> bytes) {
  if (auto checked = check_picture(bytes, impl_->opt.max_picture_bytes); !checked.ok()) {
    Error e = checked.error();
    e.message = std::string(to_string(side)) + " of object " + std::to_string(id) + ": " + e.message;
    return e;
  }
  return guard("storing a picture", [&]() -> Status {
    WriteTx tx(*impl_->conn, true, impl_->opt.keep_changes);
    auto r = tx.w.exec_params(std::string("UPDATE objects SET ") + picture_column(side) +
                                  " = $2, version = version + 1 WHERE id = $1 RETURNING version",
                              id, pqxx::binarystring(bytes.data(), bytes.size()));
    if (r.empty()) return not_found(id);
    tx.changed(id, ChangeKind::Updated, r[0][0].as<std::int64_t>());
    tx.commit();
    return {};
  });
}

Status WorldModel::clear_picture(Id id, PictureSide side) {
  return guard("clearing a picture", [&]() -> Status {
    WriteTx tx(*impl_->conn, true, impl_->opt.keep_changes);
    auto r = tx.w.exec_params(std::string("UPDATE objects SET ") + picture_column(side) +
                                  " = NULL, version = version + 1 WHERE id = $1 RETURNING version",
                              id);
    if (r.empty()) return not_found(id);
    tx.changed(id, ChangeKind::Updated, r[0][0].as<std::int64_t>());
    tx.commit();
    return {};
  });
}

Result<Picture> WorldModel::picture(Id id, PictureSide side) {
  return guard("reading a picture", [&]() -> Result<Picture> {
    pqxx::nontransaction w(*impl_->conn);
    auto r = w.exec_params(std::string("SELECT ") + picture_column(side) + " FROM objects WHERE id = $1", id);
    if (r.empty()) return not_found(id);
    if (r[0][0].is_null())
      return make_error(ErrorCode::NotFound, "object " + std::to_string(id) + " has no " + std::string(to_string(side)));
    pqxx::binarystring b(r[0][0]);
    Picture p;
    p.bytes.assign(b.data(), b.data() + b.size());
    p.format = detect_picture_format(p.bytes).value_or(PictureFormat::Jpeg);
    return p;
  });
}

// ---- observations -------------------------------------------------------------------------------

namespace {

// Why an observation is not fused: it is older than the object's last evidence, and under a
// motion model with process noise an old measurement is correlated with the prediction since
// (fusing it as if independent would make the estimate over-confident). Counted in BatchResult.
Error out_of_order(const Observation& obs, const Object& o) {
  return make_error(ErrorCode::Conflict,
                    "observation of object " + std::to_string(obs.object) + ": taken at t = " + std::to_string(obs.time) +
                        ", before its last evidence at t = " + std::to_string(o.time) +
                        " (out of order; with process noise it cannot be fused at its own time)");
}

bool carries_motion(const Observation& obs) { return obs.position || obs.heading || obs.velocity; }

// thesis §5.4: the model keeps the present. An observation newer than the estimate first brings
// the estimate to its own time (constant velocity, variance grown by the process noise). One
// older than the estimate is brought forward instead: under a deterministic motion model
// (process_noise = 0) a measurement of the state at t_obs is, through the known motion, a
// measurement of the state at t_est (x_est = x_obs + v (t_est - t_obs)); with process noise it is
// refused before apply() (out_of_order). The Gaussian product with the measurement, turned into
// the parent's frame, gives the new estimate.
void apply(Object& o, const Observation& obs, WorkingTree& tree, const WorldModel::Options& opt) {
  if (obs.detected) {
    double dt = obs.time - o.time;
    if (dt > 0) {
      o.place = extrapolate(o, obs.time);
      o.place_var.x += opt.process_noise * dt;
      o.place_var.y += opt.process_noise * dt;
      o.place_var.z += opt.process_noise * dt;
      o.place_var.g = std::min(o.place_var.g + opt.heading_noise * dt, kUnknownAngleVariance);
    }
    const double lag = dt < 0 ? -dt : 0;  // how far the measurement is brought forward
    Id frame = obs.position ? obs.position->frame : o.node;
    // The measurement as a pose in its frame (the object upright in it, turned by the heading),
    // then in the parent's frame with the uncertainty of every local pose between the two.
    Pose mp;
    Matrix6d mc = Matrix6d::Zero();
    if (obs.position) {
      const Gaussian3& g = obs.position->position;
      mp.x = g.mean[0];
      mp.y = g.mean[1];
      mp.z = g.mean[2];
      mc.topLeftCorner<3, 3>() = to_matrix(g.cov);
    }
    if (obs.heading) {
      mp.g = obs.heading->mean;
      mc(5, 5) = obs.heading->var;
    }
    PoseCov rel;  // the measurement frame in the parent's frame
    PoseCov in_parent{mp, mc};
    if (frame != o.node) {
      rel = tree.relative(o.node, frame);
      in_parent = compose(rel, mp, mc);
    }
    const Eigen::Matrix3d r_in = rotation(rel.pose.a, rel.pose.b, rel.pose.g);  // measurement frame -> parent frame
    if (obs.position) {
      Gaussian3 m{{in_parent.pose.x + o.speed.x * lag, in_parent.pose.y + o.speed.y * lag,
                   in_parent.pose.z + o.speed.z * lag},
                  to_array(in_parent.cov.topLeftCorner<3, 3>())};
      Gaussian3 prior{{o.place.x, o.place.y, o.place.z}, to_array(position_cov(o.place_var))};
      Gaussian3 post = fuse(prior, m);
      o.place.x = post.mean[0];
      o.place.y = post.mean[1];
      o.place.z = post.mean[2];
      o.place_var = with_position_cov(o.place_var, to_matrix(post.cov));
    }
    if (obs.heading) {
      Gaussian1 post = fuse_angle({o.place.g, o.place_var.g},
                                  {wrap_angle(in_parent.pose.g + o.speed.g * lag), in_parent.cov(5, 5)});
      o.place.g = post.mean;
      o.place_var.g = post.var;
    }
    if (obs.velocity && lag == 0) {  // an older velocity is not the present one
      Eigen::Vector3d v = r_in * Eigen::Vector3d(obs.velocity->x, obs.velocity->y, obs.velocity->z);
      o.speed = Velocity{v.x(), v.y(), v.z(), obs.velocity->g};
    }
    if (obs.size) {
      Gaussian1 post = fuse({o.size, o.size_var}, *obs.size);
      o.size = std::max(0.0, post.mean);
      o.size_var = post.var;
    }
    if (obs.colour) {
      Gaussian1 post = fuse_hue({o.colour, o.colour_var}, *obs.colour);
      o.colour = post.mean;
      o.colour_var = post.var;
    }
    o.time = std::max(o.time, obs.time);
  }
  o.existence = update_existence(o.existence, obs.detected, obs.sensor, opt.existence_floor);
}

}  // namespace

Result<BatchResult> WorldModel::observe(std::span<const Observation> batch, bool durable) {
  return guard("fusing observations", [&]() -> Result<BatchResult> {
    BatchResult result;
    std::vector<std::size_t> valid;
    std::set<Id> wanted;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (auto e = validate(batch[i]); !e.ok()) {
        result.rejected.emplace_back(i, e.error());
        continue;
      }
      if (batch[i].position && batch[i].position->frame == batch[i].object) {
        result.rejected.emplace_back(i, invalid("observation: object " + std::to_string(batch[i].object) +
                                                     " cannot be measured in its own frame"));
        continue;
      }
      valid.push_back(i);
      wanted.insert(batch[i].object);
      if (batch[i].position) wanted.insert(batch[i].position->frame);
    }
    if (valid.empty()) return result;

    WriteTx tx(*impl_->conn, durable, impl_->opt.keep_changes);
    WorkingTree tree(lineage(tx.w, std::vector<Id>(wanted.begin(), wanted.end())));
    const bool deterministic = impl_->opt.process_noise == 0 && impl_->opt.heading_noise == 0;

    std::map<Id, std::int64_t> stored_version;  // of the objects the batch changed
    for (std::size_t i : valid) {
      const Observation& obs = batch[i];
      Object* o = tree.find(obs.object);
      if (!o) {
        result.rejected.emplace_back(i, invalid("observation of object " + std::to_string(obs.object) +
                                                     ": the object does not exist"));
        continue;
      }
      if (obs.position && obs.position->frame != o->node && !tree.find(obs.position->frame)) {
        result.rejected.emplace_back(i, invalid("observation of object " + std::to_string(obs.object) +
                                                     ": frame " + std::to_string(obs.position->frame) +
                                                     " does not exist"));
        continue;
      }
      if (obs.detected && obs.time < o->time && carries_motion(obs) && !deterministic) {
        result.rejected.emplace_back(i, out_of_order(obs, *o));
        ++result.out_of_order;
        continue;
      }
      stored_version.try_emplace(obs.object, o->version);
      apply(*o, obs, tree, impl_->opt);
      tree.touched();
      ++result.applied;
    }
    std::map<Id, Object> changed;
    for (const auto& [id, version] : stored_version) {
      Object o = *tree.find(id);
      o.version = version + 1;
      if (auto e = validate(o); !e.ok())  // cannot happen with valid inputs; never write a bad row
        return make_error(ErrorCode::InvalidArgument, "fusing observations of object " + std::to_string(id) +
                                                          " gave an invalid object: " + e.error().message);
      changed.emplace(id, std::move(o));
    }
    if (!changed.empty()) commit_objects(tx, std::move(changed), {});
    tx.commit();
    std::sort(result.rejected.begin(), result.rejected.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    return result;
  });
}

Result<Object> WorldModel::observe(const Observation& observation) {
  auto r = observe(std::span<const Observation>(&observation, 1), true);
  if (!r.ok()) return r.error();
  if (!r->rejected.empty()) return r->rejected.front().second;
  return get(observation.object);
}

// ---- change events and snapshot -----------------------------------------------------------------

Result<std::int64_t> WorldModel::sequence() {
  return guard("reading the change sequence", [&]() -> Result<std::int64_t> {
    pqxx::nontransaction w(*impl_->conn);
    return w.exec1("SELECT seq FROM wm_state")[0].as<std::int64_t>();
  });
}

namespace detail {
ChangeKind parse_kind(std::string_view s) {
  if (s == "created") return ChangeKind::Created;
  if (s == "deleted") return ChangeKind::Deleted;
  return ChangeKind::Updated;
}

Result<std::vector<Change>> changes_after(pqxx::work& w, std::int64_t after, std::size_t limit) {
  auto head = w.exec1("SELECT (SELECT seq FROM wm_state), (SELECT min(seq) FROM wm_changes)");
  std::int64_t last = head[0].as<std::int64_t>();
  if (last > after && (head[1].is_null() || head[1].as<std::int64_t>() > after + 1))
    return make_error(ErrorCode::Conflict, "changes after " + std::to_string(after) +
                                               " were pruned; take a snapshot and continue from its sequence number");
  std::vector<Change> out;
  for (const auto& row : w.exec_params(
           "SELECT seq, object_id, kind, version FROM wm_changes WHERE seq > $1 ORDER BY seq LIMIT $2", after,
           static_cast<std::int64_t>(limit)))
    out.push_back(Change{row[0].as<std::int64_t>(), row[1].as<Id>(), parse_kind(row[2].c_str()),
                         row[3].as<std::int64_t>()});
  return out;
}
}  // namespace detail

std::string_view to_string(ChangeKind kind) {
  switch (kind) {
    case ChangeKind::Created: return "created";
    case ChangeKind::Updated: return "updated";
    case ChangeKind::Deleted: return "deleted";
  }
  return "updated";
}

Result<std::vector<Change>> WorldModel::changes_since(std::int64_t after_seq, std::size_t limit) {
  return guard("reading changes", [&]() -> Result<std::vector<Change>> {
    pqxx::work w(*impl_->conn);
    return changes_after(w, after_seq, limit);
  });
}

Result<Snapshot> WorldModel::snapshot(bool with_pictures) {
  return guard("taking a snapshot", [&]() -> Result<Snapshot> {
    pqxx::transaction<pqxx::repeatable_read, pqxx::read_only> t(*impl_->conn);
    Snapshot s;
    s.seq = t.exec1("SELECT seq FROM wm_state")[0].as<std::int64_t>();
    s.objects = parse_all(t.exec("SELECT " + kObjectSelect + " FROM objects o ORDER BY o.id"));
    if (with_pictures)
      for (const auto& row : t.exec("SELECT id, pic_front, pic_back FROM objects"
                                    " WHERE pic_front IS NOT NULL OR pic_back IS NOT NULL")) {
        ObjectPictures pics;
        auto read = [&](int col) -> std::optional<Picture> {
          if (row[col].is_null()) return std::nullopt;
          pqxx::binarystring b(row[col]);
          Picture p;
          p.bytes.assign(b.data(), b.data() + b.size());
          p.format = detect_picture_format(p.bytes).value_or(PictureFormat::Jpeg);
          return p;
        };
        pics.front = read(1);
        pics.back = read(2);
        s.pictures.emplace(row[0].as<Id>(), std::move(pics));
      }
    return s;
  });
}

Status WorldModel::prune_changes(std::int64_t up_to_seq) {
  return guard("pruning changes", [&]() -> Status {
    pqxx::work w(*impl_->conn);
    w.exec_params("DELETE FROM wm_changes WHERE seq <= $1", up_to_seq);
    w.commit();
    return {};
  });
}

}  // namespace actionpool::worldmodel
