// The gnep planner: every cycle it re-samples the game from the current (map-matched) states of
// Ego and Opp, solves it warm-started from the previous equilibrium, and hands Ego's equilibrium
// trajectory to the controller (Opp's equilibrium strategy is kept as the prediction). With no
// feasible profile because every pair collides, it takes the strategy keeping the widest gap to
// Opp's constant-speed strategy ("evade"); when the failure is the model's (an agent has no
// strategy within its own limits) it keeps its last plan for up to kReuseFor, then brakes.
//
// Safety check (docs/sim.md): the equilibrium predicts what Opp would do at the equilibrium, and a
// human may not do it. Ego's strategy must also keep the footprints kCheckMargin apart, over the
// next kCheckHorizon, from each hypothesis on Opp: it keeps its speed and lane (the feasible grid
// strategy nearest to that); and, when Opp is slow and not braking (it may be waiting at its line)
// while Ego can still stop outside the zone, it starts at once (its farthest-reaching straight
// strategy). Ego's strategy must not come to rest in the conflict zone or at its edge either.
// Otherwise Ego takes its cheapest strategy (against the equilibrium Opp) that passes, or else the
// one keeping the widest footprint gap to every prediction (never a blind brake: inside the zone,
// stopping is what the human would hit).
//
// Every cycle starts a fresh plan from the measured state: the library's quartic speed ramps have
// a free initial jerk, so re-planning every 0.1 s keeps accelerating (the earlier quintic ramps
// needed a plan-persistence workaround here).

#pragma once

#include "gnep_sim/plan.hpp"
#include "gnep_sim/scenario.hpp"

#include <gnep/model/game.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace gnep_sim {

// The library solver the gnep planner uses: gnep's PSO (default) or exhaustive enumeration.
enum class GameSolverKind { kPso, kExhaustive };
GameSolverKind default_game_solver() noexcept;

class GnepPlanner final : public Planner {
 public:
  // Throws std::runtime_error when the scenario's game cannot be built (a setup error).
  // zone: the conflict zone on Ego's route (where it waits, where it must not come to rest).
  GnepPlanner(const SimScenario& sc, const ConflictIntervals& zone, GameSolverKind kind, std::uint64_t seed);
  ~GnepPlanner() override;
  const char* name() const noexcept override { return "gnep"; }
  PlanResult plan(const PlannerInput& in, Plan* plan) override;
  const gnep::GameModel& model() const noexcept { return *model_; }
  const gnep::GameData& data() const noexcept { return data_; }

 private:
  struct LibrarySolver;  // the library's solver (pimpl)
  void fill_plan(const gnep::GameData& g, int k_ego, int k_opp, const PlannerInput& in, Plan* plan) const;

  bool interaction_infeasible(const gnep::GameData& g) const noexcept;
  // Opp's strategy nearest to keeping its current speed on the lane centre.
  int constant_speed_strategy(const gnep::GameData& g, double v) const noexcept;
  // What Opp may do besides the equilibrium: keep its speed, and, when slow, start at once.
  struct Hypotheses {
    int k[2] = {-1, -1};
    int count = 0;
  };
  Hypotheses hypotheses(const gnep::GameData& g, const PlannerInput& in) const noexcept;
  // Opp's feasible strategy on the straightest path that gets farthest within kCheckHorizon.
  int goes_strategy(const gnep::GameData& g) const noexcept;
  // True when Ego's strategy comes to rest (below kRestSpeed, decelerating) with its front less
  // than kRestMargin before the conflict zone, or inside it, within the horizon.
  bool rests_in_zone(const gnep::GameData& g, int k_ego, double ego_s) const noexcept;
  // Smallest footprint gap [m] of Ego's strategy to every hypothesis over kCheckHorizon.
  double hypotheses_gap(const gnep::GameData& g, int k_ego, const Hypotheses& opp) const noexcept;
  // Smallest footprint gap [m] of two strategies over the first kCheckHorizon.
  double check_gap(const gnep::GameData& g, int k_ego, int k_opp) const noexcept;
  // The checked Ego strategy (k_ego if it passes), or -1 when none passes.
  int safety_check(const gnep::GameData& g, int k_ego, int k_opp, const Hypotheses& opp, double ego_s) const noexcept;

  std::shared_ptr<const gnep::GameModel> model_;  // shared by every planner of the same spec (per thread)
  gnep::GameData data_;                            // this planner's own
  GameSolverKind kind_;
  std::unique_ptr<LibrarySolver> solver_;
  static constexpr double kCheckMargin = 1.0;   // footprint gap to each Opp hypothesis [m]
  static constexpr double kCheckHorizon = 3.0;  // checked time ahead [s]; later, Opp can react
  static constexpr double kGoesBelow = 3.0;     // a slower Opp may start at once [m/s] ...
  static constexpr double kBrakingBelow = -0.3;  // ... unless it brakes harder than this [m/s^2]
  static constexpr double kWaitDecel = 3.0;     // Ego waits for it if it can stop so [m/s^2]
  static constexpr double kRestSpeed = 0.2;     // below this speed a car is waiting [m/s]
  static constexpr double kRestMargin = 0.5;    // Ego waits with its front this far before the zone [m]
  ConflictIntervals zone_;
  gnep::Vehicle ego_vehicle_;
  static constexpr double kReuseFor = 1.0;  // a failed cycle keeps the last plan this long [s]
  Plan last_;                                // the last equilibrium plan, times from its cycle
  double last_time_ = -1e9;                  // when last_ was made [s]
  gnep::Profile warm_{};
  bool have_warm_ = false;
  std::uint64_t seed_ = 1, cycle_ = 0;
  double deadline_ms_ = 0.0;
};

}  // namespace gnep_sim
