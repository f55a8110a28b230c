// What the planner reads each cycle (a world snapshot: the ego and the tracked objects, world
// frame) and what it writes (the ego's plan and a prediction of every relevant object, world
// frame, with a status and a reason). Plain data; a PlanResult is sized once by its model.
#pragma once

#include "gnep/solver/solver.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace gnep {

// What is known of a road user's intent (a turn indicator, a V2X message); kUnknown: every route
// its lane and heading allow is considered.
enum class Intent : std::uint8_t { kUnknown = 0, kLeft = 1, kStraight = 2, kRight = 3 };

struct WorldObject {
  std::int64_t id = 0;
  double x = 0.0, y = 0.0, yaw = 0.0;  // [m], [m], [rad]
  double v = 0.0, a = 0.0;             // [m/s], [m/s^2]
  Intent intent = Intent::kUnknown;
};

struct EgoPose {
  bool known = false;                  // false: no ego state (the planner answers ESTOP)
  double x = 0.0, y = 0.0, yaw = 0.0;  // [m], [m], [rad]
  double v = 0.0, a = 0.0;             // [m/s], [m/s^2]
};

struct WorldSnapshot {
  double time = 0.0;                   // monotonic time of the snapshot [s] (plan age, reuse)
  EgoPose ego;
  const WorldObject* objects = nullptr;  // the caller's array
  int num_objects = 0;
};

inline constexpr int kMaxPlanPoints = 256;

struct TrajectoryPoint {
  double t = 0.0;                      // [s] from the snapshot
  double x = 0.0, y = 0.0, yaw = 0.0;  // [m], [m], [rad]
  double v = 0.0, a = 0.0;             // [m/s], [m/s^2]
  double kappa = 0.0;                  // [1/m]
  double s = 0.0;                      // distance driven from t = 0 [m]
};

struct PlannedTrajectory {
  std::int64_t object_id = -1;         // -1: the ego
  int route = -1;                      // index into PlannerModel::routes() (-1: the ego's route)
  int strategy = -1;                   // grid strategy index (-1: a fallback trajectory)
  int num_points = 0;
  std::array<TrajectoryPoint, kMaxPlanPoints> points{};
};

// The first limit a plan breaks (kNone: drivable).
enum class DriveLimit : std::uint8_t {
  kNone = 0,
  kAccel = 1,      // a_lon > a_max
  kDecel = 2,      // a_lon < -d_max
  kLatAccel = 3,   // |v^2 kappa| > a_lat_max
  kJerkLon = 4,    // |da/dt| > j_lon_max
  kJerkLat = 5,    // |d(v^2 kappa)/dt| > j_lat_max
  kSteer = 6,      // |atan(wheelbase kappa)| > steer_max
  kSteerRate = 7,  // |d delta / dt| > steer_rate_max
  kBadSamples = 8, // non-finite values or times not increasing
};
const char* to_string(DriveLimit l) noexcept;  // gnep/planner/drivability.hpp

struct Drivability {
  DriveLimit limit = DriveLimit::kNone;  // the first limit broken, in sample order
  int sample = -1;                       // at which sample (of a difference: its later sample)
  double value = 0.0, bound = 0.0;       // what was measured there and its limit
  // The plan's peaks over all samples.
  double a_max = 0.0, a_min = 0.0, a_lat = 0.0, j_lon = 0.0, j_lat = 0.0, steer = 0.0, steer_rate = 0.0;
  bool drivable() const noexcept { return limit == DriveLimit::kNone; }
};

