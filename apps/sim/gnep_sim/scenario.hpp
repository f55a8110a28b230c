// A closed-loop scenario: the game the gnep planner plays (agents 0 = Ego, 1.. = the other cars,
// their starts; agent 1 = Opp is also the planner's model of every human), the human driver who
// really drives each other car, the simulation settings, and the ranges the Monte Carlo draws from.
// Built-in: the paper's two cases and their crowded versions with 3 and 4 cars (docs/sim.md
// explains every number).
#pragma once

#include "gnep_sim/human_driver.hpp"

#include <gnep/model/game.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gnep_sim {

struct SimSettings {
  double plan_period = 0.1;        // planner cycle [s]
  double sim_dt = 0.02;            // integration step [s] (plan_period must be a multiple)
  double duration = 25.0;          // simulated time [s] (runs end 1 s after every car is done)
  double completion_margin = 0.0;  // Ego completes the turn this far past the turn's end [m]
  double stop_speed = 0.1;         // Ego "came to rest" below this speed [m/s]
  double deadline_ms = 0.0;        // solver deadline per cycle; 0 = none (deterministic)
};

// Uniform ranges the Monte Carlo draws each run from (half widths around the scenario's values).
// opp_* and the human ranges apply to every car but Ego, each car drawn on its own.
struct ScenarioRanges {
  double ego_s = 2.0, ego_v = 0.5;           // [m], [m/s]
  double opp_s = 4.0, opp_v = 0.8;           // every other car's [m], [m/s]
  double desired_speed = 1.0;                // [m/s]
  double lat_accel_comfort = 0.4;            // [m/s^2]
  double accel = 0.4, decel = 0.5;           // [m/s^2]
  double reaction_time = 0.4;                // [s]
  double lateral_sigma = 0.06;               // [m]
  double critical_gap = 0.5;                 // [s]
  double assertiveness = 0.3;                // [-]
};

struct SimScenario {
  std::string name = "scenario";
  std::string base = "paper-case1";  // the built-in case it derives from (its map and routes)
  // agents[0] = Ego (planned), agents[1..] = the other cars; agents[1] is also the planner's
  // model of every human (the library planner's PlannerSpec::human).
  gnep::ScenarioSpec game;
  std::vector<HumanParams> humans;  // humans[i - 1] drives agent i (one per other car)
  SimSettings sim;
  ScenarioRanges ranges;

  int cars() const noexcept { return static_cast<int>(game.agents.size()); }
  HumanParams& human(int agent) { return humans.at(static_cast<std::size_t>(agent - 1)); }
  const HumanParams& human(int agent) const { return humans.at(static_cast<std::size_t>(agent - 1)); }
};

enum class GridSize : std::uint8_t { kPaper = 0, kMonteCarlo = 1 };

// The paper's experiments with the initial states and human parameters chosen to match Sec. V.
// kPaper: the grid of the reproduced experiments; kMonteCarlo: the small 30x30 grid.
SimScenario paper_case(int which, GridSize grid = GridSize::kPaper);

// A paper case with cars on the other arms (gnep::crowded_scenario's routes: agent 2 from the
// north-west arm straight on, agent 3 from the south-east arm straight on, agents 4..7 second
// cars on each arm), Ego and Opp as in paper_case(which). 2 <= cars <= gnep::kMaxAgents.
// Names: "three-cars", "four-cars", "three-cars-case2", "four-cars-case2" (others: "-N-cars").
SimScenario crowded_case(int which, int cars, GridSize grid = GridSize::kPaper);

// The built-in scenario of a name (paper-case1/2, three-cars, four-cars, three-cars-case2,
// four-cars-case2); false when the name is not one.
bool builtin_scenario(const std::string& name, GridSize grid, SimScenario* out);
inline constexpr const char* kBuiltinSimScenarios[] = {"paper-case1", "paper-case2",      "three-cars",
                                                       "four-cars",   "three-cars-case2", "four-cars-case2"};

// One Monte Carlo draw of `base`: every car's start and every human's parameters varied within
// base.ranges (Ego, then agent 1 and its human, then agent 2 and its human, ...: a two-car draw is
// what it was before N cars).
SimScenario perturbed(const SimScenario& base, std::uint64_t seed);

}  // namespace gnep_sim
