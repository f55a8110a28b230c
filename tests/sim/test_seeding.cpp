// How a drive seeds the planner (gnep::drive_seed, issue 15: what runs on the car is what was
// validated): gnep-lcmd seeds every drive with gnep::kCarSeed and gnep-sim's Monte Carlo, by
// default, plans every draw exactly so; RunOptions::seeding kPerRun (gnep-sim --planner-seeding run)
// keeps the old per-run seed. And the draws that collided only when seeded as the car, replayed so.
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/monte_carlo.hpp"
#include "gnep_sim/scenario.hpp"

#include <gnep/planner/planner.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <string>

using namespace gnep_sim;

namespace {

bool ego_collided(const RunSummary& s) {
  for (const std::string& pair : s.collision_pairs)
    if (pair.rfind("0-", 0) == 0) return true;
  return false;
}

// The draw run with a gnep planner of the caller's, its workspace seeded `planner_seed`.
RunSummary with_planner_seed(const SimScenario& draw, std::uint64_t run_seed, std::uint64_t planner_seed) {
  GnepPlanner own(draw, GameSolverKind::kPso, planner_seed);
  RunOptions o;
  o.planner = &own;
  return run_closed_loop(draw, PlannerKind::kGnep, run_seed, o).summary;
}

void require_same(const RunSummary& a, const RunSummary& b) {
  REQUIRE(a.cycles == b.cycles);
  REQUIRE(a.min_clearance_m == b.min_clearance_m);
  REQUIRE(a.completion_s == b.completion_s);
  REQUIRE(a.collision_pairs == b.collision_pairs);
  REQUIRE(a.order_flips == b.order_flips);
  REQUIRE(a.status_counts == b.status_counts);
}

}  // namespace

TEST_CASE("drive seeding: the car's seed for every drive, the run's only on request, names both ways") {
  for (std::uint64_t run : {0ULL, 1ULL, 153ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    CHECK(gnep::drive_seed(gnep::DriveSeeding::kCar, run) == gnep::kCarSeed);
    CHECK(gnep::drive_seed(gnep::DriveSeeding::kPerRun, run) == run);
  }
  CHECK(gnep::drive_seed(gnep::DriveSeeding::kCar) == gnep::kCarSeed);
  for (gnep::DriveSeeding s : {gnep::DriveSeeding::kCar, gnep::DriveSeeding::kPerRun}) {
    gnep::DriveSeeding back = s == gnep::DriveSeeding::kCar ? gnep::DriveSeeding::kPerRun : gnep::DriveSeeding::kCar;
    REQUIRE(gnep::parse_drive_seeding(gnep::to_string(s), &back));
    CHECK(back == s);
  }
  gnep::DriveSeeding untouched = gnep::DriveSeeding::kPerRun;
  for (const char* bad : {"", "Car", "per-run", "1", "car "}) {
    CHECK_FALSE(gnep::parse_drive_seeding(bad, &untouched));
    CHECK(untouched == gnep::DriveSeeding::kPerRun);
  }
  CHECK_FALSE(gnep::parse_drive_seeding(nullptr, &untouched));
  CHECK(RunOptions{}.seeding == gnep::DriveSeeding::kCar);  // the simulator's default: the car's
}

TEST_CASE("gnep-sim's Monte Carlo plans a draw as the car does by default, per run only on request") {
  // four-cars draw 153: the two seedings pick different equilibria (seeded as the car, Ego collided
  // with Opp, 2026-12-17; with its run seed it did not), so a Monte Carlo that ignored the seeding
  // would fail one of the two comparisons.
  const SimScenario base = crowded_case(1, 4, GridSize::kMonteCarlo);
  const std::uint64_t seed = 153;
  const SimScenario draw = perturbed(base, seed);
  McOptions mo;
  mo.runs = 1;
  mo.seed = seed;
  mo.threads = 1;
  const McRuns car = run_monte_carlo(base, PlannerKind::kGnep, mo);
  mo.run.seeding = gnep::DriveSeeding::kPerRun;
  const McRuns per_run = run_monte_carlo(base, PlannerKind::kGnep, mo);
  REQUIRE(car.summaries.size() == 1);
  REQUIRE(per_run.summaries.size() == 1);
  const RunSummary as_car = with_planner_seed(draw, seed, gnep::kCarSeed);  // what gnep-lcmd's workspace gets
  const RunSummary as_run = with_planner_seed(draw, seed, seed);
  require_same(car.summaries[0], as_car);
  require_same(per_run.summaries[0], as_run);
  CHECK(as_car.status_counts != as_run.status_counts);  // the seeding matters on this draw
}

TEST_CASE("draws that collided only when seeded as the car: no Ego collision, replayed so") {
  // Found by the daemon's closed loop (tests/lcm/mc_client.cpp --compare, docs/lcm.md) before the
  // starting-road-user check (bfdfc8e): four-cars draw 312, three-cars draw 131. Four-cars draw 153
  // still collides seeded so (docs/planner.md): not here until the planner is fixed.
  struct Draw {
    int cars;
    std::uint64_t seed;
  };
  for (const Draw d : {Draw{4, 312}, Draw{3, 131}}) {
    const SimScenario draw = perturbed(crowded_case(1, d.cars, GridSize::kMonteCarlo), d.seed);
    RunOptions o;  // the default: the car's seeding
    const RunSummary s = run_closed_loop(draw, PlannerKind::kGnep, d.seed, o).summary;
    INFO(draw.name << " draw " << d.seed << " min clearance " << s.min_clearance_m);
    CHECK_FALSE(ego_collided(s));
    CHECK(s.plans_undrivable == 0);
  }
}

TEST_CASE("paper case 1 draws that collided seeded as the car: the ego stops before the zone, no collision") {
  // The car-seeded 1000-draw Monte Carlo of case 1 (seed 1) before the safety layer's stop
  // (SafetyOptions::yield, docs/planner.md): draws 525 and 743 collided. 525: both slowed for a
  // near-simultaneous arrival, the human started at 1.9 m/s, no ego strategy kept the margin, and
  // the widest-gap one was a gentle stop that came to rest in the human's path. 196 collided with a
  // first version that treated an ego at rest 0.3 m past its planned stop as committed (it crept
  // in). 743: the evasion braked to rest inside the zone.
  for (const std::uint64_t seed : {525u, 743u, 196u}) {
    const SimScenario draw = perturbed(paper_case(1, GridSize::kMonteCarlo), seed);
    const RunSummary s = run_closed_loop(draw, PlannerKind::kGnep, seed, {}).summary;
    INFO("draw " << seed << " min clearance " << s.min_clearance_m);
    CHECK_FALSE(s.collision);
    CHECK(s.min_clearance_m > 0.5);
    CHECK(s.plans_undrivable == 0);
    REQUIRE(s.completion_s.size() == 2);
    CHECK(std::isfinite(s.completion_s[0]));
    if (seed == 525u) {  // the stop was made
      int yields = 0;
      for (const auto& [status, count] : s.status_counts) yields += status.rfind("yield(", 0) == 0 ? count : 0;
      CHECK(yields > 0);
    }
  }
}
