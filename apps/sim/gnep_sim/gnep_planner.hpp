// The gnep planner: every cycle it re-samples the game from the current (map-matched) states of
// Ego and Opp, solves it warm-started from the previous equilibrium, and hands Ego's equilibrium
// trajectory to the controller (Opp's equilibrium strategy is kept as the prediction). With no
// feasible profile because every pair collides, it takes the strategy keeping the widest gap to
// Opp's constant-speed strategy ("evade"); when the failure is the model's (an agent has no
// strategy within its own limits) it keeps its last plan for up to kReuseFor, then brakes.
//
// Safety check (docs/sim.md): the equilibrium predicts what Opp would do at the equilibrium, and a
// human may not do it. Ego's equilibrium strategy must also keep the footprints kCheckMargin
// apart, over the next kCheckHorizon, from Opp's constant-speed strategy (the feasible grid strategy nearest to "keeps its
// speed and lane"); otherwise Ego takes its cheapest strategy (against the equilibrium Opp) that
// does both, or else the one keeping the widest footprint gap to both predictions (never a blind
// brake: inside the zone, stopping is what the human would hit).
//
// Persistence: when the equilibrium keeps Ego's strategy, Ego keeps executing the plan it started
// (up to kPersist) instead of restarting the strategy's speed ramp from the current state every
// cycle, which would never let the ramp progress (the ramps start with zero jerk).
//
// Knot phases (a workaround, docs/sim.md): the game blends a strategy's lateral offset from the
// current offset to the next path knot, and a knot only 0.5-5 m ahead makes that blend so sharp
// that every strategy breaks the lateral-acceleration limit. The planner therefore holds, per
// agent, two copies of the knots (the route's, and the same shifted back by half their spacing)
// and plays the game whose knots are all either behind the car or at least kMinBlend ahead.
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
  GnepPlanner(const SimScenario& sc, GameSolverKind kind, std::uint64_t seed);
  ~GnepPlanner() override;
  const char* name() const noexcept override { return "gnep"; }
  PlanResult plan(const PlannerInput& in, Plan* plan) override;
  const gnep::IntersectionGame& game() const noexcept { return games_[2 * phase_[0] + phase_[1]]; }

 private:
  struct LibrarySolver;  // the library's solver (pimpl)
  void fill_plan(const gnep::IntersectionGame& g, int k_ego, int k_opp, const PlannerInput& in, Plan* plan) const;

  static constexpr double kMinBlend = 5.0;  // shortest blend to a knot ahead [m]
  int pick_phase(int agent, double s) const noexcept;
  bool interaction_infeasible(const gnep::IntersectionGame& g) const noexcept;
  // Opp's strategy nearest to keeping its current speed on the lane centre.
  int constant_speed_strategy(const gnep::IntersectionGame& g, double v) const noexcept;
  bool safe_against(const gnep::IntersectionGame& g, int k_ego, int k_opp) const noexcept;
  // Smallest footprint gap [m] of two strategies over the first kCheckHorizon.
  double check_gap(const gnep::IntersectionGame& g, int k_ego, int k_opp) const noexcept;
  // The checked Ego strategy (k_ego if it passes), or -1 when none passes.
  int safety_check(const gnep::IntersectionGame& g, int k_ego, int k_opp, int k_cv) const noexcept;
  gnep::IntersectionGame& current() noexcept { return games_[2 * phase_[0] + phase_[1]]; }

  gnep::IntersectionGame games_[4];  // [2 * ego phase + opp phase]
  int phase_[2] = {0, 0};
  GameSolverKind kind_;
  std::unique_ptr<LibrarySolver> solver_;
  static constexpr double kCheckMargin = 1.0;  // footprint gap to the constant-speed Opp [m]
  static constexpr double kCheckHorizon = 3.0;  // checked time ahead [s]; later, Opp can react
  static constexpr double kCheckMinSpeed = 0.5;  // a slower Opp waits: no check [m/s]
  static constexpr double kPersist = 2.0;        // longest execution of one plan [s]
  static constexpr double kPersistTolerance = 0.5;  // speed error that forces a fresh plan [m/s]
  int last_k_ = -1, last_phase_ = -1;
  static constexpr double kReuseFor = 1.0;  // a failed cycle keeps the last plan this long [s]
  Plan last_;                                // the last equilibrium plan, times from its cycle
  double last_time_ = -1e9;                  // when last_ was made [s]
  gnep::Profile warm_{};
  bool have_warm_ = false;
  std::uint64_t seed_ = 1, cycle_ = 0;
  double deadline_ms_ = 0.0;
};

}  // namespace gnep_sim
