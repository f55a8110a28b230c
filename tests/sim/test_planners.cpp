// The rule-based baselines behave as their names say, and the gnep planner's two library solvers
// (PSO, exhaustive) agree.
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include <gnep/solver/solver.hpp>

using namespace gnep_sim;

TEST_CASE("baselines: constant-speed ignores Opp, always-yield waits for it, gap-acceptance goes when the gap is wide") {
  // Case 2 (Opp far upstream): always-yield still stops, gap-acceptance does not need to.
  const SimScenario sc = paper_case(2);
  const RunSummary cs = run_closed_loop(sc, PlannerKind::kConstantSpeed, 1, {}).summary;
  const RunSummary ay = run_closed_loop(sc, PlannerKind::kAlwaysYield, 1, {}).summary;
  CHECK_FALSE(cs.ego_stopped);
  CHECK(cs.order == "ego-first");
  CHECK(cs.status_counts.count("yield") == 0);
  CHECK(ay.status_counts.count("yield") == 1);
  CHECK(ay.order == "opp-first");
  // Gap acceptance with the human ignoring Ego and starting far away: the gap is wide, Ego goes.
  SimScenario far = sc;
  far.game.agents[1].initial.s = 0.0;
  far.human(1).attentive = false;
  const RunSummary ga = run_closed_loop(far, PlannerKind::kGapAcceptance, 1, {}).summary;
  CHECK_FALSE(ga.ego_stopped);
  CHECK(ga.order == "ego-first");
  // ...and with the human ignoring Ego and arriving at the same time, it waits.
  SimScenario close = sc;
  close.game.agents[1].initial.s = 70.0;
  close.human(1).attentive = false;
  const RunSummary gw = run_closed_loop(close, PlannerKind::kGapAcceptance, 1, {}).summary;
  CHECK(gw.order == "opp-first");
  CHECK_FALSE(gw.collision);
}

TEST_CASE("every planner's run stays on its route and reports every summary field") {
  const SimScenario sc = paper_case(1, GridSize::kMonteCarlo);
  for (PlannerKind k : kAllPlanners) {
    RunOptions opt;
    opt.keep_trace = true;
    const RunRecord rec = run_closed_loop(sc, k, 3, opt);
    INFO(to_string(k));
    REQUIRE(rec.rows.size() == rec.plans.size());
    REQUIRE(rec.summary.cycles == static_cast<int>(rec.rows.size()));
    for (const TraceRow& r : rec.rows) {
      REQUIRE(std::fabs(r.frenet[0].d) < 1.0);
      REQUIRE(std::fabs(r.frenet[1].d) < 1.0);
    }
    CHECK(std::isfinite(rec.summary.min_clearance_m));
    CHECK(rec.summary.solver_ms.max >= rec.summary.solver_ms.p50);
  }
}

TEST_CASE("exhaustive enumeration and the library's PSO agree that the chosen profile is an equilibrium") {
  const SimScenario sc = paper_case(1, GridSize::kMonteCarlo);
  const gnep::GameModel model = gnep::GameModel::create(sc.game).value();
  const gnep::GameData data = model.create_data();
  gnep::SolverOptions ex_opt;
  ex_opt.kind = gnep::SolverKind::kExhaustive;
  auto ex = gnep::Solver::create(model, ex_opt).value();
  const gnep::SolveResult r = ex.solve(model, data, gnep::SolveRequest{});
  REQUIRE(r.status == gnep::SolveStatus::kCertified);
  CHECK(gnep::exact_criterion(model, data, r.profile) <= 1e-9);
  auto solver = gnep::Solver::create(model, gnep::SolverOptions{}).value();
  const gnep::SolveResult s = solver.solve(model, data, gnep::SolveRequest{});
  REQUIRE(s.status == gnep::SolveStatus::kCertified);
  // Both are pure GNE of the grid; the PSO's is one of those the enumeration lists.
  CHECK(gnep::exact_criterion(model, data, s.profile) <= 1e-9);
  bool listed = false;
  for (int e = 0; e < ex.num_equilibria(); ++e) listed = listed || ex.equilibrium(e) == s.profile;
  CHECK(listed);
}

TEST_CASE("gnep lets a car that starts from its stop line go first, and never shares the zone with it") {
  // Opp starts from rest just before its line and drives off without looking (inattentive) while
  // Ego approaches: Ego must see it start and hold back.
  for (int c : {1, 2}) {
    SimScenario sc = paper_case(c, GridSize::kMonteCarlo);
    sc.game.agents[1].initial = {92.0, 0.0, 0.0, 0.0};
    sc.human(1).attentive = false;
    const RunSummary s = run_closed_loop(sc, PlannerKind::kGnep, 1, {}).summary;
    INFO("case " << c);
    CHECK_FALSE(s.collision);
    CHECK(s.order == "opp-first");
    CHECK(std::isfinite(s.ego_completion_s));
  }
}

TEST_CASE("gnep: Monte Carlo draws that collided or deadlocked in development trials do neither") {
  // Seeds of runs that collided (both cars waiting near their lines, then both going) or
  // deadlocked (both waiting for good) with earlier versions of the planner and the model (quintic
  // speed ramps, plan persistence, no stop in the grid, other safety rules): a regression test.
  // 100369 and 100505 collide without the "a slow Opp may start" hypothesis and the rest rule.
  const SimScenario base = paper_case(1, GridSize::kMonteCarlo);
  for (std::uint64_t seed : {2, 139, 219, 221, 228, 238, 332, 366, 542, 664, 923, 931, 100369, 100505}) {
    const RunSummary s = run_closed_loop(perturbed(base, seed), PlannerKind::kGnep, seed, {}).summary;
    INFO("seed " << seed << " order " << s.order << " clearance " << s.min_clearance_m);
    CHECK_FALSE(s.collision);
    CHECK(s.min_clearance_m > 0.3);
    CHECK(std::isfinite(s.ego_completion_s));
  }
}
