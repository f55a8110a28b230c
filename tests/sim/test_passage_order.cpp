// The order of passage across cycles (gnep::SelectionOptions::keep_order) on recorded closed-loop
// cycles of three-cars and four-cars: each cycle replayed through the library planner with and
// without it. With it, every equilibrium it keeps is certified by the played game's exact
// deviation (independently of the solver), with no allocation; without it, nothing is ever kept. (How much it
// lowers the order flips is a closed-loop figure: docs/sim.md.)
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/scenario.hpp"

#include <gnep/model/composite_game.hpp>
#include <gnep/planner/planner.hpp>
#include <gnep/solver/solver.hpp>

#include "counting_allocator.hpp"
#include "support/test_scale.hpp"
#include "planner/planner_fixtures.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace gnep_sim;

namespace {

// The played game as the workspace holds it.
gnep::CompositeGame played_game(const gnep::PlannerModel& m, const gnep::PlannerWorkspace& ws, const gnep::PlanResult& r) {
  gnep::CompositeGame g;
  REQUIRE(planner_fixtures::played_game(m, ws, r, &g));
  return g;
}

}  // namespace

TEST_CASE("keep_order on recorded three- and four-cars cycles: every kept equilibrium certified, off: never kept") {
  int kept = 0, certified = 0, cycles = 0;
  long allocations = 0;
  const int seeds = gnep_testing::scaled(8, 2);  // GNEP_TEST_SCALE: tests/support/test_scale.hpp
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    const SimScenario sc = perturbed(crowded_case(1, seed % 2 == 1 ? 3 : 4, GridSize::kMonteCarlo), seed);
    RunOptions ro;
    ro.keep_snapshots = true;
    const RunRecord rec = run_closed_loop(sc, PlannerKind::kGnep, seed, ro);
    REQUIRE(!rec.snapshots.empty());
    const gnep::PlannerModel on = gnep::PlannerModel::create(planner_spec(sc, GameSolverKind::kPso, nullptr, true)).value();
    const gnep::PlannerModel off = gnep::PlannerModel::create(planner_spec(sc, GameSolverKind::kPso, nullptr, false)).value();
    auto ws_on = on.create_workspace(seed).value();
    auto ws_off = off.create_workspace(seed).value();
    gnep::PlanResult r_on = on.create_result(), r_off = off.create_result();
    for (const RecordedCycle& c : rec.snapshots) {
      const gnep::WorldSnapshot snap = c.snapshot();
      {
        gnep_testing::AllocationScope scope;  // the kept cycles' best responses included
        gnep::plan(on, ws_on, snap, gnep::Clock::time_point::max(), &r_on);
        allocations += scope.count();
      }
      gnep::plan(off, ws_off, snap, gnep::Clock::time_point::max(), &r_off);
      CAPTURE(seed, c.time);
      CHECK_FALSE(r_off.order_kept);
      ++cycles;
      if (!r_on.order_kept) continue;
      ++kept;
      CHECK(r_on.solve_status == gnep::SolveStatus::kCertified);
      gnep::Profile eq{};  // the kept equilibrium (the ego's published strategy may be the safety layer's)
      eq[0] = r_on.equilibrium_strategy;
      for (int p = 0; p < r_on.num_players; ++p) eq[static_cast<std::size_t>(p + 1)] = r_on.players[static_cast<std::size_t>(p)].strategy;
      const gnep::CompositeGame g = played_game(on, ws_on, r_on);
      const double j = gnep::exact_criterion(g, gnep::CompositeGame::Data{}, eq);
      CHECK(j <= on.spec().solver.tolerance);
      certified += j <= on.spec().solver.tolerance ? 1 : 0;
    }
  }
  CAPTURE(cycles, kept, certified);
#ifndef GNEP_SANITIZED
  CHECK(allocations == 0);
#else
  (void)allocations;  // the sanitizers replace the allocator
#endif
  if (seeds == 8) CHECK(kept >= 1);  // the mechanism runs on these cycles (2 of 1455 when written; deterministic)
  CHECK(certified == kept);
}
