#include "actionpool/rtl/base_resource.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace actionpool::rtl {

struct BaseResource::Run {
  hal::Target target;
  hal::ReserveDone done;
  Vec2 goal;
  bool has_theta = false;
  double theta = 0;
  double sx = 0.15, sy = 0.15, stheta = 0.1;
  bool object = false;
  bool approach = false;        // an object target reached at its approach pose
  Vec2 object_at;               // where the object was when last planned for
  Path path;
  std::size_t waypoint = 1;
  double started = 0, last_replan = 0, deadline = 0;
  double model_time = 0;        // the uncorrected estimate at reserve() (for the learned correction)
  bool was_paused = false;      // paused or re-targeted: not a clean observation
  double last_progress = 0;     // when the remaining way last shrank
  double best_remaining = 1e18;
  bool paused = false, over = false;
  hal::EventLoop::TimerId timer = 0;
  Avoidance avoidance;
  Run(const AvoidanceParams& p, const DriveLimits& l) : avoidance(p, l) {}
};

class BaseReservation final : public hal::Reservation {
 public:
  BaseReservation(BaseResource& owner, std::weak_ptr<BaseResource::Run> run) : owner_(owner), run_(std::move(run)) {}
  ~BaseReservation() override = default;
  void cancel() override {
    if (auto r = run_.lock()) {
      r->done = nullptr;  // after cancel() the completion callback is never called
      owner_.finish(r, proto::Status{});
    }
  }
  void pause() override {
    if (auto r = run_.lock()) {
      r->paused = true;
      owner_.driver_.set_velocity({});
    }
  }
  void resume() override {
    if (auto r = run_.lock()) r->paused = false;
  }

 private:
  BaseResource& owner_;
  std::weak_ptr<BaseResource::Run> run_;
};

class BaseResource::GoalCache {
 public:
  // The visible nodes of the goal that was at position i of the previous batch, if it is the same
  // goal: selections pass the same Actions in the same order, so this is a sequential scan.
  std::pair<const NodeLink*, std::size_t> get(std::size_t i, Vec2 g, const Planner& planner) {
    Pos& p = position(i, g, planner);
    return {links_.data() + p.off, p.count};
  }
  // The wall that last blocked the direct line to the goal at position i (a hint, see LineMap).
  std::uint32_t* wall_hint(std::size_t i, Vec2 g, const Planner& planner) { return &position(i, g, planner).wall; }

  // The goal's visible nodes, computed with `planner` on a miss.
  std::pair<const NodeLink*, std::size_t> get(Vec2 g, const Planner& planner) {
    if (slots_.empty() || 2 * (used_ + 1) > slots_.size()) grow();
    std::uint64_t kx, ky;
    std::memcpy(&kx, &g.x, 8);
    std::memcpy(&ky, &g.y, 8);
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = hash(kx, ky) & mask;
    while (slots_[i].used) {
      if (slots_[i].kx == kx && slots_[i].ky == ky) return {links_.data() + slots_[i].off, slots_[i].count};
      i = (i + 1) & mask;
    }
    const GoalNodes nodes = planner.visible_nodes(g);
    slots_[i] = {kx, ky, static_cast<std::uint32_t>(links_.size()), static_cast<std::uint32_t>(nodes.size()), true};
    links_.insert(links_.end(), nodes.begin(), nodes.end());
    ++used_;
    return {links_.data() + slots_[i].off, slots_[i].count};
  }

