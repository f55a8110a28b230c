// A small Monte Carlo (the full one is a separate command): seeded, reproducible, tabulated.
#include "gnep_sim/monte_carlo.hpp"
#include "gnep_sim/scenario.hpp"
#include "gnep_sim/scenario_json.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace gnep_sim;

TEST_CASE("perturbed draws stay within the stated ranges and depend on the seed only") {
  const SimScenario base = paper_case(1, GridSize::kMonteCarlo);
  const ScenarioRanges& r = base.ranges;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const SimScenario a = perturbed(base, seed), b = perturbed(base, seed);
    REQUIRE(a.game.agents[1].initial.s == b.game.agents[1].initial.s);
    REQUIRE(std::fabs(a.game.agents[0].initial.s - base.game.agents[0].initial.s) <= r.ego_s);
    REQUIRE(std::fabs(a.game.agents[1].initial.s - base.game.agents[1].initial.s) <= r.opp_s);
    REQUIRE(std::fabs(a.human(1).reaction_time - base.human(1).reaction_time) <= r.reaction_time + 1e-12);
    REQUIRE(std::fabs(a.human(1).desired_speed - base.human(1).desired_speed) <= r.desired_speed + 1e-12);
  }
  CHECK(perturbed(base, 1).human(1).desired_speed != perturbed(base, 2).human(1).desired_speed);
}

TEST_CASE("Monte Carlo smoke: every planner, a few runs, reproducible on two threads") {
  for (int which : {1, 2}) {
    const SimScenario base = paper_case(which, GridSize::kMonteCarlo);
    for (PlannerKind k : kAllPlanners) {
      McOptions opt;
      opt.runs = 4;
      opt.seed = 100;
      opt.threads = 2;
      const McRuns a = run_monte_carlo(base, k, opt);
      opt.threads = 1;
      const McRuns b = run_monte_carlo(base, k, opt);
      REQUIRE(a.summaries.size() == 4);
      for (std::size_t i = 0; i < 4; ++i) {  // the thread count does not change any run
        REQUIRE(a.summaries[i].min_clearance_m == b.summaries[i].min_clearance_m);
        REQUIRE(a.summaries[i].order == b.summaries[i].order);
      }
      const McTable t = tabulate(a);
      CHECK(t.runs == 4);
      CHECK(t.planner == to_string(k));
      CHECK(t.collision_rate >= 0.0);
      CHECK(t.clearance_p5 <= t.clearance_median);
      const nlohmann::json j = to_json(t);
      CHECK(j.contains("min_clearance_m"));
      CHECK(j.contains("stops"));
    }
  }
}

TEST_CASE("scenario JSON round trip keeps every setting") {
  const SimScenario a = paper_case(2);
  nlohmann::json j = scenario_to_json(a);
  j.erase("grid_sizes");
  j["base"] = "paper-case2";
  const SimScenario b = scenario_from_json(j);
  CHECK(b.game.agents[1].initial.s == a.game.agents[1].initial.s);
  CHECK(b.human(1).reaction_time == a.human(1).reaction_time);
  CHECK(b.sim.duration == a.sim.duration);
  CHECK(b.ranges.opp_s == a.ranges.opp_s);
  CHECK_THROWS(scenario_from_json(nlohmann::json{{"bogus", 1}}));
}

// Every plan the library hands to Ego's controller keeps the ego's limits (issue 13): counted by
// the closed loop (check_drivable on each handed-over plan), and for both paper cases re-derived
// here from the samples Ego's controller received (t, pose, speed, acceleration): acceleration and
// its rate, and the road-wheel angle of the curvature d(yaw)/ds.
TEST_CASE("every plan handed to Ego is drivable: both paper cases and a Monte Carlo batch") {
  for (int which : {1, 2}) {
    CAPTURE(which);
    const SimScenario sc = paper_case(which);
    RunOptions ro;
    ro.keep_trace = true;
    const RunRecord rec = run_closed_loop(sc, PlannerKind::kGnep, 1, ro);
    CHECK(rec.summary.plans_checked > 50);
    CHECK(rec.summary.plans_undrivable == 0);
    const gnep::Vehicle& car = sc.game.agents[0].vehicle;
    const gnep::VehicleLimits& lim = car.limits;
    int samples = 0;
    for (const Plan& p : rec.plans) {
      for (int q = 0; q < p.size(); ++q) {
        REQUIRE(p.a[q] <= lim.a_max + 1e-6);
        REQUIRE(p.a[q] >= -lim.d_max - 1e-6);
        if (q == 0) continue;
        const double dt = p.t[q] - p.t[q - 1];
        REQUIRE(dt > 0.0);
        REQUIRE(std::fabs(p.a[q] - p.a[q - 1]) / dt <= lim.j_lon_max * 1.01);  // the planner's 1 % slack
        const double ds = std::hypot(p.x[q] - p.x[q - 1], p.y[q] - p.y[q - 1]);
        if (ds > 0.05) {  // curvature of the step; atan(L kappa) within the steering range (+ 1 %)
          const double kappa = gnep::wrap_angle(p.yaw[q] - p.yaw[q - 1]) / ds;
          REQUIRE(std::fabs(std::atan(car.wheelbase * kappa)) <= lim.steer_max * 1.01);
        }
        ++samples;
      }
    }
    CHECK(samples > 1000);
  }
  for (int which : {1, 2}) {
    McOptions opt;
    opt.runs = 6;
    opt.seed = 300;
    const McTable t = tabulate(run_monte_carlo(paper_case(which, GridSize::kMonteCarlo), PlannerKind::kGnep, opt));
    CAPTURE(which);
    CHECK(t.plans_checked > 200);
    CHECK(t.plans_undrivable == 0);
    CHECK(t.collisions == 0);
  }
}
