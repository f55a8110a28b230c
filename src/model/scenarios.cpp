#include "gnep/model/scenarios.hpp"

#include <string>

namespace gnep {

GridSpec paper_grid(int n) { return GridSpec::with_size(n, 0.6, 0.5, 6.0, 1.5, 5.0, 5); }

ScenarioSpec paper_scenario(PaperCase which, int n_ego, int n_opp) {
  ScenarioSpec sc;
  sc.name = which == PaperCase::kSimultaneousCrossing ? "paper-case1" : "paper-case2";
  AgentSpec ego;
  ego.name = "ego";
  ego.route = {kArmNorthEast, Manoeuvre::kLeft};
  ego.grid = paper_grid(n_ego);
  AgentSpec opp;
  opp.name = "opp";
  opp.route = {kArmSouthWest, Manoeuvre::kLeft};
  opp.grid = paper_grid(n_opp);
  // A human driver: more tolerant of jerk, keener on time.
  opp.weights.jerk_lon = 0.03;
  opp.weights.jerk_lat = 0.03;
  opp.weights.time = 1.2;
  // Arms are 60 m long; the turn begins 6.3 m from the centre, i.e. at s = 53.7 m.
  if (which == PaperCase::kSimultaneousCrossing) {
    ego.initial = {28.0, 0.0, 7.0, 0.0};
    opp.initial = {33.0, 0.0, 7.5, 0.0};
  } else {
    ego.initial = {26.0, 0.0, 7.5, 0.0};
    opp.initial = {5.0, 0.0, 8.0, 0.0};
  }
  sc.agents = {ego, opp};
  return sc;
}

ScenarioSpec crowded_scenario(PaperCase which, int agents, int n_ego, int n_other) {
  ScenarioSpec sc = paper_scenario(which, n_ego, n_other);
  const bool case1 = which == PaperCase::kSimultaneousCrossing;
  if (agents == 3 || agents == 4) sc.name = (agents == 3 ? "three-cars" : "four-cars") + std::string(case1 ? "" : "-case2");
  else if (agents > 4) sc.name += "-" + std::to_string(agents) + "-cars";
  AgentSpec human = sc.agents[1];  // Opp's weights: human drivers
  // The leaders of the other two arms reach their turn start (s = 53.7 m) within ~0.6 s of Ego.
  // North-west straight on crosses both left turns and merges with Ego into the south-east exit;
  // south-east straight on crosses Ego's left turn and merges with Opp into the north-west exit.
  // (A right turn from the south-east meets nobody: its exit, the north-east arm, is no other car's;
  // a left turn there would face the north-west straight car, which the human model leaves to gap
  // acceptance alone: 40 % human-human collisions in 200 draws of gnep-sim.)
  AgentSpec straight = human, se = human;
  straight.name = "nw-straight";
  straight.route = {kArmNorthWest, Manoeuvre::kStraight};
  straight.initial = case1 ? AgentState{30.0, 0.0, 7.0, 0.0} : AgentState{24.0, 0.0, 7.0, 0.0};
  se.name = "se-straight";
  se.route = {kArmSouthEast, Manoeuvre::kStraight};
  se.initial = case1 ? AgentState{32.0, 0.0, 6.5, 0.0} : AgentState{30.0, 0.0, 6.0, 0.0};
  const AgentSpec leaders[4] = {sc.agents[0], sc.agents[1], straight, se};
  for (int i = 2; i < agents && i < kMaxAgents; ++i) {
    AgentSpec a = i < 4 ? leaders[i] : leaders[i - 4];
    if (i >= 4) {  // a follower: a human behind the leader of that arm
      a.weights = human.weights;
      a.name = std::string(leaders[i - 4].name) + "-follower";
      a.initial.s += a.initial.s >= 14.0 ? -14.0 : 14.0;  // ahead where the arm has no room behind
    }
    a.grid = paper_grid(n_other);
    sc.agents.push_back(a);
  }
  return sc;
}

}  // namespace gnep