 private:
  struct Slot {
    std::uint64_t kx = 0, ky = 0;
    std::uint32_t off = 0, count = 0;
    bool used = false;
  };
  struct Pos {
    std::uint64_t kx = 0, ky = 0;
    std::uint32_t off = 0, count = 0;
    std::uint32_t wall = LineMap::kNoWall;
  };
  Pos& position(std::size_t i, Vec2 g, const Planner& planner) {
    std::uint64_t kx, ky;
    std::memcpy(&kx, &g.x, 8);
    std::memcpy(&ky, &g.y, 8);
    if (i < pos_.size() && pos_[i].kx == kx && pos_[i].ky == ky) return pos_[i];
    const std::size_t gen = generation_;
    auto r = get(g, planner);
    if (gen != generation_) pos_.clear();  // the table started over: positions point nowhere
    if (pos_.size() <= i) pos_.resize(i + 1);
    pos_[i] = {kx, ky, static_cast<std::uint32_t>(r.first - links_.data()), static_cast<std::uint32_t>(r.second),
               LineMap::kNoWall};
    return pos_[i];
  }
  std::vector<Pos> pos_;
  std::size_t generation_ = 0;
  static constexpr std::size_t kMaxEntries = 1u << 20;  // then start over: it refills on demand
  std::vector<Slot> slots_;
  std::vector<NodeLink> links_;
  std::size_t used_ = 0;

  static std::size_t hash(std::uint64_t a, std::uint64_t b) {
    std::uint64_t h = a * 0x9E3779B97F4A7C15ULL ^ (b + 0x632BE59BD9B4E019ULL + (a << 6) + (a >> 2));
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  void grow() {
    if (used_ >= kMaxEntries) {
      slots_.assign(slots_.size(), Slot{});
      links_.clear();
      used_ = 0;
      ++generation_;
      return;
    }
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 1024 : old.size() * 2, Slot{});
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& o : old) {
      if (!o.used) continue;
      std::size_t i = hash(o.kx, o.ky) & mask;
      while (slots_[i].used) i = (i + 1) & mask;
      slots_[i] = o;
    }
  }
};

BaseResource::BaseResource(hal::EventLoop& loop, MotionDriver& driver, std::shared_ptr<const Planner> planner,
                           BaseParams params, const hal::ObjectLocator* locator)
    : loop_(loop),
      driver_(driver),
      planner_(std::move(planner)),
      params_(params),
      locator_(locator),
      goal_cache_(std::make_unique<GoalCache>()) {}

BaseResource::~BaseResource() {
  if (run_) {
    loop_.cancel(run_->timer);
    run_->over = true;
  }
}

hal::ResourceState BaseResource::state() const {
  const hal::PoseEstimate e = driver_.pose();
  return {{e.pose.x, e.pose.y, e.pose.theta}, {e.covariance[0], e.covariance[4], e.covariance[8]}, e.stamp};
}

std::optional<Vec2> BaseResource::resolve(const hal::Target& t, double* theta, bool* has_theta, bool* approach) const {
  *has_theta = false;
  if (approach) *approach = false;
  if (t.object_id && !t.is_self()) {
    if (!locator_) return std::nullopt;
    auto p = locator_->locate(*t.object_id);
    if (!p) return std::nullopt;
    const Vec2 c{p->x, p->y};
    // A place, a person: go there (within object_reach). The centre of a piece of furniture can be
    // far enough from its outline to look free, but no node is seen from inside it.
    if (planner_->point_free(c) && !planner_->visible_nodes(c).empty()) return c;
    // Inside furniture (a drink on the counter, the stove): an approach pose in front of the object,
    // facing it: along its facing direction (yaw) first, then turning away from it in 30° steps.
    // The pose must lie beyond the outline the centre is inside of (the furniture's footprint),
    // and not beyond a second one (a wall behind it).
    for (int pass = 0; pass < 2; ++pass)
      for (int k = 0; k <= 12; ++k) {
        const double a = p->yaw + (k % 2 ? 1 : -1) * ((k + 1) / 2) * (M_PI / 6);
        const Vec2 d{std::cos(a), std::sin(a)};
        Vec2 exit = c;
        bool crossed = pass == 1;
        for (double s = 0.05; s <= 2.0 + 1e-9; s += 0.05) {
          const Vec2 q = c + d * s;
          if (!crossed) {
            if (planner_->map().free_line(c, q, 1e-6)) continue;
            crossed = true;
            exit = q;
            continue;
          }
          if (!planner_->map().free_line(exit, q, 1e-6)) break;  // a second outline: behind a wall
          if (!planner_->point_free(q)) continue;
          *theta = wrap_angle(a + M_PI);
          *has_theta = true;
          if (approach) *approach = true;
          return q;
        }
      }
    return std::nullopt;
  }
  if (t.location.size() < 2) return std::nullopt;
  if (t.location.size() >= 3) {
    *theta = t.location[2];
    *has_theta = t.sigma.size() < 3 || t.sigma[2] < M_PI;  // a sigma of pi or more: any heading
  }
  return Vec2{t.location[0], t.location[1]};
}

