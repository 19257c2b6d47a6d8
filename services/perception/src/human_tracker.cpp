#include "actionpool/perception/human_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Dense>

#include "actionpool/perception/assignment.hpp"

namespace actionpool::perception {

namespace {

struct Measurement {
  Eigen::Vector2d z;
  Eigen::Matrix2d R;
  std::array<int, 2> legs;  // indices into legs_ (not ids); -1 = none
  bool pair = false;
};

// The pairs to give birth from: the set of disjoint pairs that explains the most legs, then the
// tightest one. Taking the tightest pair first fails two people side by side (issue 14, point
// 10): the inner legs of the two are as close as each one's own, and pairing them leaves the
// outer legs too far apart for a second human. Exhaustive for the few pairs a scan has; greedy
// beyond kMaxExact.
std::vector<std::pair<double, std::size_t>> disjoint_pairs(const std::vector<std::pair<double, std::size_t>>& sorted,
                                                           const std::vector<Measurement>& meas) {
  constexpr std::size_t kMaxExact = 14;
  auto legs_of = [&](std::size_t i) { return meas[sorted[i].second].legs; };
  std::vector<std::size_t> best, cur;
  double best_sum = 0, cur_sum = 0;
  std::vector<int> used;
  auto is_used = [&](int leg) { return std::find(used.begin(), used.end(), leg) != used.end(); };
  std::function<void(std::size_t)> search = [&](std::size_t i) {
    if (i == sorted.size()) {
      if (cur.size() > best.size() || (cur.size() == best.size() && cur_sum < best_sum)) {
        best = cur;
        best_sum = cur_sum;
      }
      return;
    }
    if (cur.size() + (sorted.size() - i) < best.size()) return;  // cannot beat the best any more
    const auto l = legs_of(i);
    if (!is_used(l[0]) && !is_used(l[1])) {
      used.push_back(l[0]);
      used.push_back(l[1]);
      cur.push_back(i);
      cur_sum += sorted[i].first;
      search(i + 1);
      cur_sum -= sorted[i].first;
      cur.pop_back();
      used.resize(used.size() - 2);
    }
    search(i + 1);
  };
  if (sorted.size() > kMaxExact) return sorted;  // the caller skips pairs whose legs are taken
  search(0);
  std::vector<std::pair<double, std::size_t>> out;
  for (std::size_t i : best) out.push_back(sorted[i]);
  return out;
}

// Two legs of like width at a standing spacing (issue 14, point 9).
bool standing_pair(const std::vector<LegTrack>& legs, const Measurement& me, const HumanTrackerParams& p) {
  if (!me.pair) return false;
  const auto& a = legs[static_cast<std::size_t>(me.legs[0])];
  const auto& b = legs[static_cast<std::size_t>(me.legs[1])];
  const double spacing = (a.position - b.position).norm();
  const double wide = std::max(a.diameter, b.diameter), thin = std::min(a.diameter, b.diameter);
  return spacing >= p.stand_min_spacing && spacing <= p.stand_max_spacing && thin > 0 &&
         wide <= p.stand_max_width_ratio * thin;
}

}  // namespace

HumanTracker::HumanTracker(HumanTrackerParams params) : p_(params) {}

void HumanTracker::reset() {
  legs_.clear();
  tracks_.clear();
  ended_.clear();
  have_t_ = false;
}

// Steps 2-3: predict the legs seen before, match this scan's candidates to them (Hungarian on
// the distance, gated by how far a swinging leg can move in dt), birth new leg tracks.
void HumanTracker::track_legs(double dt, const std::vector<LegCandidate>& cands) {
  const auto nl = static_cast<Eigen::Index>(legs_.size());
  const auto nc = static_cast<Eigen::Index>(cands.size());
  const double gate = p_.leg_gate + p_.max_leg_speed * dt;
  Eigen::MatrixXd cost(nl, nc);
  for (Eigen::Index i = 0; i < nl; ++i) {
    const auto& leg = legs_[static_cast<std::size_t>(i)];
    const Eigen::Vector2d predicted = leg.position + leg.velocity * dt;
    for (Eigen::Index j = 0; j < nc; ++j) cost(i, j) = (cands[static_cast<std::size_t>(j)].centre - predicted).norm();
  }
  const std::vector<int> match = solve_assignment(cost, gate);
  std::vector<char> used(cands.size(), 0);
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    auto& leg = legs_[i];
    leg.seen_now = false;
    const int j = match[i];
    if (j < 0) continue;
    const auto& c = cands[static_cast<std::size_t>(j)];
    if (dt > 0) leg.velocity = 0.5 * leg.velocity + 0.5 * (c.centre - leg.position) / dt;
    leg.position = c.centre;
    leg.moved = std::max(leg.moved, (leg.position - leg.birth_position).norm());
    leg.diameter = c.diameter;
    leg.last_seen = last_t_;
    leg.seen_now = true;
    used[static_cast<std::size_t>(j)] = 1;
  }
  std::erase_if(legs_, [&](const LegTrack& l) { return !l.seen_now && last_t_ - l.last_seen > p_.leg_coast; });
  for (std::size_t j = 0; j < cands.size(); ++j) {
    if (used[j]) continue;
    legs_.push_back(LegTrack{next_leg_id_++, cands[j].centre, Eigen::Vector2d::Zero(), last_t_, true, cands[j].diameter,
                             cands[j].centre, 0.0});
  }
}

