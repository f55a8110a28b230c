// The gnep planner of the simulator: the library's receding-horizon planner (gnep/planner,
// docs/planner.md) — the same one gnep-lcmd runs on the car. This file only adapts: the sim's
// states become a WorldSnapshot (Ego's pose and every other car as a tracked object of unknown
// intent, its id its agent index), and
// the library's PlanResult becomes the sim's Plan (Ego's trajectory projected on its path, Opp's
// prediction) and a status string: the solve status (e.g. "certified"), "+checked" when the
// safety layer replaced Ego's strategy, "evade(...)", "reuse(...)", "fallback-stop(...)",
// "fallback-clear(...)", "ego-alone" (no road user left to play against).
#pragma once

#include "gnep_sim/plan.hpp"
#include "gnep_sim/scenario.hpp"

#include <gnep/planner/planner.hpp>

#include <cstdint>
#include <memory>

namespace gnep_sim {

// The library solver the gnep planner uses: gnep's PSO (default) or exhaustive enumeration.
enum class GameSolverKind { kPso, kExhaustive };
GameSolverKind default_game_solver() noexcept;

// The planner's spec for a scenario: its map, horizon, Ego (agent 0) and human model (agent 1: the
// model of every other car); room for every other car as an object;
// continuity: the library's default when null (gnep-sim --continuity); keep_order:
// gnep::SelectionOptions::keep_order (gnep-sim --keep-order).
gnep::PlannerSpec planner_spec(const SimScenario& sc, GameSolverKind kind,
                               const gnep::ContinuityOptions* continuity = nullptr, bool keep_order = false);

class GnepPlanner final : public Planner {
 public:
  // Throws std::runtime_error when the scenario's planner cannot be built (a setup error). seed: the
  // workspace's (gnep::drive_seed; the run loop passes RunOptions::seeding's).
  GnepPlanner(const SimScenario& sc, GameSolverKind kind, std::uint64_t seed,
              const gnep::ContinuityOptions* continuity = nullptr, bool keep_order = false);
  ~GnepPlanner() override;
  const char* name() const noexcept override { return "gnep"; }
  PlanResult plan(const PlannerInput& in, Plan* plan) override;
  const gnep::PlannerModel& model() const noexcept { return *model_; }
  const gnep::PlanResult& last_result() const noexcept { return result_; }
  // The snapshot of a sim cycle: agent j + 1 is objects[j] (room for kMaxOtherCars), id j + 1, of
  // unknown intent.
  static gnep::WorldSnapshot snapshot(const PlannerInput& in, gnep::WorldObject* objects) noexcept;

 private:
  std::shared_ptr<const gnep::PlannerModel> model_;
  gnep::PlannerWorkspace workspace_;
  gnep::PlanResult result_;
  double deadline_ms_ = 0.0;
};

}  // namespace gnep_sim
