// One planning cycle of the daemon: the library's planner (gnep/planner, docs/planner.md), the
// same one gnep-sim validates. This file only adapts: a checked object list becomes a
// WorldSnapshot (every object of unknown intent), the library's PlanResult becomes the published
// trajectory (NORMAL, or FALLBACK for the planner's minimum-risk manoeuvre), a prediction of every
// matched road user (the game's opponent first), and a planner_status_t code with its message.
// create() allocates the model, its workspace and result; plan() allocates nothing.
#pragma once

#include "plan_types.hpp"
#include "snapshot.hpp"

#include <gnep/planner/planner.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace gnep::lcmd {

struct PlannerOptions {
  IntersectionSpec map;                          // the paper's track by default
  Route ego_route{0, Manoeuvre::kLeft};          // arm 0 (north-east), turning left
  // Grid size per agent: 72 (default) and 240 are gnep-sim's validated grids (gnep::planner_grid),
  // any other n the paper's grid of n strategies (no stop; not validated in closed loop).
  int ego_strategies = kValidatedGrid;
  int opp_strategies = kValidatedGrid;
  HorizonSpec horizon;                           // 8 s at 0.1 s
  int solver_threads = 1;
  std::string solver = "pso";                    // pso | pso-paper | ibr | exhaustive
  int max_players = kMaxPlayers;                 // the ego and up to max_players - 1 road users in the game
  MatchOptions match;
  FallbackOptions fallback;                      // the minimum-risk stop (the daemon sets it from --stop-*)
  Vehicle ego_vehicle;                           // the ego's size and limits (the Zoe; --wheelbase, --*-max)
};

// The library planner's spec for these options: the paper's Zoe as the ego (with gnep-sim's time
// weight), the library's human model for every other road user. false with a reason on bad options.
bool planner_spec(const PlannerOptions& options, PlannerSpec* spec, std::string* error);

struct PlanOutcome {
  std::int16_t code = 0;             // planner_status_t code
  std::array<char, 320> message{};   // NUL-terminated detail
  bool has_ego_plan = false, has_prediction = false;
  PlanTrajectory ego_plan, prediction;  // ego_plan.type: TYPE_NORMAL or TYPE_FALLBACK; prediction: the first
  int num_predictions = 0;           // one per matched road user, most relevant first (Planner::prediction)
  double solve_ms = 0.0;             // the planning cycle [ms]
  double j_exact = 0.0;
  std::int64_t evaluations = 0;
  std::int64_t opponent_id = -1;
  int num_conflicting = 0;           // objects on a route conflicting with the ego's, before its zone
  bool ego_matched = false;          // ego found on its lane (s, d below valid)
  double ego_s = 0.0, ego_d = 0.0;   // [m]
};

class Planner {
 public:
  static std::unique_ptr<Planner> create(const PlannerOptions& options, std::string* error);
  // With a spec of the caller's (e.g. a gnep-sim scenario's: the proof that car = simulator);
  // seed: the workspace's (solver seeds seed * 1000003 + cycle); the car's, gnep::drive_seed(kCar), as
  // gnep-sim's Monte Carlo seeds every draw by default (gnep::DriveSeeding).
  static std::unique_ptr<Planner> create(const PlannerSpec& spec, const std::string& solver_name, std::string* error,
                                         std::uint64_t seed = gnep::drive_seed(gnep::DriveSeeding::kCar));

  // in: a snapshot that passed decode_and_check and the input gate. deadline: when the solve must
  // have returned. Never allocates.
  void plan(const InputSnapshot& in, MonoClock::time_point deadline, PlanOutcome& out) noexcept;
  // What plan() publishes of a library result r for the snapshot in: its code, message, ego
  // trajectory and first prediction. A plan that breaks the ego's limits (gnep::check_published)
  // is refused: ERR_PLANNER naming the limit, no trajectory. Never allocates.
  void publish(const gnep::PlanResult& r, const InputSnapshot& in, PlanOutcome& out) const noexcept;
  // Prediction q < out.num_predictions of the last plan() on in, as published (TYPE_NORMAL): the
  // game opponent's equilibrium trajectory first, then every other matched road user's
  // constant-speed trajectory along its most relevant route. Never allocates.
  void prediction(int q, const InputSnapshot& in, PlanTrajectory& out) const noexcept;
  static void prediction(const gnep::PlanResult& r, int q, const InputSnapshot& in, PlanTrajectory& out) noexcept;

  const PlannerModel& model() const noexcept { return *model_; }
  const ReferencePath& ego_path() const noexcept { return model_->ego_path(); }
  int num_routes() const noexcept { return model_->num_routes(); }
  const char* solver_name() const noexcept { return solver_name_.c_str(); }
  const gnep::PlanResult& last_result() const noexcept { return result_; }

 private:
  Planner() = default;
  std::unique_ptr<PlannerModel> model_;
  PlannerWorkspace workspace_;
  gnep::PlanResult result_;
  std::array<WorldObject, kMaxObjectsHard> objects_{};
  std::string solver_name_;
  bool have_epoch_ = false;
  std::int64_t epoch_utime_ = 0, last_utime_ = 0;  // the drive's first list's utime, the last list's [us]
};

}  // namespace gnep::lcmd