// Bayes on "this track is a human" (step 7): p' = L_h p / (L_h p + L_c (1 - p)).
void HumanTracker::update_existence(HumanTrack& track, double l_human, double l_clutter) {
  const double num = l_human * track.existence;
  const double den = num + l_clutter * (1 - track.existence);
  if (den > 0) track.existence = std::clamp(num / den, 0.001, 0.999);
}

void HumanTracker::update(double t, const std::vector<LegCandidate>& all_cands, const VisibilityFn& visible,
                          const StaticFn& known_static) {
  ended_.clear();
  std::vector<LegCandidate> cands;
  cands.reserve(all_cands.size());
  for (const auto& c : all_cands)
    if (!known_static || !known_static(c.centre)) cands.push_back(c);
  const double dt = have_t_ ? std::max(0.0, t - last_t_) : 0.0;
  last_t_ = t;
  have_t_ = true;

  for (auto& tr : tracks_) {
    tr.filter.predict(dt, p_.accel_sigma);
    tr.updated_now = false;
  }
  track_legs(dt, cands);

  // Steps 5-6: measurements are the current legs, singly and in pairs not too far apart; the
  // human's centre is between its legs.
  std::vector<std::size_t> seen;
  for (std::size_t i = 0; i < legs_.size(); ++i)
    if (legs_[i].seen_now) seen.push_back(i);
  std::vector<Measurement> meas;
  const Eigen::Matrix2d R_pair = Eigen::Matrix2d::Identity() * (p_.pair_sigma * p_.pair_sigma);
  const Eigen::Matrix2d R_single = Eigen::Matrix2d::Identity() * (p_.single_sigma * p_.single_sigma);
  for (std::size_t a = 0; a < seen.size(); ++a) {
    const auto& la = legs_[seen[a]];
    meas.push_back({la.position, R_single, {static_cast<int>(seen[a]), -1}, false});
    for (std::size_t b = a + 1; b < seen.size(); ++b) {
      const auto& lb = legs_[seen[b]];
      if ((la.position - lb.position).norm() > p_.max_leg_spacing) continue;
      meas.push_back({(la.position + lb.position) / 2, R_pair, {static_cast<int>(seen[a]), static_cast<int>(seen[b])}, true});
    }
  }

  // Association: Mahalanobis gate, then global nearest neighbour in cost order; a leg explains
  // at most one human. Keeping the legs a track had before is cheaper (step 5).
  struct Candidate {
    double cost;
    std::size_t track, meas;
  };
  std::vector<Candidate> cand;
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    const auto& tr = tracks_[k];
    for (std::size_t m = 0; m < meas.size(); ++m) {
      const auto& me = meas[m];
      const double d2 = tr.filter.mahalanobis2(me.z, me.R);
      if (d2 > p_.gate_chi2) continue;
      // A track whose position has become uncertain (it coasted out of view) is taken up again
      // only by two legs: one stray leg-like return would capture it far from the human.
      if (!me.pair && tr.filter.covariance().topLeftCorner<2, 2>().trace() > p_.max_single_leg_var) continue;
      double cost = d2 + (me.pair ? 0.0 : p_.single_penalty);
      if (me.pair) {
        const int ia = legs_[static_cast<std::size_t>(me.legs[0])].id, ib = legs_[static_cast<std::size_t>(me.legs[1])].id;
        if ((ia == tr.legs[0] && ib == tr.legs[1]) || (ia == tr.legs[1] && ib == tr.legs[0])) cost -= 2.0;
      }
      cand.push_back({cost, k, m});
    }
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  std::vector<char> leg_used(legs_.size(), 0), track_done(tracks_.size(), 0);
  for (const auto& c : cand) {
    if (track_done[c.track]) continue;
    const auto& me = meas[c.meas];
    if (leg_used[static_cast<std::size_t>(me.legs[0])] || (me.legs[1] >= 0 && leg_used[static_cast<std::size_t>(me.legs[1])]))
      continue;
    track_done[c.track] = 1;
    leg_used[static_cast<std::size_t>(me.legs[0])] = 1;
    if (me.legs[1] >= 0) leg_used[static_cast<std::size_t>(me.legs[1])] = 1;
    auto& tr = tracks_[c.track];
    tr.filter.update(me.z, me.R);
    tr.updated_now = true;
    tr.last_seen = t;
    ++tr.hits;
    tr.legs = {legs_[static_cast<std::size_t>(me.legs[0])].id,
               me.legs[1] >= 0 ? legs_[static_cast<std::size_t>(me.legs[1])].id : -1};
    tr.moved = std::max(tr.moved, (tr.filter.position() - tr.birth_position).norm());
    for (int l : me.legs)
      if (l >= 0) tr.legs_moved = std::max(tr.legs_moved, legs_[static_cast<std::size_t>(l)].moved);
    if (tr.filter.limit_speed(p_.max_speed))
      update_existence(tr, p_.p_overspeed_human, p_.p_clutter_moving);
    else if (tr.moved >= p_.motion_threshold && tr.legs_moved >= p_.leg_motion_threshold)
      update_existence(tr, p_.p_detect, p_.p_clutter_moving);
    else if (p_.confirm_standing && standing_pair(legs_, me, p_))
      update_existence(tr, p_.p_detect, p_.p_clutter_standing);
    else
      update_existence(tr, p_.p_detect, p_.p_clutter_static);
  }
  for (auto& tr : tracks_) {
    tr.in_view = tr.updated_now || !visible || visible(tr.filter.position());
    // Unseen longer than max_coast out of view: assume the human stopped; the uncertainty keeps
    // growing with the prediction, the estimate no longer runs off.
    if (!tr.in_view && t - tr.last_seen > p_.max_coast) tr.filter.limit_speed(0.0);
    if (tr.updated_now || !tr.in_view) continue;
    ++tr.misses;
    update_existence(tr, 1 - p_.p_detect, p_.p_clutter_miss);
  }

  // Births from leg pairs nothing explains; none too close to a known human.
  std::vector<std::pair<double, std::size_t>> free_pairs;
  for (std::size_t m = 0; m < meas.size(); ++m) {
    const auto& me = meas[m];
    if (!me.pair || leg_used[static_cast<std::size_t>(me.legs[0])] || leg_used[static_cast<std::size_t>(me.legs[1])]) continue;
    const double spacing = (legs_[static_cast<std::size_t>(me.legs[0])].position - legs_[static_cast<std::size_t>(me.legs[1])].position).norm();
    free_pairs.emplace_back(spacing, m);
  }
  std::sort(free_pairs.begin(), free_pairs.end());
  free_pairs = disjoint_pairs(free_pairs, meas);
  for (const auto& [spacing, m] : free_pairs) {
    const auto& me = meas[m];
    if (leg_used[static_cast<std::size_t>(me.legs[0])] || leg_used[static_cast<std::size_t>(me.legs[1])]) continue;
    bool near = false;
    for (const auto& tr : tracks_) near = near || (tr.filter.position() - me.z).norm() < p_.min_human_distance;
    if (near) continue;
    leg_used[static_cast<std::size_t>(me.legs[0])] = leg_used[static_cast<std::size_t>(me.legs[1])] = 1;
    HumanTrack tr;
    tr.id = next_track_id_++;
    tr.filter = ConstantVelocityKalman(me.z, p_.pair_sigma * p_.pair_sigma, p_.birth_velocity_sigma * p_.birth_velocity_sigma);
    tr.existence = p_.p_birth;
    tr.born = tr.last_seen = t;
    tr.birth_position = me.z;
    tr.hits = 1;
    tr.updated_now = true;
    tr.legs = {legs_[static_cast<std::size_t>(me.legs[0])].id, legs_[static_cast<std::size_t>(me.legs[1])].id};
    tr.legs_moved = std::max(legs_[static_cast<std::size_t>(me.legs[0])].moved, legs_[static_cast<std::size_t>(me.legs[1])].moved);
    tracks_.push_back(tr);
  }

  // Two humans are never closer than min_human_distance: keep the better-supported track
  // (confirmed, then more probable, then older).
  auto better = [](const HumanTrack& a, const HumanTrack& b) {
    if (a.confirmed != b.confirmed) return a.confirmed;
    if (std::abs(a.existence - b.existence) > 1e-9) return a.existence > b.existence;
    return a.id < b.id;
  };
  std::vector<char> drop(tracks_.size(), 0);
  for (std::size_t a = 0; a < tracks_.size(); ++a)
    for (std::size_t b = a + 1; b < tracks_.size(); ++b) {
      if (drop[a] || drop[b]) continue;
      if ((tracks_[a].filter.position() - tracks_[b].filter.position()).norm() >= p_.min_human_distance) continue;
      drop[better(tracks_[a], tracks_[b]) ? b : a] = 1;
    }
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    auto& tr = tracks_[k];
    if (tr.existence >= p_.p_confirm) tr.confirmed = true;
    if (tr.existence < p_.p_delete || t - tr.last_seen > (tr.in_view ? p_.max_coast : p_.max_coast_unseen)) drop[k] = 1;
  }
  std::vector<HumanTrack> kept;
  kept.reserve(tracks_.size());
  for (std::size_t k = 0; k < tracks_.size(); ++k) (drop[k] ? ended_ : kept).push_back(std::move(tracks_[k]));
  tracks_ = std::move(kept);
}

}  // namespace actionpool::perception
