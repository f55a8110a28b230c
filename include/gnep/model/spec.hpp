// What a game is built from: the scenario (intersection, horizon, agents with their vehicles,
// zones, weights and grids), each agent's state on its route, and the capacity of the memory.
#pragma once

#include "gnep/geometry/intersection.hpp"
#include "gnep/model/cost.hpp"
#include "gnep/model/strategy.hpp"
#include "gnep/model/vehicle.hpp"

#include <array>
#include <string>
#include <vector>

namespace gnep {

// State of an agent on its route: arc length s along its reference path [m], lateral offset d
// [m] (> 0 left), speed v [m/s] and longitudinal acceleration a [m/s^2].
// An agent's state: arc length s and lateral offset d along its route [m], speed [m/s],
// acceleration [m/s^2]. Continuing a last plan (docs/planner.md) every strategy may also start
// with its jerk j [m/s^3] (has_jerk) and with its heading and curvature, as an offset slope
// d1 = dd/ds [-] and offset curvature d2 = d''(s) [1/m] (has_heading); without, with each
// profile's own jerk and d' = d'' = 0 (the paper's).
// A car ahead on the agent's own path (the planner's leader, docs/planner.md "The car ahead"):
// when active, every strategy of the agent keeps, at every sample t, the gap it needs to stop
// behind the leader braking hard from its predicted state (a hard unary constraint,
// UnaryConstraints::leader):
//   s(t) + v(t) response + v(t)^2 / (2 own_decel) + gap <= s_l(t) + v_l(t)^2 / (2 leader_decel),
// s(t) = s + the strategy's driven distance, the leader predicted from (s_l, v_l) at accel a_l
// (<= 0: braking until it stops; the planner passes min(measured, 0)). A state that already
// breaks it by e0 > 0 needs only to close the deficit linearly within recover_time (the bound at
// t is e0 (1 - t / recover_time), never below 0). Inactive: no constraint (the paper's).
struct LeaderState {
  bool active = false;
  double s = 0.0, v = 0.0, a = 0.0;  // the leader's centre arc length on the agent's path [m], speed [m/s], accel [m/s^2]
  double gap = 0.0;            // centre distance kept at rest: half lengths + the bumper gap [m]
  double response = 0.0;       // the agent's response time [s]
  double own_decel = 4.0;      // the agent's braking assumed [m/s^2]
  double leader_decel = 6.0;   // the leader's hard braking [m/s^2]
  double recover_time = 0.0;   // [s]; 0: a broken gap makes every strategy infeasible
};

struct AgentState {
  double s = 0.0, d = 0.0, v = 0.0, a = 0.0;
  bool has_jerk = false;
  double j = 0.0;
  bool has_heading = false;
  double d1 = 0.0, d2 = 0.0;
  // With has_heading, the offset curves take the path knots at or beyond this arc length [m]
  // that are more than kKnotMinGap ahead (continuing a last plan: the knots it still had ahead,
  // +inf: none); without, the knots beyond max(5 m, 1 s of travel) ahead (offset_curve).
  double first_knot = -1e300;
  LeaderState leader{};  // a car ahead on the agent's path (inactive: none)
};
inline constexpr double kKnotMinGap = 0.5;  // [m]

enum class JerkStart : unsigned char { kHandback, kQuintic, kRamp };

struct AgentSpec {
  std::string name = "agent";
  Route route;
  Vehicle vehicle;
  SafetyZone zone;       // how this agent sizes every car's safety zone (its own caution)
  CostWeights weights;
  GridSpec grid;
  AgentState initial;
  double completion_margin = 5.0;  // the manoeuvre is complete this far past the turn's end [m]
  // Arc lengths of the path knots [m]; all 0: turn begin - 4 m, path centre, turn end + 4 m.
  std::array<double, kPathKnots> knot_s{{0.0, 0.0, 0.0}};
  double knot_relax = 10.0;  // distance after the last knot over which the offset returns to 0 [m]
  // Continuing a handed-over heading (AgentState::has_heading), the first offset blend is at least
  // as long as an offset curvature of blend_kappa [1/m] and blend_time [s] of travel need (the
  // knot moves ahead of the car); blend_kappa 0: the knots where they are.
  double blend_kappa = 0.0;
  double blend_time = 1.0;
  // A given initial jerk (AgentState::has_jerk) is handed back to each profile's own within
  // jerk_blend / 12 and the speed and acceleration that adds are taken back by jerk_blend [s]
  // (speed_at; may exceed the reach time).
  double jerk_blend = 3.0;
  // How a given initial jerk starts each profile: kHandback (above); kQuintic, the quintic from
  // (v, a, j) to its target at its reach time (speed_from); kRamp, the jerk ramps from the given
  // one to the profile's own over jerk_ramp [s] (speed_ramped). Measured in closed loop:
  // docs/planner.md (kRamp 0.1 s the best of them, none better than no jerk at all).
  JerkStart jerk_start = JerkStart::kHandback;
  double jerk_ramp = 0.1;
  // The vehicle's jerk and steering limits are hard constraints of this agent's strategies (a
  // strategy breaking one is infeasible), not only penalised as in the paper: the planner's ego,
  // whose every published plan must be drivable (gnep/planner/drivability.hpp).
  bool drivable_only = false;
};

struct HorizonSpec {
  double dt = 0.1;        // [s]
  double duration = 8.0;  // [s]; samples at t = 0, dt, ..., duration
};

struct ScenarioSpec {
  std::string name = "scenario";
  IntersectionSpec intersection;
  HorizonSpec horizon;
  std::vector<AgentSpec> agents;
};

// What a game's data is sized for (set once; set_states never exceeds it).
struct GameCapacity {
  int max_strategies = 256;  // per agent
  int max_steps = 201;       // samples per trajectory
};

}  // namespace gnep
