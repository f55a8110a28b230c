// One planning cycle: map-match the ego and the others, pick the most critical conflicting road
// user, re-sample the (preallocated) game from the current states, warm-start the solve from the
// last cycle, and write the ego's plan and the opponent's predicted trajectory.
// create() allocates every game and the solver; plan() allocates nothing.
#pragma once

#include "map_matching.hpp"
#include "plan_solver.hpp"
#include "plan_types.hpp"
#include "snapshot.hpp"

#include <gnep/model/game.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gnep::lcmd {

struct PlannerOptions {
  IntersectionSpec map;                          // the paper's track by default
  Route ego_route{0, Manoeuvre::kLeft};          // arm 0 (north-east), turning left
  int ego_strategies = 50;                       // grid size per agent
  int opp_strategies = 50;
  HorizonSpec horizon;                           // 8 s at 0.1 s
  int solver_threads = 1;
  std::string solver = "pso";                    // pso | pso-paper | ibr | exhaustive
  MatchOptions match;
};

struct PlanOutcome {
  std::int16_t code = 0;             // planner_status_t code
  std::array<char, 192> message{};   // NUL-terminated detail
  bool has_ego_plan = false, has_prediction = false;
  PlanTrajectory ego_plan, prediction;
  double solve_ms = 0.0;
  double j_exact = 0.0;
  std::int64_t evaluations = 0;
  std::int64_t opponent_id = -1;
  int num_conflicting = 0;
  bool ego_matched = false;          // ego found on its lane (s, d below valid)
  double ego_s = 0.0, ego_d = 0.0;   // [m]
};

class Planner {
 public:
  static std::unique_ptr<Planner> create(const PlannerOptions& options, std::string* error);

  // in: a snapshot that passed decode_and_check and the input gate. deadline: when the solve must
  // have returned. Never allocates.
  void plan(const InputSnapshot& in, MonoClock::time_point deadline, PlanOutcome& out) noexcept;

  const PlannerOptions& options() const noexcept { return options_; }
  const Intersection& map() const noexcept { return map_; }
  const ReferencePath& ego_path() const noexcept { return ego_path_; }
  const std::vector<OpponentRoute>& routes() const noexcept { return routes_; }
  const char* solver_name() const noexcept { return solver_ ? solver_->name() : "none"; }

 private:
  Planner() = default;
  void fill(const GameData& game, int agent, int k, const InputSnapshot& in, std::int64_t id,
            PlanTrajectory& out) const noexcept;

  PlannerOptions options_;
  Intersection map_;
  ReferencePath ego_path_;
  std::vector<OpponentRoute> routes_;
  std::vector<GameModel> duels_;      // one two-agent model per opponent route
  std::vector<GameData> duel_data_;  // ... and its workspace
  GameModel solo_;                   // the ego alone
  GameData solo_data_;
  std::unique_ptr<DuelSolver> solver_;
  // Warm start: the last cycle's equilibrium, valid for the same opponent on the same route.
  bool have_last_ = false;
  Profile last_profile_{};
  std::int64_t last_opponent_ = -1;
  int last_route_ = -1;
};

}  // namespace gnep::lcmd
