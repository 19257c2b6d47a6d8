// Selection by thesis eq. 5.1 (SPEC §1.2): one pass over the hot rows, one estimate_batch.
#include "pool_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "actionpool/proto/xml.hpp"

namespace actionpool::engine::detail {

using proto::ErrorCode;
using proto::make_error;
using proto::Result;
using proto::Status;

// ---- selection (thesis eq. 5.1, SPEC §1.2) ----------------------------------------------------

void PoolImpl::schedule_selection() {
  if (selection_scheduled_) return;
  selection_scheduled_ = true;
  std::weak_ptr<bool> alive = alive_;
  auto run = [this, alive] {
    if (auto a = alive.lock(); !a || !*a) return;
    selection_scheduled_ = false;
    select();
  };
  // The zero-time guard (issue 7, point 9; count_zero_time_end): let robot time move.
  if (zero_time_ends_ >= config_.zero_time_budget) {
    zero_time_ends_ = 0;
    selection_timer_ = loop_.call_after(config_.zero_time_yield, std::move(run));
    return;
  }
  selection_timer_ = loop_.post(std::move(run));
}

void PoolImpl::select_now() {
  if (selection_scheduled_) {
    loop_.cancel(selection_timer_);
    selection_scheduled_ = false;
  }
  select();
}

void PoolImpl::select() {
  if (paused_) return;  // resume() selects again
  // Unmonitored and monitored remote Actions go to their pools without waiting to be selected
  // (issue 12, point 5): a set's Actions on different resources run in parallel.
  dispatch_sends();
  // Stages that must finish first; the pool selects again when they do.
  if (exec_ && (exec_->stage == Stage::ElFinal || exec_->abort_requested || exec_->plan_deferred)) return;
  const double now = loop_.now();
  const Id running_id = exec_ ? exec_->action : 0;
  cand_.clear();
  cand_targets_.clear();
  est_slot_.clear();
  // One pass over the contiguous hot rows; PoolAction itself is not touched while selecting.
  ++selection_count_;
  for (std::size_t i = 0; i < hot_.size(); ++i) {
    const Hot& h = hot_[i];
    const bool running = h.id == running_id;
    if (!running && (h.status != ActionStatus::Waiting || h.direct)) continue;
    if (h.task->paused) continue;
    cand_.push_back(static_cast<std::uint32_t>(i));
    // The running Action needs no more context switch once reserved.
    if (h.no_estimate || (running && exec_->stage != Stage::Reserving)) {
      est_slot_.push_back(kNoSlot);
    } else {
      est_slot_.push_back(static_cast<std::uint32_t>(cand_targets_.size()));
      cand_targets_.push_back(h.target);
    }
  }
  if (cand_.empty()) return;
  estimates_.assign(cand_targets_.size(), hal::Estimate{});
  if (!cand_targets_.empty()) resource_.estimate_batch(resource_.state(), cand_targets_, estimates_);

  const double tave = t_ave();
  double running_t_p = 0, t_w = 0, v_w = 0;
  wind_down(now, running_t_p, t_w, v_w);
  bool unreachable = false;
  terms_.resize(cand_.size());
  const bool exploratory = config_.policy == SelectionPolicy::Exploratory;
  constexpr std::size_t kNoBest = std::numeric_limits<std::size_t>::max();
  std::size_t best = kNoBest;
  for (std::size_t k = 0; k < cand_.size(); ++k) {
    Hot& a = hot_[cand_[k]];
    CandidateTerms& T = terms_[k];
    T.action = a.id;
    T.task = a.task->id;
    T.running = a.id == running_id;
    T.p = effective_priority(a, now);
    T.t_p = a.stats->plan.mean;
    T.v_p = a.stats->plan.var;
    T.reachable = true;
    if (est_slot_[k] == kNoSlot) {
      T.t_r = T.v_r = 0;
    } else {
      const hal::Estimate& e = estimates_[est_slot_[k]];
      T.t_r = e.time;
      T.v_r = e.variance;
      T.reachable = e.reachable;
    }
    T.t_ave = tave;
    if (T.running) {
      T.t_p = running_t_p;  // what is left of its aPlan (wind_down)
      T.v_p = exec_->v_p;
      T.t_w = T.v_w = 0;
      T.t = T.t_p + T.t_r + std::sqrt(T.v_p + T.v_r);                          // thesis eq. 5.1
    } else {
      T.t_w = t_w;
      T.v_w = v_w;
      T.t = T.t_p + T.t_r + T.t_w + std::sqrt(T.v_p + T.v_r + T.v_w);          // thesis eq. 5.1
    }
    T.lambda = T.p + std::exp(-T.t / tave);                                   // thesis eq. 5.1
    T.score = exploratory ? T.lambda - config_.exploration_weight * std::log1p(static_cast<double>(a.stats->selected))
                          : T.lambda;
    a.terms_selection = selection_count_;
    a.terms_index = static_cast<std::uint32_t>(k);
    if (T.reachable == a.unreachable_noted && a.target->object_id) note_unreachable(a, T.reachable);
    if (!T.reachable) {
      unreachable = true;
      continue;
    }
    if (best == kNoBest) {
      best = k;
      continue;
    }
    const CandidateTerms& B = terms_[best];
    if (T.score > B.score) {
      best = k;
    } else if (T.score == B.score) {
      const Hot& b = hot_[cand_[best]];
      if (a.added_at < b.added_at || (a.added_at == b.added_at && a.id < b.id)) best = k;
    }
  }
  if (unreachable && !recheck_scheduled_) {  // look again later: the object may appear
    recheck_scheduled_ = true;
    std::weak_ptr<bool> alive = alive_;
    recheck_timer_ = loop_.call_after(config_.recheck_interval, [this, alive] {
      if (auto l = alive.lock(); !l || !*l) return;
      recheck_scheduled_ = false;
      schedule_selection();
    });
  }
  if (best == kNoBest) return;  // nothing reachable
  if (config_.policy == SelectionPolicy::Roulette) {
    double sum = 0;
    for (const auto& T : terms_)
      if (T.reachable) sum += std::max(0.0, T.score);
    if (sum > 0) {
      double r = std::uniform_real_distribution<double>(0.0, sum)(rng_);
      for (std::size_t k = 0; k < terms_.size(); ++k) {
        if (!terms_[k].reachable) continue;
        const double w = std::max(0.0, terms_[k].score);
        if (w <= 0) continue;
        best = k;
        if (r < w) break;
        r -= w;
      }
    }
  }
  const Id chosen = terms_[best].action;
  if (!observers_.empty()) {
    PoolEvent e;
    e.kind = EventKind::Selected;
    e.time = now;
    e.pool = config_.name;
    e.task = terms_[best].task;
    e.action = chosen;
    e.name = actions_[cand_[best]]->def->name;
    e.candidates = std::span<const CandidateTerms>(terms_.data(), terms_.size());
    e.chosen = &terms_[best];
    for (auto* o : observers_) o->on_event(e);
  }
  if (chosen == running_id) return;
  if (exec_ && !interrupt_running("preempted by Action " + std::to_string(chosen), false)) return;
  if (PoolAction* a = find(chosen); a && a->status == ActionStatus::Waiting && !paused_) start(*a);
}

// Wind-down (eq. 5.1's t_w, v_w; issue 12, point 6; ACTION_POOL.md). The running Action is scored
// by what is left of it: its current reservation estimate (0 once reserved) plus the remaining
// expected aPlan time (t_p less the aPlan's elapsed time, paused time not counted). Every other
// candidate pays the cost of stopping it: an interrupted Action restarts from its reservation, so
// all of its expected time (t_r at its start + t_p) is spent again. That cost does not shrink as
// the running Action progresses while its own t does, so its value never falls relative to a
// waiting Action: a newcomer that lost at arrival does not win later unless something changed.
// With no expected time at all (no prior, nothing learned) the static per-pool value is used.
void PoolImpl::wind_down(double now, double& running_t_p_left, double& t_w, double& v_w) const {
  running_t_p_left = t_w = v_w = 0;
  if (!exec_) return;
  running_t_p_left = exec_->t_p;
  if (exec_->stage == Stage::Plan || exec_->stage == Stage::ElFinal) {
    double paused = exec_->stage_paused_total;
    if (exec_->paused_at >= 0) paused += now - exec_->paused_at;
    const double elapsed = exec_->stage == Stage::ElFinal ? exec_->t_p : now - exec_->stage_started_at - paused;
    running_t_p_left = std::max(0.0, exec_->t_p - elapsed);
  }
  const double expected = exec_->expected_tr + exec_->t_p;
  if (expected > 0) {
    t_w = expected;
    v_w = exec_->v_p + exec_->expected_vr;
  } else {
    t_w = config_.static_wind_down;
    v_w = config_.static_wind_down_var;
  }
}

// Issue 12, point 9: an Action whose target object the resource cannot find says so in errors()
// (recoverable, naming the object), once; the record goes when the object is found again.
void PoolImpl::note_unreachable(const Hot& h, bool reachable) {
  Hot& row = hot_[index_.at(h.id)];
  if (reachable) {
    clear_unreachable(h.id);
    return;
  }
  row.unreachable_noted = true;
  const PoolAction* a = find(h.id);
  record_error(h.task->id, h.id,
               proto::Error{"Action '" + a->def->name + "' waits for world-model object " + std::to_string(*h.target->object_id) +
                                ": the resource cannot find or reach it",
                            proto::Severity::Recoverable, "pool " + config_.name, ErrorCode::NotFound});
}

void PoolImpl::clear_unreachable(Id action) {
  auto it = index_.find(action);
  if (it != index_.end()) {
    if (!hot_[it->second].unreachable_noted) return;
    hot_[it->second].unreachable_noted = false;
  }
  std::erase_if(errors_, [&](const ErrorRecord& r) {
    return r.action == action && r.error.severity == proto::Severity::Recoverable &&
           r.error.message.find("waits for world-model object") != std::string::npos;
  });
}

}  // namespace actionpool::engine::detail
