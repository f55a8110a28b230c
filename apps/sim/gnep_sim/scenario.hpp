// A closed-loop scenario: the game the gnep planner plays (agents 0 = Ego, 1 = Opp, their starts),
// the human driver who really drives Opp, the simulation settings, and the ranges the Monte Carlo
// draws from. Built-in: the paper's two cases (docs/sim.md explains every number).
#pragma once

#include "gnep_sim/human_driver.hpp"

#include <gnep/model/game.hpp>

#include <cstdint>
#include <string>

namespace gnep_sim {

struct SimSettings {
  double plan_period = 0.1;        // planner cycle [s]
  double sim_dt = 0.02;            // integration step [s] (plan_period must be a multiple)
  double duration = 25.0;          // simulated time [s] (runs end 1 s after both cars are done)
  double completion_margin = 0.0;  // Ego completes the turn this far past the turn's end [m]
  double stop_speed = 0.1;         // Ego "came to rest" below this speed [m/s]
  double deadline_ms = 0.0;        // solver deadline per cycle; 0 = none (deterministic)
};

// Uniform ranges the Monte Carlo draws each run from (half widths around the scenario's values).
struct ScenarioRanges {
  double ego_s = 2.0, ego_v = 0.5;           // [m], [m/s]
  double opp_s = 4.0, opp_v = 0.8;           // [m], [m/s]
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
  gnep::ScenarioSpec game;  // agents[0] = Ego (planned), agents[1] = Opp (the planner's model)
  HumanParams human;
  SimSettings sim;
  ScenarioRanges ranges;
};

enum class GridSize : std::uint8_t { kPaper = 0, kMonteCarlo = 1 };

// The paper's experiments with the initial states and human parameters chosen to match Sec. V.
// kPaper: the grid of the reproduced experiments; kMonteCarlo: the small 30x30 grid.
SimScenario paper_case(int which, GridSize grid = GridSize::kPaper);

// One Monte Carlo draw of `base`: starts and human parameters varied within base.ranges.
SimScenario perturbed(const SimScenario& base, std::uint64_t seed);

}  // namespace gnep_sim
