// The embedded demo and its event lines (demo/demo.hpp).
#include <doctest/doctest.h>

#include <limits>
#include <sstream>

#include "actionpool/demo/demo.hpp"

using namespace actionpool;

TEST_CASE("format_event: time stamp, pool, kind, names, ids and every λ term of the winner") {
  engine::CandidateTerms T;
  T.action = 5;
  T.task = 2;
  T.p = 0.9;
  T.t_p = 6;
  T.v_p = 2;
  T.t_r = 3.2;
  T.v_r = 0.1;
  T.t_w = 1.5;
  T.v_w = 0.25;
  T.t_ave = 4.5;
  T.lambda = 1.234;
  T.score = 1.234;
  engine::CandidateTerms other = T;
  other.action = 6;
  std::vector<engine::CandidateTerms> all{other, T};
  engine::PoolEvent e;
  e.kind = engine::EventKind::Selected;
  e.time = 12.3;
  e.pool = "base";
  e.task = 2;
  e.action = 5;
  e.name = "GetCoffee";
  e.candidates = all;
  e.chosen = &all[1];
  CHECK(demo::format_event(e) ==
        "t=12.30 base selected \"GetCoffee\" (action 5, task 2) λ=1.234 [p=0.90 t_p=6.00 v_p=2.00 t_r=3.20 "
        "v_r=0.10 t_w=1.50 v_w=0.25 t_ave=4.50] of 2 candidate(s)");
  engine::PoolEvent err;
  err.kind = engine::EventKind::Error;
  err.time = 1;
  err.pool = "ptu";
  err.error = proto::Error{"pool 'arm' is down", proto::Severity::Fatal, "pool ptu"};
  CHECK(demo::format_event(err) == "t=1.00 ptu error — pool 'arm' is down [fatal, pool ptu]");
}

TEST_CASE("the demo runs the shipped Tasks to the end") {
  demo::DemoOptions o;
  o.repo_root = ACTIONPOOL_SOURCE_DIR;
  o.until = 90;
  std::ostringstream out, err;
  CHECK(demo::run_demo(o, out, err) == 0);
  CHECK(err.str().empty());
  const std::string s = out.str();
  // fetchDrink preempts the patrol, and the patrol goes on afterwards
  CHECK(s.find("interrupted \"PatrolLivingRoom\"") != std::string::npos);
  CHECK(s.find("task_completed \"fetchDrink\"") != std::string::npos);
  CHECK(s.find("task_restarted \"patrol\"") != std::string::npos);

  demo::DemoOptions bad = o;
  bad.repo_root = "/nonexistent";
  std::ostringstream out2, err2;
  CHECK(demo::run_demo(bad, out2, err2) == 1);
  CHECK(err2.str().find("patrol") != std::string::npos);
}

TEST_CASE("the demo refuses a non-finite simulated time (issue 7, point 9)") {
  for (double t : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    demo::DemoOptions o;
    o.repo_root = ACTIONPOOL_SOURCE_DIR;
    o.until = t;
    std::ostringstream out, err;
    CHECK(demo::run_demo(o, out, err) == 1);
    CHECK(err.str().find("until") != std::string::npos);
    CHECK(out.str().empty());
  }
}
