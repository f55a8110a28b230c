// The paper's two left-turn experiments at the 4-way test-track intersection (lane width 3.15 m):
// Ego (the automated Zoe) arrives from the north-east arm, Opp (a human driver) from the
// south-west arm, both turn left, and their paths meet near the centre.
#pragma once

#include "gnep/model/game.hpp"

namespace gnep {

enum class PaperCase : std::uint8_t {
  kSimultaneousCrossing = 1,  // case 1: both reach the conflict zone at about the same time
  kEarlyCrossing = 2,         // case 2: Opp starts far upstream, Ego turns first
};

inline constexpr int kArmNorthEast = 0, kArmNorthWest = 1, kArmSouthWest = 2, kArmSouthEast = 3;

// The strategy grid used for the paper's scenarios: exactly n strategies (1..1024) over lateral
// offsets within +-0.6 m, target speeds 0.5..6 m/s and reach times 1.5..5 s.
GridSpec paper_grid(int n);

// The scenario of one case with n_ego x n_opp strategies (Table I uses 50x50 .. 160x160).
ScenarioSpec paper_scenario(PaperCase which, int n_ego = 50, int n_opp = 50);

// A paper case extended by cars on the other arms, arriving at about the same time as Ego and
// Opp: agent 2 from the north-west arm straight on, agent 3 from the south-east arm straight on
// (every path crosses or merges with another one, each car due there within ~1 s of another);
// agents 4..7 are second cars on NE, SW, NW, SE, 14 m behind the first (ahead where the arm has
// no room), with the same manoeuvres. 2 <= agents <= kMaxAgents (2: the paper case itself); Ego
// has n_ego strategies, every other car n_other.
// Built-in names: "three-cars", "four-cars" (case 1), "three-cars-case2", "four-cars-case2".
ScenarioSpec crowded_scenario(PaperCase which, int agents, int n_ego = 80, int n_other = 80);

}  // namespace gnep
