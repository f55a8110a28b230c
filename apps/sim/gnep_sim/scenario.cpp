#include "gnep_sim/scenario.hpp"

#include <gnep/model/scenarios.hpp>
#include <gnep/planner/planner.hpp>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

namespace gnep_sim {

namespace {

constexpr double kArmLength = 100.0;        // [m]
constexpr double kLibraryArmLength = 60.0;  // gnep::paper_scenario's arms [m]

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
    sc.humans.assign(1, HumanParams{});
    sc.human(1).desired_speed = 8.0;
    sc.human(1).assertiveness = 1.0;
    sc.human(1).critical_gap = 0.5;
  } else {
    // Opp far upstream: no immediate conflict.
    ego.initial = {59.0, 0.0, 7.5, 0.0};
    opp.initial = {40.0, 0.0, 8.0, 0.0};
    sc.humans.assign(1, HumanParams{});
    sc.human(1).desired_speed = 8.5;
  }
  return sc;
}

SimScenario crowded_case(int which, int cars, GridSize grid) {
  if (cars < 2 || cars > gnep::kMaxAgents) throw std::invalid_argument("crowded_case: 2..8 cars");
  SimScenario sc = paper_case(which, grid);
  if (cars == 2) return sc;
  const gnep::PaperCase pc = which == 1 ? gnep::PaperCase::kSimultaneousCrossing : gnep::PaperCase::kEarlyCrossing;
  const gnep::ScenarioSpec crowded = gnep::crowded_scenario(pc, cars);
  sc.name = sc.base = sc.game.name = crowded.name;
  // The library's starts are on 60 m arms with its own Ego start: each extra car keeps its
  // distance to the centre relative to Ego's (the same near-simultaneous arrivals).
  const double shift = (kArmLength - sc.game.agents[0].initial.s) - (kLibraryArmLength - crowded.agents[0].initial.s);
  const gnep::AgentSpec model = sc.game.agents[1];  // the planner's model of a human
  for (int i = 2; i < cars; ++i) {
    gnep::AgentSpec a = crowded.agents[static_cast<std::size_t>(i)];
    const double from_centre = kLibraryArmLength - a.initial.s + shift;
    a.initial.s = kArmLength - from_centre;
    a.grid = model.grid;
    a.vehicle = model.vehicle;
    a.weights = model.weights;
    sc.game.agents.push_back(a);
    HumanParams h;
    h.desired_speed = 8.0;
    sc.humans.push_back(h);
  }
  return sc;
}

bool builtin_scenario(const std::string& name, GridSize grid, SimScenario* out) {
  static const struct {
    const char* name;
    int which, cars;
  } kTable[] = {{"paper-case1", 1, 2}, {"paper-case2", 2, 2},      {"three-cars", 1, 3},
                {"four-cars", 1, 4},   {"three-cars-case2", 2, 3}, {"four-cars-case2", 2, 4}};
  for (const auto& e : kTable)
    if (name == e.name) {
      *out = crowded_case(e.which, e.cars, grid);
      return true;
    }
  return false;
}

SimScenario perturbed(const SimScenario& base, std::uint64_t seed) {
  SimScenario sc = base;
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 17);
  auto jitter = [&rng](double centre, double half) {
    return std::uniform_real_distribution<double>(centre - half, centre + half)(rng);
  };
  const ScenarioRanges& r = base.ranges;
  gnep::AgentState& ego = sc.game.agents[0].initial;
  ego.s = jitter(ego.s, r.ego_s);
  ego.v = std::max(jitter(ego.v, r.ego_v), 0.5);
  for (int i = 1; i < sc.cars(); ++i) {  // in this order: a two-car draw is the draw of before N cars
    gnep::AgentState& other = sc.game.agents[static_cast<std::size_t>(i)].initial;
    other.s = jitter(other.s, r.opp_s);
    other.v = std::max(jitter(other.v, r.opp_v), 0.5);
    HumanParams& h = sc.human(i);
    h.desired_speed = std::max(jitter(h.desired_speed, r.desired_speed), 2.0);
    h.lat_accel_comfort = std::max(jitter(h.lat_accel_comfort, r.lat_accel_comfort), 0.8);
    h.accel = std::max(jitter(h.accel, r.accel), 0.5);
    h.decel = std::max(jitter(h.decel, r.decel), 0.8);
    h.reaction_time = std::clamp(jitter(h.reaction_time, r.reaction_time), 0.2, 2.5);
    h.lateral_sigma = std::max(jitter(h.lateral_sigma, r.lateral_sigma), 0.0);
    h.critical_gap = std::max(jitter(h.critical_gap, r.critical_gap), 0.3);
    h.assertiveness = std::clamp(jitter(h.assertiveness, r.assertiveness), 0.0, 1.0);
  }
  return sc;
}

}  // namespace gnep_sim
