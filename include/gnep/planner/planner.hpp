// The receding-horizon planner: what gnep-lcmd runs on the car and gnep-sim validates.
//
// PlannerModel (immutable, built once from a PlannerSpec: allocates): the map, the ego's route and
// vehicle, every route another road user may take (every manoeuvre from every other arm whose path
// meets the ego's, with its conflict zone), how a human is modelled, the solver and the policy's
// thresholds. PlannerWorkspace (sized once from a model): what each cycle overwrites (the games'
// states and samples, the solver's memory, the hypotheses, the warm start, the last plan).
// plan(model, workspace, snapshot, deadline, result) runs one cycle: never allocates, throws or
// prints. Its steps (docs/planner.md): map matching, game states, solve, safety layer, fallback,
// output. Unknown intent: every route a road user's lane and heading allow is a hypothesis the
// ego's plan must be safe against; the most relevant (road user, route) is the game's opponent.
#pragma once

#include "gnep/model/game.hpp"
#include "gnep/planner/world.hpp"
#include "gnep/solver/solver.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace gnep {

struct MatchOptions {
  double max_lateral = 1.6;     // |lateral offset| from a lane centre to match it [m]
  double max_heading = 0.7854;  // |heading error| to match [rad] (45 deg)
  double min_speed_ttc = 1.0;   // speed floor of time-to-conflict estimates [m/s]
  double max_ttc = 12.0;        // road users further away in time are ignored [s]
};

// The safety layer's thresholds (docs/sim.md gives the measurement behind each).
struct SafetyOptions {
  double check_margin = 1.0;    // footprint gap to every hypothesis [m]
  double check_horizon = 3.0;   // checked time ahead [s]; later, the human can react
  double goes_below = 3.0;      // a slower road user may start at once [m/s] ...
  double braking_below = -0.3;  // ... unless it brakes harder than this [m/s^2]
  // ... only while the ego can still stop before the first zone ahead, unless it is seen starting:
  // slower than goes_below and accelerating at least this much [m/s^2] (a start, not a hypothesis)
  double starting_above = 0.3;
  double wait_decel = 3.0;      // ... while the ego can still stop before the zone so [m/s^2]
  double rest_speed = 0.2;      // below this speed a car is waiting [m/s]
  double rest_margin = 0.5;     // the ego may rest with its front this far before a zone [m]
  double crawl_speed = 1.0;     // ... and is not in a zone at the end of the check slower than this [m/s]
  double zone_lat_margin = 0.3; // conflict zones: centre lines closer than the half widths + this each [m]
  double reuse_for = 1.0;       // a failed cycle re-publishes the last plan this long [s]
  // No strategy keeps check_margin to every hypothesis (or all rest in a zone): while the ego can
  // still stop with its front rest_margin before the first zone ahead (StopSignOptions' braking at
  // the comfort jerk, within d_max), the planned stop there once it must begin (PlanStatus::kYield),
  // not the strategy of widest gap (which may come to rest in the zone; docs/planner.md).
  bool yield = true;
};

// The minimum-risk manoeuvre's stop: jerk-limited, a comfortable profile first, the ego's full
// braking (VehicleLimits::d_max at stop_jerk_max) if only that stops before the zone.
struct FallbackOptions {
  double decel = 2.5;           // comfortable stop [m/s^2] (Autoware's emergency-stop default)
  double jerk = 1.5;            // [m/s^3]
  double jerk_max = 5.0;        // the hard stop's jerk [m/s^3]
  // A minimum-risk manoeuvre (stop or clear) is checked against emergency limits, not the comfort
  // ones: longitudinal and lateral jerk up to jerk_max, lateral acceleration up to lat_accel_max;
  // acceleration, braking, steering angle and steering rate stay the vehicle's (publish_limits).
  double lat_accel_max = 6.0;   // [m/s^2]
  double zone_margin = 0.5;     // the stop leaves the front this far before the zone [m]
};

