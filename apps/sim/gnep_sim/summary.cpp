#include "gnep_sim/summary.hpp"

#include "statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gnep_sim {

double percentile(std::vector<double> xs, double q) {
  return gnep_stats::percentile(gnep_stats::without_nan(std::move(xs)), q);
}

namespace {
nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["planner"] = s.planner;
  if (!s.solver.empty()) j["solver"] = s.solver;
  j["seed"] = s.seed;
  j["collision"] = s.collision;
  j["min_clearance_m"] = num(s.min_clearance_m);
  j["ego_enter_conflict_s"] = num(s.ego_enter_conflict_s);
  j["ego_exit_conflict_s"] = num(s.ego_exit_conflict_s);
  j["opp_enter_conflict_s"] = num(s.opp_enter_conflict_s);
  j["opp_exit_conflict_s"] = num(s.opp_exit_conflict_s);
  j["ego_cross_conflict_point_s"] = num(s.ego_cross_conflict_point_s);
  j["opp_cross_conflict_point_s"] = num(s.opp_cross_conflict_point_s);
  j["ego_completion_s"] = num(s.ego_completion_s);
  j["ego_max_jerk_long"] = num(s.ego_max_jerk_long);
  j["ego_max_jerk_lat"] = num(s.ego_max_jerk_lat);
  j["ego_max_steer"] = num(s.ego_max_steer);
  j["ego_max_steer_rate"] = num(s.ego_max_steer_rate);
  j["plans_checked"] = s.plans_checked;
  j["plans_undrivable"] = s.plans_undrivable;
  j["ego_min_speed"] = num(s.ego_min_speed);
  j["ego_stopped"] = s.ego_stopped;
  j["ego_turn_speed"] = num(s.ego_turn_speed);
  j["opp_min_speed"] = num(s.opp_min_speed);
  j["order"] = s.order;
  j["solver_ms"] = {{"p50", num(s.solver_ms.p50)}, {"p99", num(s.solver_ms.p99)}, {"max", num(s.solver_ms.max)}};
  j["status_counts"] = s.status_counts;
  j["cycles"] = s.cycles;
  j["duration_s"] = s.duration_s;
  return j;
}

}  // namespace gnep_sim
