// The HumanTracker's heuristics one by one (thesis Ch. 7.1.2), fed leg candidates directly:
// two legs, leg spacing, motion, maximum speed, minimum distance between humans, and track
// management (birth, confirmation, deletion).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <numbers>

#include "actionpool/perception/human_tracker.hpp"

using namespace actionpool::perception;

namespace {
LegCandidate leg(double x, double y) { return LegCandidate{{x, y}, 0.12, 0.005, 8}; }
const VisibilityFn always = [](const Eigen::Vector2d&) { return true; };

// Legs of a human at (x, y) walking along +x, swinging as it goes.
std::vector<LegCandidate> walker(double x, double y, double speed) {
  const double swing = speed > 0 ? 0.18 * std::sin(2 * std::numbers::pi * x / 1.2) : 0.0;
  return {leg(x + swing, y + 0.125), leg(x - swing, y - 0.125)};
}

int confirmed(const HumanTracker& tr) {
  int n = 0;
  for (const auto& t : tr.tracks()) n += t.confirmed ? 1 : 0;
  return n;
}
}  // namespace

TEST_CASE("a human standing still is confirmed within 1 s by two legs, spacing and persistence") {
  // Issue 14, point 9: 0.55 m in front of the robot, both legs seen in every scan, never moving.
  HumanTracker tr;
  double t = 0;
  int scans_to_confirm = -1;
  for (int k = 0; k < 150; ++k, t += 0.1) {
    tr.update(t, walker(0.55, 0.0, 0), always);
    if (scans_to_confirm < 0 && confirmed(tr) == 1) scans_to_confirm = k + 1;
  }
  MESSAGE("scans from first sight to confirmation of a standing human: " << scans_to_confirm);
  CHECK(scans_to_confirm > 1);    // one scan is not enough
  CHECK(scans_to_confirm <= 10);  // 1 s at 10 Hz
  REQUIRE(tr.tracks().size() == 1);
  CHECK(tr.tracks()[0].existence > 0.9);
  // When it walks off it stays the same confirmed track.
  double x = 0.55;
  for (int k = 0; k < 30; ++k, t += 0.1) {
    x += 0.1;
    tr.update(t, walker(x, 0.0, 1.0), always);
  }
  REQUIRE(tr.tracks().size() == 1);
  CHECK(tr.tracks()[0].confirmed);
  CHECK(tr.tracks()[0].filter.velocity().x() == doctest::Approx(1.0).epsilon(0.2));
  CHECK(std::abs(tr.tracks()[0].filter.position().x() - x) < 0.1);
}

TEST_CASE("still leg-shaped posts the robot knows to be static are never a human") {
  // Two table legs 0.25 m apart, as thick as legs: shape alone would make them a standing human.
  const std::vector<LegCandidate> posts{leg(2.0, 1.125), leg(2.0, 0.875)};
  const StaticFn on_map = [&](const Eigen::Vector2d& p) {
    for (const auto& q : posts)
      if ((p - q.centre).norm() < 0.1) return true;
    return false;
  };
  HumanTracker known;
  HumanTracker unknown;
  for (int k = 0; k < 100; ++k) {
    known.update(k * 0.1, posts, always, on_map);
    unknown.update(k * 0.1, posts, always);
  }
  CHECK(known.tracks().empty());
  CHECK(confirmed(unknown) == 1);  // what the map tells is what keeps them out
  // Posts of unlike width, or too close together for two legs, do not confirm without the map.
  HumanTracker unlike;
  for (int k = 0; k < 100; ++k)
    unlike.update(k * 0.1, {LegCandidate{{2.0, 1.125}, 0.08, 0.005, 8}, LegCandidate{{2.0, 0.875}, 0.2, 0.005, 8}}, always);
  CHECK(confirmed(unlike) == 0);
}

TEST_CASE("one leg alone, or legs too far apart, make no human") {
  HumanTracker tr;
  for (int k = 0; k < 50; ++k) tr.update(k * 0.1, {leg(1.0 + 0.1 * k, 1.0)}, always);
  CHECK(tr.tracks().empty());
  HumanTracker apart;
  for (int k = 0; k < 50; ++k) apart.update(k * 0.1, {leg(1.0 + 0.1 * k, 1.0), leg(1.0 + 0.1 * k, 1.8)}, always);
  CHECK(apart.tracks().empty());
}

TEST_CASE("a pair that moves faster than a human is not confirmed") {
  HumanTracker tr;
  double x = 0;
  for (int k = 0; k < 60; ++k) {
    x += 0.35;  // 3.5 m/s
    tr.update(k * 0.1, walker(x, 1.0, 3.5), always);
  }
  CHECK(confirmed(tr) == 0);
  for (const auto& t : tr.tracks()) CHECK(t.filter.velocity().norm() <= tr.params().max_speed + 1e-9);
  // The same pair is a human for a tracker that allows 5 m/s: it was the speed limit that refused it.
  HumanTrackerParams fast;
  fast.max_speed = 5.0;
  HumanTracker tr5(fast);
  x = 0;
  for (int k = 0; k < 60; ++k) {
    x += 0.35;
    tr5.update(k * 0.1, walker(x, 1.0, 3.5), always);
  }
  CHECK(confirmed(tr5) == 1);
}

