// The closed loop: every plan_period the planner re-plans from the current states, Ego's
// controller tracks the plan with the kinematic car and one human model drives each other car,
// all integrated at sim_dt; the footprints of every pair are checked with FCL at every step.
#pragma once

#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/plan.hpp"
#include "gnep_sim/scenario.hpp"
#include "gnep_sim/snapshot_log.hpp"
#include "gnep_sim/summary.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace gnep_sim {

enum class PlannerKind { kGnep, kConstantSpeed, kAlwaysYield, kGapAcceptance, kRightBeforeLeft };
const char* to_string(PlannerKind k) noexcept;
bool parse_planner(const std::string& name, PlannerKind* out) noexcept;
inline constexpr PlannerKind kAllPlanners[] = {PlannerKind::kGnep, PlannerKind::kConstantSpeed,
                                               PlannerKind::kAlwaysYield, PlannerKind::kGapAcceptance,
                                               PlannerKind::kRightBeforeLeft};

// One row per planning cycle (the trace); every vector has one entry per car, in agent order
// (0: Ego, 1: Opp, ...).
struct TraceRow {
  double t = 0.0;
  std::vector<CarState> cars;
  std::vector<Frenet> frenet;          // each on its own reference path
  std::vector<double> zone_a, zone_b;  // safety ellipse semi-axes, as Ego sizes them [m]
  double clearance = 0.0;              // smallest footprint distance of Ego to another car [m]
  PlanResult result;
  std::vector<bool> human_yielding;        // false for Ego
  std::vector<double> human_offset_target; // [m]; 0 for Ego
};

struct RunOptions {
  bool keep_trace = false;  // rows and plans (for traces and figures)
  bool keep_snapshots = false;  // every cycle's WorldSnapshot (gnep-sim --record-snapshots)
  GameSolverKind solver = default_game_solver();
  const gnep::ContinuityOptions* continuity = nullptr;  // the gnep planner's; null: the library's default
  bool keep_order = false;  // the gnep planner's gnep::SelectionOptions::keep_order (gnep-sim --keep-order)
  // How the gnep planner's workspace is seeded (gnep::drive_seed): kCar, as gnep-lcmd on the car
  // (default: every run validates the car's behaviour), or kPerRun, the run's seed (gnep-sim
  // --planner-seeding run, studies of the seed's influence).
  gnep::DriveSeeding seeding = gnep::DriveSeeding::kCar;
  // A planner of the caller's for Ego (e.g. gnep-lcmd behind LCM); the PlannerKind then only names it.
  Planner* planner = nullptr;
};

// The static picture of a run, for drawing: road boundary, every car's reference path and the
// entry/exit points of Ego's and Opp's conflict zone on each of their paths.
struct RunMap {
  std::vector<double> boundary_x, boundary_y;
  std::vector<std::vector<double>> path_x, path_y;  // per car
  double ego_zone[4] = {0, 0, 0, 0}, opp_zone[4] = {0, 0, 0, 0};  // entry x, y, exit x, y [m]
};

struct RunRecord {
  RunSummary summary;
  std::vector<TraceRow> rows;
  std::vector<Plan> plans;  // the plan of every cycle (keep_trace only)
  std::vector<double> cycle_ms;  // planning time of every cycle [ms]
  RunMap map;                    // keep_trace only
  std::vector<RecordedCycle> snapshots;  // keep_snapshots only
};

// Throws std::runtime_error on a scenario that cannot be set up.
RunRecord run_closed_loop(const SimScenario& sc, PlannerKind planner, std::uint64_t seed, const RunOptions& opt);

}  // namespace gnep_sim
