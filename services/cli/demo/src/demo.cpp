#include "actionpool/demo/demo.hpp"

#include <cmath>
#include <cstdio>

#include "actionpool/demo/kinematic_resource.hpp"
#include "actionpool/engine/action_pool.hpp"
#include "actionpool/engine/stats_store.hpp"
#include "actionpool/proto/xml.hpp"

namespace actionpool::demo {

using namespace engine;  // the demo drives the engine's pool through its public API

namespace {

std::string fmt(int precision, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

std::string terms(const CandidateTerms& T) {
  std::string s = "λ=" + fmt(3, T.lambda) + " [p=" + fmt(2, T.p) + " t_p=" + fmt(2, T.t_p) +
                  " v_p=" + fmt(2, T.v_p) + " t_r=" + fmt(2, T.t_r) + " v_r=" + fmt(2, T.v_r) +
                  " t_w=" + fmt(2, T.t_w) + " v_w=" + fmt(2, T.v_w) + " t_ave=" + fmt(2, T.t_ave) + "]";
  if (T.score != T.lambda) s += " score=" + fmt(3, T.score);
  if (T.running) s += " (running)";
  if (!T.reachable) s += " (unreachable)";
  return s;
}

// A runner for when no interpreter is wired in: every aPlan takes var_sleepTime seconds.
class FixedDurationRunner final : public PlanRunner {
 public:
  explicit FixedDurationRunner(hal::EventLoop& loop) : loop_(loop) {}
  std::unique_ptr<PlanRun> start(const proto::Plan& plan, const proto::ValueMap& params,
                                 std::function<void(PlanResult)> done) override {
    double d = 1.0;
    for (const auto& p : plan.parameters)
      if (p.name == "var_sleepTime")
        if (auto v = proto::Value::parse(proto::ValueType::Double, p.value)) d = v->as_double().value_or(d);
    if (auto it = params.find("var_sleepTime"); it != params.end()) d = it->second.as_double().value_or(d);
    return std::make_unique<Run>(loop_, d, std::move(done));
  }

 private:
  class Run final : public PlanRun {
   public:
    Run(hal::EventLoop& loop, double d, std::function<void(PlanResult)> done)
        : loop_(loop), remaining_(d), done_(std::move(done)) {
      arm();
    }
    ~Run() override { loop_.cancel(timer_); }
    void pause() override {
      loop_.cancel(timer_);
      remaining_ -= loop_.now() - since_;
    }
    void resume() override { arm(); }
    void abort() override { loop_.cancel(timer_); }

   private:
    void arm() {
      since_ = loop_.now();
      timer_ = loop_.call_after(remaining_, [this] { done_({}); });
    }
    hal::EventLoop& loop_;
    double remaining_, since_ = 0;
    std::function<void(PlanResult)> done_;
    hal::EventLoop::TimerId timer_ = 0;
  };
  hal::EventLoop& loop_;
};

class Printer final : public PoolObserver {
 public:
  Printer(std::ostream& out, bool all) : out_(out), all_(all) {}
  void on_event(const PoolEvent& e) override {
    out_ << format_event(e) << "\n";
    if (all_ && e.kind == EventKind::Selected && e.candidates.size() > 1) {
      for (const auto& T : e.candidates)
        if (&T != e.chosen) out_ << "          candidate action " << T.action << " (task " << T.task << ") " << terms(T) << "\n";
    }
  }

 private:
  std::ostream& out_;
  bool all_;
};

}  // namespace

std::string format_event(const PoolEvent& e) {
  std::string line = "t=" + fmt(2, e.time) + " " + e.pool + " " + std::string(to_string(e.kind));
  if (!e.name.empty()) line += " \"" + e.name + "\"";
  if (e.action) line += " (action " + std::to_string(e.action) + ", task " + std::to_string(e.task) + ")";
  else if (e.task) line += " (task " + std::to_string(e.task) + ")";
  if (e.kind == EventKind::Selected && e.chosen) {
    line += " " + terms(*e.chosen) + " of " + std::to_string(e.candidates.size()) + " candidate(s)";
  }
  if (!e.detail.empty()) line += ": " + e.detail;
  if (e.error) line += " — " + e.error->message + " [" + std::string(proto::to_string(e.error->severity)) + ", " + e.error->source + "]";
  return line;
}

int run_demo(const DemoOptions& o, std::ostream& out, std::ostream& err) {
  // Simulated times must be finite: run_until(inf) never returns, run_until(NaN) runs nothing.
  for (auto [name, t] : {std::pair<const char*, double>{"until", o.until}, {"fetch_drink_at", o.fetch_drink_at},
                         {"check_stove_at", o.check_stove_at}}) {
    if (!std::isfinite(t) || t < 0) {
      err << "demo: " << name << " must be a finite number of seconds >= 0, not " << t << "\n";
      return 1;
    }
  }
  hal::VirtualLoop loop;
  KinematicResource base(loop, KinematicConfig{"base", {0, 0, 0}, 1.0, 1.0, 0.1});
  std::unique_ptr<PlanRunner> runner = o.make_runner ? o.make_runner(loop) : nullptr;
  if (!runner) runner = std::make_unique<FixedDurationRunner>(loop);
  InMemoryStatsStore stats;
  PoolConfig cfg;
  cfg.name = "base";
  cfg.focus_bonus = 0.1;
  cfg.t_ave_initial = 5.0;
  cfg.library = proto::Library::shipped(o.repo_root);
  ActionPool pool(cfg, loop, base, *runner, stats);
  Printer printer(out, o.all_candidates);
  pool.add_observer(&printer);

  out << "ActionPool demo: one base pool (straight-line motion at 1 m/s, turning at 1 rad/s), "
         "greedy selection by thesis eq. 5.1\n";
  auto patrol = pool.add_task_file("patrol");
  if (!patrol.ok()) {
    err << "demo: cannot start patrol: " << patrol.error().message << "\n";
    return 1;
  }
  bool failed = false;
  loop.call_at(o.fetch_drink_at, [&] {
    out << "t=" << fmt(2, loop.now()) << " -- operator adds Task fetchDrink (priority 0.9)\n";
    auto r = pool.add_task_file("fetchDrink");
    if (!r.ok()) {
      err << "demo: cannot start fetchDrink: " << r.error().message << "\n";
      failed = true;
    }
  });
  loop.call_at(o.check_stove_at, [&] {
    out << "t=" << fmt(2, loop.now()) << " -- operator adds the single Action CheckStove (priority 0.25)\n";
    auto path = cfg.library->find(cfg.library->action_dirs, "CheckStove.xml");
    auto a = path ? proto::load_action(*path) : proto::Loaded<proto::Action>{};
    if (!a) {
      err << "demo: cannot load CheckStove.xml: " << a.diagnostics.str() << "\n";
      failed = true;
      return;
    }
    if (auto added = pool.add_action(std::move(*a.value), 0.25); !added.ok()) {
      err << "demo: cannot add CheckStove: " << added.error().message << "\n";
      failed = true;
    }
  });
  loop.run_until(o.until);
  if (failed) return 1;
  out << "t=" << fmt(2, loop.now()) << " -- end of demo. Tasks:\n";
  for (const auto& t : pool.tasks())
    out << "  task " << t.id << " \"" << t.name << "\" " << to_string(t.status) << " priority=" << fmt(2, t.priority)
        << (t.cycles ? " cycles=" + std::to_string(t.cycles) : std::string()) << "\n";
  out << "  learned t_ave of base: " << fmt(2, pool.t_ave()) << " s; driven " << fmt(1, base.distance_travelled())
      << " m\n";
  for (const char* k : {"PatrolHall.xml", "PatrolKitchen.xml", "PatrolLivingRoom.xml", "GetWater.xml", "GetCoffee.xml",
                        "BringDrink.xml", "CheckStove.xml"})
    if (auto s = pool.plan_stats(k))
      out << "  learned aPlan time of " << k << ": mean " << fmt(2, s->mean) << " s, var " << fmt(2, s->var)
          << " (" << s->count << " runs)\n";
  return 0;
}

}  // namespace actionpool::demo