// What was published.
enum class PlanStatus : std::uint8_t {
  kEquilibrium = 0,   // Ego's equilibrium strategy passed the safety layer
  kChecked = 1,       // the safety layer replaced Ego's equilibrium strategy
  kEgoAlone = 2,      // no relevant road user: Ego's own optimum
  kEvade = 3,         // every profile collides in the model: the widest gap to the constant-speed hypothesis
  kReused = 4,        // the last plan (younger than SafetyOptions::reuse_for), shifted in time
  kFallbackStop = 5,  // minimum-risk manoeuvre: a jerk-limited stop before the conflict zone
  kFallbackClear = 6, // minimum-risk manoeuvre: the strategy clearing the zone with the widest gap
  kEstop = 7,         // no ego state: no plan
  kStopSign = 8,      // the stop sign's full stop: a planned jerk-limited stop with the front at the line
  kGiveWay = 9,       // giving way to a road user with the right of way: the stop with the front at the line
  kYield = 10,        // no strategy passed the safety layer: a planned jerk-limited stop before the first zone
};
inline constexpr int kNumPlanStatuses = 11;  // kEquilibrium .. kYield
const char* to_string(PlanStatus s) noexcept;

// Why (kNone for a normal cycle).
enum class PlanReason : std::uint8_t {
  kNone = 0,
  kNoEgoState = 1,        // the snapshot has no (finite) ego state
  kEgoOffRoute = 2,       // the ego is not on the lane of its route
  kModelRefused = 3,      // the game refused the states (Errc in PlanResult::state_error)
  kNoFeasibleProfile = 4, // the solver found no feasible profile: every pair collides and no evasion exists
  kUnsafe = 5,            // no strategy passed the safety layer
  kNoEgoStrategy = 6,     // no ego strategy within its own (and drivability) limits
  kDeadline = 7,          // the deadline came before the solver had a profile
  kNoOpponentStrategy = 8,// the opponent's model has no strategy within its limits (e.g. it arrives at
                          // its turn faster than the model can slow down for the curvature)
  kUndrivable = 9,        // the plan broke a vehicle limit (PlanResult::drivability): not published
  kLeaderGap = 10,        // no ego strategy keeps the gap to stop behind the car ahead (FollowOptions)
  kStopLine = 11,         // the stop sign's stop needs more than d_max: it ends past the line (StopSignOptions)
};

// The ego's stop sign (StopSignOptions): none on its arm, to stop at, or stopped at (or passed).
enum class StopSignState : std::uint8_t { kNone = 0, kApproaching = 1, kStopped = 2, kPassed = 3 };
const char* to_string(StopSignState s) noexcept;
const char* to_string(PlanReason r) noexcept;

// Giving way (GiveWayOptions): no road user with the right of way over the ego is in the way; one
// is, and the plan clears the zone ahead of it by the margin (a gap accepted); the game's plan was
// in the way and another strategy of the game takes the gap instead (kGapPlan); the ego waits for
// one at its stop line (the stop, or the usual plan until that stop must begin); or the ego is
// committed (past its line, or too late to stop before it).
enum class GiveWayState : std::uint8_t { kNone = 0, kGap = 1, kYield = 2, kCommitted = 3, kGapPlan = 4 };
const char* to_string(GiveWayState s) noexcept;

// One plan() call's time by step [ms] (monotonic clock; a step that did not run: 0). They add up to
// PlanResult::time_ms but for the few reads of the clock between them.
struct PlanStepTimes {
  double matching = 0.0;    // (1) the handover and map matching of Ego and the objects
  double hypotheses = 0.0;  // (2) every candidate's hypotheses (and their games' on-demand states)
  double game_states = 0.0; // (2) set_states of the played game (or Ego's alone)
  double solve = 0.0;       // (3) the solve (and the evasion where every pair collides)
  double safety = 0.0;      // (4) the safety layer
  double output = 0.0;      // (5)+(6) the fallback or the output, and the drivable gate
};

// The game's players: the ego (agent 0) and up to kMaxPlayers - 1 road users, most urgent first.
inline constexpr int kMaxPlayers = 4;

// The order of passage of the ego and a road user: whose centre reaches the middle of their
// conflict zone first, on the published plan and on the road user's prediction.
enum class PassageOrder : std::uint8_t {
  kUndecided = 0,      // no strategy this cycle, or neither reaches it within the horizon (or both had)
  kEgoFirst = 1,
  kRoadUserFirst = 2,  // the road user reaches it first, or the plan does not within the horizon
};
const char* to_string(PassageOrder o) noexcept;  // "undecided", "ego-first", "road-user-first"

