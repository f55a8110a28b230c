// The paper's two experiments (Sec. V) in closed loop, on the fixed seed 1, with the gnep planner:
// the qualitative outcome the paper reports. Bands: timings within +-1 s of the paper's, speeds
// as docs/sim.md states them.
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace gnep_sim;

namespace {
RunSummary run_case(int which) { return run_closed_loop(paper_case(which), PlannerKind::kGnep, 1, RunOptions{}).summary; }
// Every planning cycle's solve was certified (statuses "certified", "certified+<safety note>", or
// "yield(certified)": the safety layer's stop before the zone replaced the certified plan).
// Cycles without a solve: "ego-alone" (no road user left before its conflict zone) and the rare
// cycle where the ego has no drivable strategy in its grid (it re-publishes its last plan:
// "reuse(no-ego-strategy)"; at most 5 per run).
void every_solve_certified(const RunSummary& s) {
  int total = 0, certified = 0, undrivable_grid = 0;
  for (const auto& [status, count] : s.status_counts) {
    if (status == "ego-alone") continue;
    if (status == "reuse(no-ego-strategy)") {
      undrivable_grid += count;
      continue;
    }
    total += count;
    if (status.rfind("certified", 0) == 0 || status.rfind("yield(certified", 0) == 0) certified += count;
  }
  INFO("solves " << total << ", certified " << certified << ", cycles without a drivable ego strategy " << undrivable_grid);
  CHECK(total > 0);
  CHECK(certified == total);
  CHECK(undrivable_grid <= 5);
}
void within(double measured, double paper, double tol) {
  INFO("measured " << measured << ", paper " << paper);
  REQUIRE(std::isfinite(measured));
  CHECK(std::fabs(measured - paper) <= tol);
}
}  // namespace

TEST_CASE("paper case 1: Opp crosses first, Ego slows to a low speed without stopping, then turns") {
  const RunSummary s = run_case(1);
  CHECK_FALSE(s.collision);
  CHECK(s.order == "opp-first");                // Opp clears the conflict zone before Ego enters
  CHECK_FALSE(s.ego_stopped);                   // no stop
  CHECK(s.ego_min_speed >= 1.0);                // steady low speed of about 2 m/s ...
  CHECK(s.ego_min_speed <= 3.0);
  CHECK(s.ego_turn_speed <= 3.5);               // ... held through the zone
  within(s.opp_exit_conflict_s, 5.9, 1.0);      // Opp out of the zone at about 5.9 s
  within(s.ego_cross_conflict_point_s, 6.8, 1.0);  // Ego crosses, Opp downstream, at about 6.8 s
  within(s.ego_completion_s, 9.0, 1.0);         // turn completed at about 9.0 s
  CHECK(s.opp_min_speed < 6.0);                 // Opp's deceleration-acceleration pattern
  every_solve_certified(s);
}

TEST_CASE("paper case 2: Ego turns first without stopping, Opp still upstream") {
  const RunSummary s = run_case(2);
  CHECK_FALSE(s.collision);
  CHECK(s.order == "ego-first");                // Ego exits before Opp reaches the zone
  CHECK(s.ego_exit_conflict_s < s.opp_enter_conflict_s);
  CHECK_FALSE(s.ego_stopped);
  CHECK(s.ego_min_speed >= 2.5);                // decelerates to about 3.5 m/s
  CHECK(s.ego_min_speed <= 4.5);
  within(s.ego_turn_speed, 3.5, 1.0);
  within(s.ego_enter_conflict_s, 6.8, 1.0);     // enters the conflict zone at about 6.8 s
  every_solve_certified(s);
}