hal::Estimate BaseResource::to_estimate(const PathCost& c, bool /*holo*/, double theta0, bool has_theta, double theta) const {
  // Both platforms face their motion (the omni one too, since issue 11): the first turn is made on
  // the spot down to turn_while_moving, interior turns while moving, the goal heading on the spot.
  hal::Estimate e;
  const double free = params_.turn_while_moving;
  double on_spot = 0, turn = 0;
  if (!c.degenerate) {
    const double first = std::abs(wrap_angle(c.first_heading - theta0));
    on_spot += std::max(0.0, first - free);
    turn += first + c.interior_turn;
  }
  if (has_theta) {
    const double last = std::abs(wrap_angle(theta - (c.degenerate ? theta0 : c.last_heading)));
    on_spot += last;
    turn += last;
  }
  const double moving = c.degenerate ? 0.0 : params_.start_stop_time;
  e.time = c.length / params_.nominal_speed + moving + on_spot / params_.turn_rate +
           params_.interior_turn_cost * c.interior_turn;
  const double sdl = params_.sd_per_metre * c.length;
  e.variance = params_.var_per_metre * c.length + sdl * sdl + params_.var_per_rad * turn;
  return e;
}

void BaseResource::correct(hal::Estimate& e, Vec2 start, Vec2 goal, const EstimateCorrection& c,
                           const std::vector<Vec2>& people) const {
  const double k = std::exp(c.log_mean);
  e.time *= k;
  e.variance = e.variance * k * k + e.time * e.time * c.log_var;
  const double near2 = params_.person_near * params_.person_near;
  for (const Vec2& p : people)
    if (point_segment_distance_sq(p, start, goal) < near2) e.variance += params_.var_per_person;
}

EstimateCorrection BaseResource::estimate_correction() const {
  std::lock_guard lock(stats_mu_);
  return correction_;
}

void BaseResource::set_estimate_correction(const EstimateCorrection& c) {
  std::lock_guard lock(stats_mu_);
  correction_ = c;
}

void BaseResource::observe(double model_time, double actual_time) {
  if (!(model_time > 0.5) || !(actual_time > 0)) return;
  const double x = std::log(actual_time / model_time);
  std::lock_guard lock(stats_mu_);
  auto& c = correction_;
  // The first observations count more (a new robot or floor converges quickly), then lambda.
  const double lam = std::max(params_.correction_lambda, 1.0 / static_cast<double>(c.count + 2));
  const double d = x - c.log_mean;
  c.log_mean += lam * d;
  c.log_var = (1 - lam) * (c.log_var + lam * d * d);
  c.log_var = std::max(c.log_var, 0.0025);  // never below a 5 % spread
  ++c.count;
}