TEST_CASE("two humans are never closer than the minimum distance: one track for nearby pairs") {
  HumanTracker tr;
  double x = 1.0;
  for (int k = 0; k < 40; ++k) {
    x += 0.1;
    auto legs = walker(x, 1.0, 1.0);
    for (const auto& l : walker(x + 0.3, 1.0, 1.0)) legs.push_back(l);  // a second pair 0.3 m ahead
    tr.update(k * 0.1, legs, always);
    for (std::size_t a = 0; a < tr.tracks().size(); ++a)
      for (std::size_t b = a + 1; b < tr.tracks().size(); ++b)
        CHECK((tr.tracks()[a].filter.position() - tr.tracks()[b].filter.position()).norm() >= tr.params().min_human_distance);
  }
  // One track, as the name says: no tracks at all would pass the distance check above.
  CHECK(tr.params().min_human_distance > 0.3);
  CHECK(tr.tracks().size() == 1);
  CHECK(confirmed(tr) == 1);
}

TEST_CASE("a human who leaves is deleted: by misses in view, or after max_coast_unseen out of view") {
  for (bool in_view : {true, false}) {
    CAPTURE(in_view);
    HumanTracker tr;
    double x = 1.0, t = 0;
    for (int k = 0; k < 30; ++k, t += 0.1) tr.update(t, walker(x += 0.1, 1.0, 1.0), always);
    REQUIRE(confirmed(tr) == 1);
    const int id = tr.tracks()[0].id;
    const VisibilityFn vis = [in_view](const Eigen::Vector2d&) { return in_view; };
    bool ended = false;
    double ended_at = 0;
    for (int k = 0; k < 120 && !ended; ++k, t += 0.1) {
      tr.update(t, {}, vis);
      for (const auto& e : tr.ended()) ended = ended || e.id == id;
      ended_at = t;
    }
    CHECK(ended);
    CHECK(tr.tracks().empty());
    const double gone_for = ended_at - 2.9;
    MESSAGE("deleted after " << gone_for << " s " << std::string(in_view ? "in view (misses)" : "out of view (coasting)"));
    if (in_view) CHECK(gone_for < 1.0);
    else CHECK(gone_for == doctest::Approx(tr.params().max_coast_unseen).epsilon(0.05));
  }
}

TEST_CASE("a track that leaves the field of view says so, and its uncertainty grows while unseen") {
  // Issue 14, point 11: the human walks into the blind zone behind the robot.
  HumanTracker tr;
  double x = 1.0, t = 0;
  for (int k = 0; k < 30; ++k, t += 0.1) tr.update(t, walker(x += 0.1, 1.0, 1.0), always);
  REQUIRE(confirmed(tr) == 1);
  CHECK(tr.tracks()[0].in_view);
  const double var0 = tr.tracks()[0].filter.covariance()(0, 0);
  const VisibilityFn blind = [](const Eigen::Vector2d&) { return false; };
  double last_var = var0;
  for (int k = 0; k < 50; ++k, t += 0.1) {  // 5 s unseen: longer than max_coast, kept
    tr.update(t, {}, blind);
    REQUIRE(tr.tracks().size() == 1);
    CHECK_FALSE(tr.tracks()[0].in_view);
    CHECK(tr.tracks()[0].filter.covariance()(0, 0) > last_var);
    last_var = tr.tracks()[0].filter.covariance()(0, 0);
  }
  CHECK(tr.tracks()[0].confirmed);
  CHECK(last_var > 10 * var0);
  // Back in view at the predicted place: the same track, in view again.
  const int id = tr.tracks()[0].id;
  x = tr.tracks()[0].filter.position().x();
  tr.update(t, walker(x, 1.0, 1.0), always);
  REQUIRE(tr.tracks().size() == 1);
  CHECK(tr.tracks()[0].id == id);
  CHECK(tr.tracks()[0].in_view);
}

TEST_CASE("two people walking side by side 0.5 m apart are two tracks") {
  // Issue 14, point 10: each one's legs 0.25 m apart, the inner legs of the two as close.
  HumanTracker tr;
  double x = 1.0;
  int scans = 0, two = 0;
  for (int k = 0; k < 100; ++k) {
    x += 0.1;
    auto legs = walker(x, 1.0, 1.0);
    for (const auto& l : walker(x, 1.5, 1.0)) legs.push_back(l);
    tr.update(k * 0.1, legs, always);
    if (k >= 10) {  // after a second to confirm
      ++scans;
      two += confirmed(tr) == 2 ? 1 : 0;
    }
  }
  const double share = static_cast<double>(two) / scans;
  MESSAGE("side by side: two confirmed tracks in " << share * 100 << " % of scans");
  CHECK(share >= 0.8);
}
