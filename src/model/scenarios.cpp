#include "gnep/model/scenarios.hpp"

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

}  // namespace gnep