// Continuity from plan to plan (docs/planner.md): each plan starts from the speed and
// acceleration the last published plan commands at this snapshot's time, not from the measured
// ones, while they agree within these tolerances (else from the measurement: re-anchoring). The
// position stays the measured one (map matching): a tracking error moves the plan's start but
// does not kink its speed or acceleration. Optionally also its jerk (handed back to each
// profile's own) and, along the lane, its lateral offset, heading and curvature and the knots it
// had ahead (AgentState::has_jerk, has_heading, first_knot; these re-anchor to the measured
// offset and the lane's heading beyond offset_tol / yaw_tol and below heading_min_speed): off by
// default, because gnep-sim's Monte Carlo measured them worse in paper case 1 (docs/planner.md).
struct ContinuityOptions {
  bool enabled = true;
  bool jerk = false;        // also the jerk (AgentState::has_jerk; how each profile takes it: AgentSpec::jerk_start)
  bool heading = false;     // also the heading and curvature (AgentState::has_heading)
  double speed_tol = 0.5;   // |v measured - v commanded| above which the plan re-anchors [m/s]
  double accel_tol = 0.8;   // |a measured - a commanded| above which the plan re-anchors [m/s^2]
  double yaw_tol = 0.15;    // |yaw measured - yaw commanded| above which the heading re-anchors [rad]
  double offset_tol = 0.3;  // |d measured - d commanded| above which the lateral offset re-anchors [m]
  double heading_min_speed = 1.5;  // below it the heading re-anchors (the lane's) [m/s]
  double max_age = 0.5;     // a last plan older than this is not continued [s]
};

// Which equilibrium, from cycle to cycle (docs/planner.md). keep_order: where the solver's
// equilibrium changes an order of passage the last deciding cycle chose (PlayedRoadUser::order),
// best responses from the last equilibrium (same road users, same routes) look for one that keeps
// more orders; it is taken when its exact deviation certifies it and the solver's selection rule
// does not rank it worse (PlanResult::order_kept). Off by default: gnep-sim measured fewer order
// flips with it but more Ego collisions (three-cars, 1000 draws: 3 against 1; docs/planner.md).
struct SelectionOptions {
  bool keep_order = false;
  int rounds = 8;  // rounds of best responses (each: every agent once) before giving up, >= 1
};

// The car ahead on the ego's own path (docs/planner.md "The car ahead"): the nearest tracked
// object on the ego's reference path ahead of it (its centre within max_lateral of the path and
// at most range ahead of the ego's, its heading within MatchOptions::max_heading of the path's;
// on the approach arm, in the junction or beyond, wherever the ego's path goes) is the leader
// (PlanResult::leader_id). Every ego strategy must keep, at every sample of the horizon, the gap
// it needs to stop behind the leader if the leader brakes at leader_decel from its predicted
// state (constant speed, or its measured braking, at most leader_decel), the ego braking at
// ego_decel after response: a hard unary constraint of the games (LeaderState), so the solver
// certifies equilibria among the strategies that keep it. None keeps it: the minimum-risk stop,
// reason leader-gap. A state already too close (a cut-in, a leader braking harder than
// predicted) need only close the deficit within recover_time.
struct FollowOptions {
  bool enabled = true;
  double max_lateral = 1.6;    // |lateral offset| of its centre from the ego's path [m]
  double range = 100.0;        // farther ahead (centre to centre along the path) is no leader [m]
  double gap = 2.0;            // bumper-to-bumper gap kept at rest [m]
  double response = 0.3;       // the ego's response time [s] (a cycle, the controller, the brakes)
  double ego_decel = 4.0;      // the ego's braking assumed [m/s^2] (<= its VehicleLimits::d_max)
  double leader_decel = 6.0;   // the leader's hard braking [m/s^2]
  double recover_time = 3.0;   // [s] (0: a state too close has no strategy: the minimum-risk stop)
};

