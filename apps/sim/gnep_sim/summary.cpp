#include "gnep_sim/summary.hpp"

#include "statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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
  j["cars"] = s.cars;
  j["collision_pairs"] = s.collision_pairs;
  nlohmann::json done = nlohmann::json::array();
  for (double c : s.completion_s) done.push_back(num(c));
  j["completion_s"] = done;
  j["deadlocks"] = s.deadlocks;
  j["longest_standstill_s"] = num(s.longest_standstill_s);
  j["order_flips"] = s.order_flips;
  return j;
}

RunSummary summary_from_json(const nlohmann::json& j) {
  const auto num = [&](const char* key) {
    if (!j.contains(key)) throw std::invalid_argument(std::string(key) + ": missing");
    const nlohmann::json& v = j.at(key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) throw std::invalid_argument(std::string(key) + ": expected a number");
    return v.get<double>();
  };
  try {
    RunSummary s;
    s.scenario = j.at("scenario").get<std::string>();
    s.planner = j.at("planner").get<std::string>();
    if (j.contains("solver")) s.solver = j.at("solver").get<std::string>();
    s.seed = j.at("seed").get<std::uint64_t>();
    s.collision = j.at("collision").get<bool>();
    s.min_clearance_m = num("min_clearance_m");
    s.ego_enter_conflict_s = num("ego_enter_conflict_s");
    s.ego_exit_conflict_s = num("ego_exit_conflict_s");
    s.opp_enter_conflict_s = num("opp_enter_conflict_s");
    s.opp_exit_conflict_s = num("opp_exit_conflict_s");
    s.ego_cross_conflict_point_s = num("ego_cross_conflict_point_s");
    s.opp_cross_conflict_point_s = num("opp_cross_conflict_point_s");
    s.ego_completion_s = num("ego_completion_s");
    s.ego_max_jerk_long = num("ego_max_jerk_long");
    s.ego_max_jerk_lat = num("ego_max_jerk_lat");
    s.ego_max_steer = num("ego_max_steer");
    s.ego_max_steer_rate = num("ego_max_steer_rate");
    s.plans_checked = j.at("plans_checked").get<int>();
    s.plans_undrivable = j.at("plans_undrivable").get<int>();
    s.ego_min_speed = num("ego_min_speed");
    s.ego_stopped = j.at("ego_stopped").get<bool>();
    s.ego_turn_speed = num("ego_turn_speed");
    s.opp_min_speed = num("opp_min_speed");
    s.order = j.at("order").get<std::string>();
    s.status_counts = j.at("status_counts").get<std::map<std::string, int>>();
    s.cycles = j.at("cycles").get<int>();
    s.duration_s = j.at("duration_s").get<double>();
    if (j.contains("cars")) s.cars = j.at("cars").get<int>();
    if (j.contains("collision_pairs")) s.collision_pairs = j.at("collision_pairs").get<std::vector<std::string>>();
    if (j.contains("completion_s"))
      for (const nlohmann::json& c : j.at("completion_s"))
        s.completion_s.push_back(c.is_null() ? std::numeric_limits<double>::quiet_NaN() : c.get<double>());
    if (j.contains("deadlocks")) s.deadlocks = j.at("deadlocks").get<int>();
    if (j.contains("longest_standstill_s")) s.longest_standstill_s = num("longest_standstill_s");
    if (j.contains("order_flips")) s.order_flips = j.at("order_flips").get<int>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(e.what());
  }
}

}  // namespace gnep_sim
