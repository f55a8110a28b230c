// The closed loop: every plan_period the planner re-plans from the current states, Ego's
// controller tracks the plan with the kinematic car and the human model drives Opp, both
// integrated at sim_dt; footprints are checked with FCL at every step.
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

enum class PlannerKind { kGnep, kConstantSpeed, kAlwaysYield, kGapAcceptance };
const char* to_string(PlannerKind k) noexcept;
bool parse_planner(const std::string& name, PlannerKind* out) noexcept;
inline constexpr PlannerKind kAllPlanners[] = {PlannerKind::kGnep, PlannerKind::kConstantSpeed,
                                               PlannerKind::kAlwaysYield, PlannerKind::kGapAcceptance};

// One row per planning cycle (the trace).
struct TraceRow {
  double t = 0.0;
  CarState ego, opp;
  Frenet ego_f, opp_f;
  double ego_zone_a = 0.0, ego_zone_b = 0.0;  // Ego's safety ellipse semi-axes (Ego's view) [m]
  double opp_zone_a = 0.0, opp_zone_b = 0.0;  // Opp's, as Ego sizes it [m]
  double clearance = 0.0;                      // footprint distance [m]
  PlanResult result;
  bool human_yielding = false;
  double human_offset_target = 0.0;
};

struct RunOptions {
  bool keep_trace = false;  // rows and plans (for traces and figures)
  bool keep_snapshots = false;  // every cycle's WorldSnapshot (gnep-sim --record-snapshots)
  GameSolverKind solver = default_game_solver();
  const gnep::ContinuityOptions* continuity = nullptr;  // the gnep planner's; null: the library's default
  // A planner of the caller's for Ego (e.g. gnep-lcmd behind LCM); the PlannerKind then only names it.
  Planner* planner = nullptr;
};

// The static picture of a run, for drawing: road boundary, both reference paths and the
// conflict zone's entry/exit points on each path.
struct RunMap {
  std::vector<double> boundary_x, boundary_y;
  std::vector<double> ego_path_x, ego_path_y, opp_path_x, opp_path_y;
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