// Stop signs (ArmSpec::stop, docs/planner.md "Stop signs"): arriving on an arm with a stop sign,
// the ego comes to a full stop with its front bumper at the stop line before it enters. Until it
// has stood still (below rest_speed for rest_time with its front within reach of the line), the
// line is a car at rest ahead of it: every ego strategy keeps the gap to stop there braking at
// decel after response (LeaderState, a hard unary constraint), the nearer of the line and a car
// ahead counts; none keeps it: the minimum-risk stop ends at the line (reason stop-line). Then
// the junction is played as without the sign. Past the line (a drive that starts inside the
// junction): no stop. The memory starts over with the workspace's (a new drive).
struct StopSignOptions {
  bool obey = true;
  double rest_speed = 0.1;  // at rest below [m/s]
  double rest_time = 0.5;   // a full stop: at rest this long [s]
  double reach = 2.0;       // the stop counts with the front at most this far before the line [m]
  double margin = 0.3;      // the front stops this far before the line at the latest [m]
  double decel = 2.5;       // the braking the stop is planned with [m/s^2]
  double response = 0.3;    // [s]
};

// Giving way (docs/planner.md "Giving way"): where the map's rules give a road user the right of
// way over the ego (Intersection::right_of_way, PlannerRoute::right_of_way), the ego's front does
// not pass its arm's stop line before that road user's rear has left their conflict zone, unless
// the plan's rear leaves the zone clear_margin before the road user's front can reach it (a gap
// accepted). Otherwise the plan is the stop at the line (StopSignOptions' braking, margin and
// response; PlanStatus::kGiveWay) once that braking must begin, and until then the usual plan.
// Past the line, or too late to stop before it even at d_max, the ego is committed: the usual plan.
// The road user's arrival is timed from its measured speed (at least min_speed) and acceleration
// (at least 0), its clearing from its measured speed. Without rules (the paper's junction): nothing.
struct GiveWayOptions {
  bool obey = true;
  double clear_margin = 1.5;  // [s]
  double min_speed = 0.5;     // [m/s]
  // Two routes leaving by one arm meet and stay together: their zone counts this long from where
  // it begins on each path [m] (then the car behind follows: FollowOptions).
  double merge_length = 8.0;
};

struct PlannerSpec {
  IntersectionSpec map;
  HorizonSpec horizon;
  AgentSpec ego;                // its route, vehicle, zone, weights, grid (initial: ignored)
  AgentSpec human;              // every other road user (route and initial: ignored)
  SolverOptions solver;
  MatchOptions match;
  SafetyOptions safety;
  FallbackOptions fallback;
  ContinuityOptions continuity;
  SelectionOptions selection;
  FollowOptions follow;
  StopSignOptions stop_sign;
  GiveWayOptions give_way;
  int max_objects = 64;         // objects looked at per snapshot (more: counted, not looked at)
  // Agents of the played game: the ego and up to max_players - 1 road users, the most urgent
  // distinct ones (docs/planner.md); 2 is the paper's duel. The others are still respected by the
  // safety layer's hypotheses. In [2, kMaxPlayers].
  int max_players = kMaxPlayers;
  double drivable_slack = 0.01; // relative slack of the drivability check (1 %: integrated profiles)
  // The share of the ego's jerk and steering-rate limits its strategies may use (the rest is the
  // tracking controller's: its corrections add to the plan's jerk); the published check keeps the
  // full limits.
  double plan_margin = 0.85;
};

// A route another road user may take, with its conflict zone against the ego's route.
struct PlannerRoute {
  Route route;
  ConflictZone zone;            // a_*: on the ego's path, b_*: on this route's path (half widths + margin)
  double ego_stop_limit = 0.0;  // ego centre arc length at which its front reaches the zone [m]
  double ego_zone_end = 0.0;    // ego centre arc length at which its rear has left the zone [m]
  // Who has the right of way by the map's rules: kFirst the ego, kSecond the road user on this
  // route (the ego gives way: GiveWayOptions), kNone no rule.
  RightOfWay right_of_way = RightOfWay::kNone;
  bool merge = false;           // the zone runs on to the paths' ends (both leave by one arm)
  double give_way_end = 0.0;    // ego_zone_end, a merge's zone counted GiveWayOptions::merge_length [m]
};

