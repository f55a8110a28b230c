#include "gnep_sim/scenario.hpp"

#include <gnep/model/scenarios.hpp>
#include <gnep/planner/planner.hpp>

#include <algorithm>
#include <random>

namespace gnep_sim {

namespace {

constexpr double kArmLength = 100.0;  // [m]

}  // namespace

SimScenario paper_case(int which, GridSize grid) {
  SimScenario sc;
  const bool case1 = which == 1;
  sc.game = gnep::paper_scenario(case1 ? gnep::PaperCase::kSimultaneousCrossing : gnep::PaperCase::kEarlyCrossing);
  sc.name = case1 ? "paper-case1" : "paper-case2";
  sc.base = sc.name;
  sc.game.name = sc.name;
  for (gnep::AgentSpec& a : sc.game.agents) a.grid = gnep::planner_grid(grid == GridSize::kPaper ? gnep::kPaperExperimentGrid : gnep::kValidatedGrid);  // the library's validated grids
  // Longer arms than the core's 60 m so that no 8 s strategy runs off the mapped road near the
  // end of the turn; arc lengths below are from the arm's end (centre at s = 100 m).
  for (gnep::ArmSpec& arm : sc.game.intersection.arms) arm.length = kArmLength;
  gnep::AgentSpec& ego = sc.game.agents[0];
  gnep::AgentSpec& opp = sc.game.agents[1];
  // The planner's model of the human (the library's, as gnep-lcmd's).
  opp = gnep::human_model(opp);
  // Ego values progress 2.5x the library's default (time weight 1): with the default, the
  // equilibrium turn speed of an unhindered Ego is about 3 m/s and it crossed 1-2 s later than
  // the paper's car in both cases.
  ego.weights.time = gnep::kValidatedEgoTimeWeight;
  if (case1) {
    // Both arrive together; the human, slightly ahead, claims the zone (assertive), slows for the
    // turn and accelerates out; Ego has to hold back.
    ego.initial = {72.0, 0.0, 7.0, 0.0};
    opp.initial = {75.0, 0.0, 6.5, 0.0};
    sc.human.desired_speed = 8.0;
    sc.human.assertiveness = 1.0;
    sc.human.critical_gap = 0.5;
  } else {
    // Opp far upstream: no immediate conflict.
    ego.initial = {59.0, 0.0, 7.5, 0.0};
    opp.initial = {40.0, 0.0, 8.0, 0.0};
    sc.human.desired_speed = 8.5;
  }
  return sc;
}

SimScenario perturbed(const SimScenario& base, std::uint64_t seed) {
  SimScenario sc = base;
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 17);
  auto jitter = [&rng](double centre, double half) {
    return std::uniform_real_distribution<double>(centre - half, centre + half)(rng);
  };
  const ScenarioRanges& r = base.ranges;
  gnep::AgentState& ego = sc.game.agents[0].initial;
  gnep::AgentState& opp = sc.game.agents[1].initial;
  ego.s = jitter(ego.s, r.ego_s);
  ego.v = std::max(jitter(ego.v, r.ego_v), 0.5);
  opp.s = jitter(opp.s, r.opp_s);
  opp.v = std::max(jitter(opp.v, r.opp_v), 0.5);
  HumanParams& h = sc.human;
  h.desired_speed = std::max(jitter(h.desired_speed, r.desired_speed), 2.0);
  h.lat_accel_comfort = std::max(jitter(h.lat_accel_comfort, r.lat_accel_comfort), 0.8);
  h.accel = std::max(jitter(h.accel, r.accel), 0.5);
  h.decel = std::max(jitter(h.decel, r.decel), 0.8);
  h.reaction_time = std::clamp(jitter(h.reaction_time, r.reaction_time), 0.2, 2.5);
  h.lateral_sigma = std::max(jitter(h.lateral_sigma, r.lateral_sigma), 0.0);
  h.critical_gap = std::max(jitter(h.critical_gap, r.critical_gap), 0.3);
  h.assertiveness = std::clamp(jitter(h.assertiveness, r.assertiveness), 0.0, 1.0);
  return sc;
}

}  // namespace gnep_sim