void BaseResource::estimate_batch(const hal::ResourceState& from, std::span<const hal::Target* const> targets,
                                  std::span<hal::Estimate> out) const {
  const Vec2 start{from.pose.size() > 0 ? from.pose[0] : 0.0, from.pose.size() > 1 ? from.pose[1] : 0.0};
  const double theta0 = from.pose.size() > 2 ? from.pose[2] : 0.0;
  std::optional<Planner::Search> search;  // one Dijkstra per selection, only if some line is blocked
  const bool holo = driver_.limits().holonomic;
  EstimateCorrection corr;
  std::vector<Vec2> people;
  {
    std::lock_guard lock(stats_mu_);
    corr = correction_;
    if (loop_.now() - people_stamp_ < 10.0) people = people_;
  }
  // A start inside the planner's inflation (where the robot still fits) is escaped first, exactly
  // as the drive's path does (Planner::path).
  Vec2 origin = start;
  if (planner_->options().body_radius > 0 && !planner_->point_free(start))
    if (auto e = planner_->escape(start)) origin = *e;
  const double escape_len = distance(start, origin);
  std::lock_guard lock(cache_mu_);
  const std::size_t n = std::min(targets.size(), out.size());
  for (std::size_t i = 0; i < n; ++i) {
    const hal::Target& t = *targets[i];
    if (t.is_self()) {
      out[i] = {};
      continue;
    }
    double theta = 0;
    bool has_theta = false;
    const auto goal = resolve(t, &theta, &has_theta, nullptr);
    if (!goal) {
      out[i] = {0, 0, false};
      continue;
    }
    std::optional<PathCost> c;
    if (distance(start, *goal) < 1e-9 || planner_->free_line(origin, *goal, goal_cache_->wall_hint(i, *goal, *planner_))) {
      PathCost d;
      d.direct = true;
      d.length = escape_len + distance(origin, *goal);
      d.degenerate = distance(start, *goal) < 1e-9;
      d.first_heading = d.last_heading = std::atan2(goal->y - origin.y, goal->x - origin.x);
      c = d;
    } else {
      if (!search) search = planner_->search_from(start);
      auto [links, count] = goal_cache_->get(i, *goal, *planner_);
      c = planner_->cost(*search, *goal, std::span<const NodeLink>(links, count), /*check_direct=*/false);
    }
    if (!c) {
      out[i] = {0, 0, false};
      continue;
    }
    out[i] = to_estimate(*c, holo, theta0, has_theta, theta);
    correct(out[i], start, *goal, corr, people);
  }
}

hal::Estimate BaseResource::estimate(const hal::ResourceState& from, const hal::Target& target) const {
  const hal::Target* one[1] = {&target};
  hal::Estimate e;
  estimate_batch(from, one, std::span<hal::Estimate>(&e, 1));
  return e;
}

std::unique_ptr<hal::Reservation> BaseResource::reserve(const hal::Target& target, hal::ReserveDone done) {
  if (run_ && !run_->over) finish(run_, proto::Error{"base: superseded by a new reservation", proto::Severity::Fatal, "base"});
  auto run = std::make_shared<Run>(params_.avoidance, driver_.limits());
  run->avoidance.set_map(&planner_->map());  // scan points off the map are people
  run->target = target;
  run->done = std::move(done);
  run->object = target.object_id.has_value() && !target.is_self();
  run->started = run->last_replan = loop_.now();
  run_ = run;
  auto fail_soon = [this, run](std::string msg) {
    run->timer = loop_.post([this, run, msg] { finish(run, proto::Error{msg, proto::Severity::Fatal, "base"}); });
  };
  if (target.is_self()) {
    run->timer = loop_.post([this, run] { finish(run, proto::Status{}); });
    return std::make_unique<BaseReservation>(*this, run);
  }
  const auto goal = resolve(target, &run->theta, &run->has_theta, &run->approach);
  if (!goal) {
    std::ostringstream m;
    if (run->object) m << "base: object " << *target.object_id << " is not in the world model";
    else m << "base: target needs location=\"x, y[, theta]\", got " << target.location.size() << " values";
    fail_soon(m.str());
    return std::make_unique<BaseReservation>(*this, run);
  }
  run->goal = *goal;
  // An object that is a free point (a place, a person) is reached within object_reach of it; one
  // inside furniture at its approach pose within the target's sigma (issue 11).
  const double def = run->object && !run->approach ? params_.object_reach : params_.default_sigma_xy;
  run->sx = target.sigma.size() > 0 ? target.sigma[0] : def;
  run->sy = target.sigma.size() > 1 ? target.sigma[1] : run->sx;
  run->stheta = target.sigma.size() > 2 ? target.sigma[2] : (run->approach ? 0.3 : 0.1);
  if (run->object && locator_)
    if (auto o = locator_->locate(*target.object_id)) run->object_at = {o->x, o->y};
  const hal::PoseEstimate pe = driver_.pose();
  auto path = planner_->plan({pe.pose.x, pe.pose.y}, run->goal);
  if (!path) {
    std::ostringstream m;
    m << "base: no path from (" << pe.pose.x << ", " << pe.pose.y << ") to (" << run->goal.x << ", " << run->goal.y
      << ") on the roadmap";
    fail_soon(m.str());
    return std::make_unique<BaseReservation>(*this, run);
  }
  run->path = std::move(*path);
  const hal::Estimate e = estimate(state(), target);
  const double k = std::exp(estimate_correction().log_mean);
  run->model_time = e.reachable && k > 0 ? e.time / k : 0.0;
  run->last_progress = run->started;
  run->deadline = run->started + std::max(params_.timeout_min, params_.timeout_factor * e.time);
  run->timer = loop_.post([this, run] { tick(run); });
  return std::make_unique<BaseReservation>(*this, run);
}