struct PlannerWorkspace;

// How a drive seeds the planner (what runs on the car is what was validated). The PSO's choice among
// several certified equilibria depends on its seed, so a drive planned with another seed is another
// drive: the car (gnep-lcmd) and gnep-sim's Monte Carlo both create a drive's workspace with
// drive_seed(), by default the car's seeding, so each Monte Carlo draw is planned exactly as the car
// plans it (the same plans for the same snapshots, tested over udpm).
//   kCar:    every drive seeded kCarSeed (gnep-lcmd; gnep-sim by default).
//   kPerRun: the run's own seed (gnep-sim --planner-seeding run: a different sample of the solver's
//            choices in every draw, for studies of the seed's influence; not what the car runs).
enum class DriveSeeding { kCar, kPerRun };
inline constexpr std::uint64_t kCarSeed = 1;
// The workspace seed of a drive; run_seed: the run's (gnep-sim's draw seed), used by kPerRun only.
std::uint64_t drive_seed(DriveSeeding seeding, std::uint64_t run_seed = 0) noexcept;
const char* to_string(DriveSeeding seeding) noexcept;  // "car", "run"
bool parse_drive_seeding(const char* name, DriveSeeding* out) noexcept;

class PlannerModel {
 public:
  static Expected<PlannerModel> create(const PlannerSpec& spec);
  PlannerModel(PlannerModel&&) noexcept;
  PlannerModel& operator=(PlannerModel&&) noexcept;
  ~PlannerModel();

  // A workspace for this model (allocates). seed: the solver's seeds are seed * 1000003 + cycle;
  // a drive's: drive_seed() (kCarSeed, the car's, by default).
  Expected<PlannerWorkspace> create_workspace(std::uint64_t seed = kCarSeed) const;
  // A result with room for a prediction of every object the model looks at (allocates).
  PlanResult create_result() const;

  const PlannerSpec& spec() const noexcept;
  const Intersection& map() const noexcept;
  const ReferencePath& ego_path() const noexcept;
  int num_routes() const noexcept;
  const PlannerRoute& route(int r) const noexcept;
  const ReferencePath& route_path(int r) const noexcept;
  // The game of route r (Ego and a human on route r), for diagnostics and benchmarks.
  const GameModel& route_game(int r) const noexcept;

  struct Impl;
  const Impl& impl() const noexcept { return *impl_; }

 private:
  PlannerModel() = default;
  std::unique_ptr<Impl> impl_;
};

struct PlannerWorkspace {
  struct Impl;
  PlannerWorkspace();
  PlannerWorkspace(PlannerWorkspace&&) noexcept;
  PlannerWorkspace& operator=(PlannerWorkspace&&) noexcept;
  ~PlannerWorkspace();
  // Heap bytes it holds: every route game's data, the solver's workspace, the candidates,
  // hypotheses and boxes (docs/embedded.md, "Footprint").
  std::size_t memory_bytes() const noexcept;
  // Route r's game data as the last plan() left it (its states, samples), for diagnostics and
  // benchmarks: the hypotheses of a road user not played.
  const GameData& route_data(int r) const noexcept;
  // The last plan()'s played game: its road users (PlanResult::num_players, when it got that far)
  // and the data of road user p < num_played() (agent 1; road user 0's also holds the ego's samples,
  // agent 0), a game of model.route_game(PlanResult::players[p].route).
  int num_played() const noexcept;
  const GameData& played_data(int p) const noexcept;
  std::unique_ptr<Impl> impl;
};

