// Monte Carlo over seeded draws of a scenario (starts and human parameters within the
// scenario's ranges), run on a pool of threads, and the table the README reports.
#pragma once

#include "gnep_sim/closed_loop.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gnep_sim {

struct McOptions {
  int runs = 1000;
  std::uint64_t seed = 1;  // run i draws perturbed(base, seed + i) and seeds its human with seed + i
                           // (its gnep planner: run.seeding, the car's by default)
  int threads = 2;
  RunOptions run;
};

struct McRuns {
  std::vector<RunSummary> summaries;  // in run order
  std::vector<double> cycle_ms;       // every planning cycle of every run [ms]
};

// Throws std::runtime_error if a run cannot be set up.
McRuns run_monte_carlo(const SimScenario& base, PlannerKind planner, const McOptions& opt);

// Completion of one car over the runs [s] (completed runs only).
struct CarCompletion {
  double median = 0.0, p95 = 0.0;
  int incomplete = 0;
};

struct McTable {
  std::string scenario, planner;
  int cars = 2;
  int runs = 0, collisions = 0, stops = 0, incomplete = 0;  // collisions: runs where any pair collided
  int ego_collisions = 0;                                   // runs where Ego collided
  int deadlocks = 0, deadlock_runs = 0;                     // episodes (summary.hpp), runs with one
  int order_flips = 0, order_flip_runs = 0;                 // flips over all runs, runs with one (gnep)
  std::vector<CarCompletion> completion_by_car;             // agent order
  double collision_rate = 0.0;
  double clearance_p5 = 0.0, clearance_median = 0.0;    // [m]
  double completion_median = 0.0, completion_p95 = 0.0; // [s], over completed runs
  double jerk_long_p95 = 0.0, jerk_long_max = 0.0;      // of the per-run maxima [m/s^3]
  double jerk_lat_p95 = 0.0;                            // [m/s^3]
  double steer_p95 = 0.0, steer_rate_p95 = 0.0;         // of the per-run max |steer| [rad], |rate| [rad/s]
  int plans_checked = 0, plans_undrivable = 0;          // library plans checked / breaking a vehicle limit
  double solver_p99 = 0.0, solver_max = 0.0;            // over all cycles [ms]
  std::map<std::string, int> status_counts;
};

McTable tabulate(const McRuns& runs);
nlohmann::json to_json(const McTable& t);
// The table; scenarios of more than two cars add a table of every car's completion.
std::string markdown_table(const std::vector<McTable>& rows);

}  // namespace gnep_sim