// A road user played in the game (agent 1 + its index in PlanResult::players).
struct PlayedRoadUser {
  std::int64_t id = -1;
  int route = -1;      // index into PlannerModel::routes()
  int strategy = -1;   // its equilibrium strategy (its prediction: PlanResult::predictions[its index])
  PassageOrder order = PassageOrder::kUndecided;  // the order the plan chose against it
};

struct PlanResult {
  PlanStatus status = PlanStatus::kEstop;
  PlanReason reason = PlanReason::kNoEgoState;
  SolveStatus solve_status = SolveStatus::kInvalidInput;  // of this cycle's solve (if any)
  bool solved = false;                // a solve ran this cycle
  // The solver's equilibrium changed an order of passage the last deciding cycle chose, and best
  // responses from the last equilibrium found a certified one keeping every order: this one
  // (SelectionOptions::keep_order).
  bool order_kept = false;
  Errc state_error = Errc::kOk;
  double j_exact = 0.0;
  std::int64_t evaluations = 0;
  double time_ms = 0.0;               // the whole plan() call [ms]
  PlanStepTimes step_ms;              // ... by step
  // Map matching.
  bool ego_matched = false;
  double ego_s = 0.0, ego_d = 0.0;    // on the ego's route [m]
  bool continued = false;             // the plan starts from the last plan's command (ContinuityOptions)
  int objects_matched = 0;            // on at least one conflicting route, before its zone's exit
  int objects_ignored = 0;            // on no route or out of range (behind, past, too far in time)
  int objects_bad = 0;                // non-finite pose or speed
  int objects_over_capacity = 0;      // beyond PlannerSpec::max_objects (not looked at)
  int hypotheses = 0;                 // checked by the safety layer
  // The car ahead on the ego's path (FollowOptions; -1: none): its id, its centre's arc length on
  // the ego's path [m], its bumper gap to the ego (centre distance minus the half lengths) [m] and
  // speed [m/s]. Every strategy plan keeps the gap to stop behind it (LeaderState).
  std::int64_t leader_id = -1;
  double leader_s = 0.0, leader_gap = 0.0, leader_v = 0.0;
  // The stop sign on the ego's arm (StopSignOptions): its state, and the ego front's distance to
  // the stop line [m] (> 0: before it; 0 without a sign).
  StopSignState stop_sign = StopSignState::kNone;
  double stop_line_gap = 0.0;
  // Giving way (GiveWayOptions): the state, and the road user it is about (-1: none).
  GiveWayState give_way = GiveWayState::kNone;
  std::int64_t give_way_to = -1;
  std::int64_t opponent_id = -1;      // the most urgent road user played in the game (players[0]; -1: none)
  int opponent_route = -1;
  int ego_strategy = -1, opponent_strategy = -1;
  int equilibrium_strategy = -1;      // the ego's in the equilibrium (ego_strategy unless checked)
  int num_players = 0;                // road users played in the game (PlannerSpec::max_players - 1 at most)
  std::array<PlayedRoadUser, kMaxPlayers - 1> players{};
  bool checked = false;               // the safety layer replaced Ego's solved strategy
  double safety_gap = 0.0;            // smallest footprint gap of the plan to every hypothesis [m]
  // The played game's strategy passed the safety layer: check_margin to every hypothesis, not
  // resting or crawling in a zone (false: the widest gap was taken, or the stop of kYield).
  bool safety_passed = false;
  bool has_ego_plan = false;
  Drivability drivability;            // of the plan this cycle made (check_drivable)
  PlannedTrajectory ego;
  int num_predictions = 0;            // one per matched object: the players first (their equilibrium
                                      // strategies, in players' order), then the others, most relevant first
  std::vector<PlannedTrajectory> predictions;  // sized by PlannerModel::create_result()
};

}  // namespace gnep
