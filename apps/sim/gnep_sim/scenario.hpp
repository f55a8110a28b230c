// A closed-loop scenario: the game the gnep planner plays (agents 0 = Ego, 1 = Opp, their starts),
// the human driver who really drives Opp, the simulation settings, and the ranges the Monte Carlo
// draws from. Built-in: the paper's two cases (docs/sim.md explains every number).
#pragma once

#include <gnep/model/game.hpp>

#include <cstdint>
#include <string>

namespace gnep_sim {

// The human driver of Opp. Longitudinal: a speed law towards min(desired speed, curve speed,
// stopping speed) with comfortable acceleration/braking, a reaction delay on every decision and a
// noisy acceleration; lateral: an Ornstein-Uhlenbeck wander of the lane offset; interaction: a
// gap-acceptance decision at the conflict zone on the (delayed) perception of the other car.
struct HumanParams {
  double desired_speed = 8.0;      // cruising speed [m/s]
  double lat_accel_comfort = 2.0;  // lateral acceleration it accepts in the turn [m/s^2]
  double accel = 1.5;              // comfortable acceleration [m/s^2]
  double decel = 2.0;              // comfortable braking [m/s^2]
  double max_decel = 6.0;          // hardest braking it will use [m/s^2]
  double speed_gain = 0.8;         // a = gain (v_ref - v), clamped [1/s]
  double reaction_time = 0.8;      // delay of perception and of the pedal response [s]
  double accel_noise = 0.15;       // std of a white acceleration disturbance [m/s^2]
  double lateral_sigma = 0.12;     // stationary std of the lane offset [m]
  double lateral_tau = 2.5;        // correlation time of the offset wander [s]
  double critical_gap = 1.5;       // time margin it wants over the other car at the zone [s]
  // 0: goes first only if it can clear the zone before the other car arrives (cautious);
  // 1: goes first as soon as it arrives first (assertive); in between: interpolated.
  double assertiveness = 0.5;
  bool attentive = true;           // false: ignores the other car entirely
};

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