void BaseResource::finish(const std::shared_ptr<Run>& run, proto::Status status) {
  if (run->over) return;
  run->over = true;
  if (status.ok() && run->done && !run->was_paused && !run->object && run->model_time > 0)
    observe(run->model_time, loop_.now() - run->started);
  loop_.cancel(run->timer);
  driver_.set_velocity({});
  auto done = std::move(run->done);
  run->done = nullptr;
  if (done) done(std::move(status));
}

void BaseResource::tick(const std::shared_ptr<Run>& run) {
  if (run->over) return;
  const double now = loop_.now();
  run->timer = loop_.call_at(now + params_.control_period, [this, run] { tick(run); });
  if (run->paused) {
    run->was_paused = true;
    driver_.set_velocity({});
    return;
  }
  const hal::PoseEstimate pe = driver_.pose();
  const Vec2 p{pe.pose.x, pe.pose.y};
  const double th = pe.pose.theta;
  const DriveLimits lim = driver_.limits();

  if (run->object) {  // follow a moving object: re-plan when it moved noticeably
    auto o = locator_ ? locator_->locate(*run->target.object_id) : std::nullopt;
    if (!o) return finish(run, proto::Error{"base: object " + std::to_string(*run->target.object_id) +
                                                " disappeared from the world model", proto::Severity::Fatal, "base"});
    const Vec2 at{o->x, o->y};
    if (distance(at, run->object_at) > 0.3) {
      run->object_at = at;
      if (auto g = resolve(run->target, &run->theta, &run->has_theta, &run->approach)) {
        run->goal = *g;
        if (auto np = planner_->plan(p, *g)) run->path = std::move(*np), run->waypoint = 1;
      }
    }
  }
  if (now > run->deadline) {
    // Say why: a person in the way, no progress (stuck), or too slow.
    std::ostringstream m;
    m << "base: did not reach (" << run->goal.x << ", " << run->goal.y << ") within " << (run->deadline - run->started)
      << " s: ";
    const auto& av = run->avoidance;
    if (av.blocked_by_person() || av.mode() == AvoidMode::YieldAside || av.mode() == AvoidMode::YieldWait)
      m << "blocked by a person (yielded " << av.yields() << " times)";
    else if (now - run->last_progress > 10.0)
      m << "stuck for " << (now - run->last_progress) << " s (avoidance " << to_string(av.mode()) << ", zone "
        << to_string(av.zone()) << ", " << av.panics() << " panics)";
    else
      m << "still under way, slower than the estimate";
    return finish(run, proto::Error{m.str(), proto::Severity::Fatal, "base"});
  }

  // Reached? Object targets: within reach of the object; poses: within sigma per axis.
  const Vec2 d = run->goal - p;
  const bool at_xy = run->object && !run->approach ? d.norm() <= run->sx
                                                  : (std::abs(d.x) <= run->sx && std::abs(d.y) <= run->sy);
  if (at_xy) {
    const double err = run->has_theta ? wrap_angle(run->theta - th) : 0.0;
    if (std::abs(err) <= run->stheta) return finish(run, proto::Status{});
    const double w = std::clamp(params_.heading_gain * err, -lim.max_omega, lim.max_omega);
    driver_.set_velocity({0, 0, std::abs(w) < 0.15 ? std::copysign(0.15, err) : w});
    return;
  }

  // Waypoints: advance when close, or when the next one is already in sight.
  auto& pts = run->path.points;
  if (run->waypoint >= pts.size()) run->waypoint = pts.size() - 1;
  while (run->waypoint + 1 < pts.size() &&
         (distance(p, pts[run->waypoint]) < params_.waypoint_tolerance || planner_->free_line(p, pts[run->waypoint + 1])))
    ++run->waypoint;
  if (now - run->last_replan >= params_.replan_period) {  // pushed off the path by avoidance?
    run->last_replan = now;
    if (!planner_->free_line(p, pts[run->waypoint])) {
      if (auto np = planner_->plan(p, run->goal)) run->path = std::move(*np), run->waypoint = 1;
    }
  }
  const Vec2 wp = pts[std::min(run->waypoint, pts.size() - 1)];
  double remaining = distance(p, wp);
  for (std::size_t k = run->waypoint; k + 1 < pts.size(); ++k) remaining += distance(pts[k], pts[k + 1]);
  if (remaining < run->best_remaining - 0.05) run->best_remaining = remaining, run->last_progress = now;
  const double bearing = wrap_angle(std::atan2(wp.y - p.y, wp.x - p.x) - th);
  // Slow down so the robot can stop at the goal (v^2 = 2 a d).
  const double v_goal = std::sqrt(2 * params_.decel * std::max(0.0, remaining - 0.5 * run->sx));
  Twist wish;
  if (lim.holonomic) {
    // Face the motion (issue 11: the laser sees 240° ahead, so moving sideways or backwards is
    // moving blind): turn towards the waypoint while translating, slowing the translation the
    // farther it points from straight ahead; the goal's heading is taken on the spot at the end.
    const double v = std::min({lim.max_speed, v_goal + 0.05});
    const double k = std::clamp((params_.omni_blind_bearing - std::abs(bearing)) /
                                    (params_.omni_blind_bearing - params_.omni_full_bearing), 0.0, 1.0);
    wish.vx = v * k * std::cos(bearing);
    wish.vy = std::clamp(v * k * std::sin(bearing), -lim.max_lateral, lim.max_lateral);
    wish.omega = std::clamp(params_.heading_gain * 1.5 * bearing, -lim.max_omega, lim.max_omega);
  } else if (std::abs(bearing) > params_.turn_in_place) {
    wish.omega = std::clamp(params_.heading_gain * 1.5 * bearing, -lim.max_omega, lim.max_omega);
  } else {
    wish.vx = std::min(lim.max_speed, v_goal + 0.05) * std::cos(bearing);
    wish.omega = std::clamp(params_.heading_gain * 1.5 * bearing, -lim.max_omega, lim.max_omega);
  }
  const Twist cmd = run->avoidance.update(driver_.scan(), wish, now, remaining);
  driver_.set_velocity(cmd);
  {  // the people seen, for the variance of later estimates
    std::lock_guard lock(stats_mu_);
    people_.clear();
    for (const auto& t : run->avoidance.people())
      if (now - t.seen < 2.0) people_.push_back({t.x, t.y});
    people_stamp_ = now;
  }
}

BaseResource::Drive BaseResource::drive() const {
  Drive d;
  if (!run_ || run_->over) return d;
  d.active = true;
  d.paused = run_->paused;
  d.path = run_->path;
  d.waypoint = run_->waypoint;
  d.mode = run_->avoidance.mode();
  d.zone = run_->avoidance.zone();
  d.stress = run_->avoidance.stress();
  d.panics = run_->avoidance.panics();
  return d;
}

const Avoidance* BaseResource::avoidance() const { return run_ ? &run_->avoidance : nullptr; }

}  // namespace actionpool::rtl
