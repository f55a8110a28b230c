// What one closed-loop run measured (the JSON summary), and its JSON form.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gnep_sim {

struct Percentiles {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
};
// Percentile q in [0, 100] of xs ignoring its NaN entries (NaN marks "missing" in the simulator),
// by the one definition of apps/common/statistics.hpp; NaN when nothing is left.
double percentile(std::vector<double> xs, double q);

// The ego_* / opp_* conflict fields concern Ego and Opp (agent 1) and their zone; with N cars the
// collision, clearance and per-car fields cover every car.
struct RunSummary {
  std::string scenario, planner, solver;
  std::uint64_t seed = 0;
  int cars = 2;
  bool collision = false;          // footprints of some pair overlapped at some step (FCL boxes)
  std::vector<std::string> collision_pairs;  // every pair that collided, "i-j" (agent indices, i < j)
  double min_clearance_m = 0.0;    // smallest footprint distance of any pair (0 when colliding) [m]
  // Per car (agent order): passes its turn's end (+ completion margin) [s]; NaN: never.
  std::vector<double> completion_s;
  // Deadlocks: episodes of more than kDeadlockTime in which no car that has not completed moves
  // above the stop speed (while some car has not completed).
  int deadlocks = 0;
  double longest_standstill_s = 0.0;  // the longest such standstill, deadlock or not [s]
  // Order flips (gnep only; rules: 0): cycles in which a played road user's decided order of passage
  // (gnep::PlayedRoadUser::order) differs from the last decided one it had.
  int order_flips = 0;
  // Times the car's footprint first enters / finally leaves the conflict zone [s]; NaN: never.
  double ego_enter_conflict_s = 0.0, ego_exit_conflict_s = 0.0;
  double opp_enter_conflict_s = 0.0, opp_exit_conflict_s = 0.0;
  // Times the car's centre passes the conflict point (closest approach of the two paths) [s].
  double ego_cross_conflict_point_s = 0.0, opp_cross_conflict_point_s = 0.0;
  double ego_completion_s = 0.0;   // Ego passes the turn's end (+ completion margin) [s]; NaN: never
  double ego_max_jerk_long = 0.0;  // max |da/dt| until completion [m/s^3]
  double ego_max_jerk_lat = 0.0;   // max |d(a_lat)/dt| until completion [m/s^3]
  double ego_max_steer = 0.0;      // max |road-wheel angle| until completion [rad]
  double ego_max_steer_rate = 0.0; // max |d steer / dt| until completion [rad/s]
  int plans_checked = 0;           // library plans handed to Ego's controller and checked (gnep only)
  int plans_undrivable = 0;        // of which broke a vehicle limit (check_drivable): must stay 0
  double ego_min_speed = 0.0;      // from the start until completion [m/s]
  bool ego_stopped = false;        // ego_min_speed below the scenario's stop speed
  double ego_turn_speed = 0.0;     // mean Ego speed while it occupies the conflict zone [m/s]
  double opp_min_speed = 0.0;      // until Opp leaves the zone [m/s]
  std::string order;               // "opp-first", "ego-first", "overlap" or "incomplete"
  Percentiles solver_ms;           // planning time per cycle [ms]
  std::map<std::string, int> status_counts;
  int cycles = 0;
  double duration_s = 0.0;
};

inline constexpr double kDeadlockTime = 5.0;  // [s]

nlohmann::json to_json(const RunSummary& s);
// Its inverse (null: NaN; solver_ms is not read; the N-car keys optional: a file of before N cars
// reads as two cars); std::invalid_argument naming the key otherwise.
RunSummary summary_from_json(const nlohmann::json& j);

}  // namespace gnep_sim