// One planning cycle. result must come from model.create_result(). Never allocates, throws or
// prints; every outcome is a status and a reason in result. A plan depends on the snapshot and on
// the workspace's memory of the last cycles (the handover, the re-published plan, the warm start,
// the orders of passage, the solver's seeds: seed * 1000003 + cycle). That memory starts over,
// as in a new workspace, at the first snapshot, when the time goes back, and after a gap of more
// than memory_horizon(spec) since the last snapshot: the same snapshots give the same plans
// whatever the workspace planned before (gnep-lcmd between drives, gnep-sim's fresh planner per run).
void plan(const PlannerModel& model, PlannerWorkspace& workspace, const WorldSnapshot& snapshot,
          Clock::time_point deadline, PlanResult* result) noexcept;

// The longest a workspace remembers across a gap between snapshots [s]: the larger of
// SafetyOptions::reuse_for and ContinuityOptions::max_age.
double memory_horizon(const PlannerSpec& spec) noexcept;

// The limits a published plan is checked against (check_drivable, sample by sample): the ego's
// vehicle limits; a minimum-risk manoeuvre (PlanStatus::kFallbackStop, kFallbackClear) against
// the emergency limits of FallbackOptions (jerk_max, lat_accel_max, where larger), as when the
// comfort jerk cannot stop the car before the zone. plan() never publishes a plan that fails this
// check, and gnep-lcmd checks again before it publishes.
Vehicle publish_limits(const PlannerSpec& spec, PlanStatus status) noexcept;
Drivability check_published(const PlannerModel& model, const PlanResult& result) noexcept;
// The same check of a trajectory published with status (e.g. one received over LCM: a FALLBACK
// as kFallbackStop).
Drivability check_published(const PlannerSpec& spec, PlanStatus status, const PlannedTrajectory& plan) noexcept;

// The minimum-risk stop: a jerk-limited stop from the ego's (v, a) at deceleration decel [m/s^2]
// and jerk [m/s^3] (easing out to a = 0 at rest), points every dt [s]; along path at offset d0 from
// arc length s0 when path is not null, else straight ahead from the ego's pose. Returns the
// distance it drives [m]. points (room for capacity, kMaxPlanPoints suffice) may be null.
double jerk_limited_stop(const ReferencePath* path, const EgoPose& ego, double s0, double d0, double decel,
                         double jerk, double dt, TrajectoryPoint* points, int capacity, int* num_points) noexcept;

// The strategy grids gnep-sim validates (docs/sim.md), both with a stop (target speed 0: the ego
// can wait at its line instead of creeping into the zone): n = 72, the Monte Carlo's (3 paths x 8
// speeds x 3 reach times), and n = 240, the paper experiments' (5 x 12 x 4). Any other n:
// paper_grid(n), which has no stop and is not what gnep-sim validates.
inline constexpr int kValidatedGrid = 72, kPaperExperimentGrid = 240;
// The ego's time weight gnep-sim validates and gnep-lcmd runs (docs/sim.md: with the default 1 an
// unhindered ego turned far slower than the paper's car).
inline constexpr double kValidatedEgoTimeWeight = 2.5;
GridSpec planner_grid(int n);

// How the planner models a human driver (docs/sim.md): it corners up to 8 m/s^2, about the tyres'
// limit (a model stricter than the human leaves the game without any feasible profile whenever the
// human enters the turn fast: gnep-sim's human reaches 6.9 m/s^2 on the clothoid turns of paper
// case 1) and is not expected to brake harder than 4 m/s^2 for the ego. gnep-sim and gnep-lcmd both.
inline constexpr double kHumanLatAccel = 8.0;  // [m/s^2]
inline constexpr double kHumanDecel = 4.0;     // [m/s^2]
AgentSpec human_model(const AgentSpec& base);

// The planner of a two-agent game scenario, as gnep-sim validates it and gnep-lcmd runs it: its
// map and horizon, agent 0 the ego, agent 1 every other road user through human_model (its
// a_lat_max and d_max are the library's model of a human, whatever the scenario gave), one solver
// thread; the other options their defaults. Errc::kInvalidArgument unless it has two agents.
Expected<PlannerSpec> planner_spec(const ScenarioSpec& scenario);

}  // namespace gnep
