#pragma once
// Shared by the world-model tests: a fresh database with the schema, a WorldModel on it, and a
// fingerprint of everything stored (to check that refused input changed nothing).
#include <doctest/doctest.h>

#include <string>

#include "actionpool/worldmodel/world_model.hpp"
#include "pg_cluster.hpp"

namespace wm = actionpool::worldmodel;

struct WmFixture {
  actionpool::test::PgTestDatabase db;
  wm::WorldModel model;
  double clock = 1000.0;  // a settable "now" for the model

  explicit WmFixture(const std::string& tag = "wm") : db(tag), model(open(db.url(), &clock)) {}

  static wm::WorldModel open(const std::string& url, double* clock) {
    wm::WorldModel::Options o;
    o.clock = [clock] { return *clock; };
    auto m = wm::WorldModel::open(url, o);
    if (!m.ok()) FAIL("opening the world model: " << m.error().message);
    return std::move(m.value());
  }

  // Every row of objects (pictures included) and the change counter, hashed.
  std::string fingerprint() const {
    return db.scalar(
        "SELECT (SELECT count(*) FROM objects) || ':' || (SELECT seq FROM wm_state) || ':' ||"
        " (SELECT count(*) FROM wm_changes) || ':' || (SELECT md5(string_agg(t::text, '|' ORDER BY id)) FROM objects t)");
  }

  wm::Object make(const std::string& name, wm::Id parent, double x, double y, double z = 0) {
    wm::Object o;
    o.name = name;
    o.node = parent;
    o.place = wm::Pose{x, y, z, 0, 0, 0};
    o.place_var = wm::PoseVariance{0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0, 0, 0};
    auto r = model.create(o);
    if (!r.ok()) FAIL("create " << name << ": " << r.error().message);
    return r.value();
  }
};
