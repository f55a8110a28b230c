// The planner's internals: the model's and the workspace's storage, and the steps of one cycle
// (each in its own file: continuity.cpp, matching.cpp, solve.cpp, safety.cpp, passage.cpp, fallback.cpp;
// plan.cpp runs them in order).
#pragma once

#include "gnep/model/composite_game.hpp"
#include "gnep/planner/planner.hpp"

#include <array>
#include <vector>

namespace gnep::planner_detail {

// One (object, route) pair that map matching kept: the object may be driving this route.
struct Candidate {
  int object = -1;       // index into the snapshot's objects
  int route = -1;        // index into the model's routes
  double s = 0.0, d = 0.0;  // on the route's path [m]
  double ttc = 0.0;      // time to the route's conflict zone [s]
  bool best_of_object = false;  // the object's most relevant route (its prediction)
};

// A trajectory the road user may drive besides the equilibrium: footprints over the check horizon.
struct Hypothesis {
  int candidate = -1;
  int first_box = 0;     // into Workspace::boxes, check_steps of them
};

// One route's game: its model (the PlannerModel's) and its per-cycle data (the workspace's).
struct GameRef {
  const GameModel* model = nullptr;
  GameData* data = nullptr;
  int num_agents() const noexcept { return model->num_agents(); }
  int num_strategies(int i) const noexcept { return model->num_strategies(i); }
  int num_steps() const noexcept { return model->num_steps(); }
  const StrategyGrid& grid(int i) const noexcept { return model->grid(i); }
  // Each read first samples the strategy's unary values when its game was set on demand (a
  // hypothesis game: set_road_user_states); a no-op check otherwise.
  bool unary_feasible(int i, int k) const noexcept { return ready(i, k).unary_feasible(i, k); }
  double unary_cost(int i, int k) const noexcept { return ready(i, k).unary_cost(i, k); }
  TrajectoryView trajectory(int i, int k) const noexcept { return ready(i, k).trajectory(i, k); }
  OrientedBox footprint(int i, int k, int step) const noexcept { return gnep::footprint(*model, ready(i, k), i, k, step); }
  bool pair_costs(int i, int j, int ki, int kj, double* ci, double* cj) const noexcept {
    return gnep::pair_costs(*model, *data, i, j, ki, kj, ci, cj);
  }
  const GameData& ready(int i, int k) const noexcept {
    gnep::sample_unary(*model, *data, i, k);
    return *data;
  }
  Errc set_states(const AgentState* states, int count) const noexcept { return gnep::set_states(*model, *data, states, count); }
  // Every agent sampled in full, side by side on runner's two threads (the played game).
  Errc set_states(const AgentState* states, int count, const ChunkRunner& runner) const noexcept {
    return gnep::set_states(*model, *data, states, count, nullptr, &runner);
  }
  // Only the road user (agent 1), each strategy sampled when first read: what a hypothesis game
  // reads (its feasibility, progress and a few trajectories).
  Errc set_road_user_states(const AgentState* states, int count) const noexcept {
    const Sampling levels[2] = {Sampling::kNone, Sampling::kOnDemand};
    return count == 2 ? gnep::set_states(*model, *data, states, count, levels) : Errc::kInvalidArgument;
  }
};

// The played game of a cycle: the ego (agent 0) and n road users (agents 1..n), most urgent first.
// Road user p is agent 1 of game[p], whose data is the workspace's player slot p (so that two road
// users on one route each have their own); the ego's samples are game[0]'s agent 0.
struct Played {
  int n = 0;
  std::array<int, kMaxPlayers - 1> candidate{};
  std::array<GameRef, kMaxPlayers - 1> game{};
  CompositeGame composite;  // the game the solver plays (GameRef's games' agents)
  const GameRef& ego() const noexcept { return game[0]; }
};

// The orders of passage of the last cycle that chose strategies (PlayedRoadUser::order), by
// road user id: what the next cycles keep where they can (passage.cpp).
struct PassageMemory {
  int n = 0;
  std::array<std::int64_t, kMaxPlayers - 1> id{};
  std::array<PassageOrder, kMaxPlayers - 1> order{};
  PassageOrder of(std::int64_t road_user) const noexcept {
    for (int p = 0; p < n; ++p)
      if (id[static_cast<std::size_t>(p)] == road_user) return order[static_cast<std::size_t>(p)];
    return PassageOrder::kUndecided;
  }
};

}  // namespace gnep::planner_detail

namespace gnep {

struct PlannerModel::Impl {
  PlannerSpec spec;
  Intersection map;
  ReferencePath ego_path;
  std::vector<PlannerRoute> routes;
  std::vector<ReferencePath> paths;
  // The games' models: one two-agent game (ego, human on the route) per route, and the ego alone.
  std::vector<GameModel> duels;
  GameModel solo;
  int check_steps = 0;   // samples within SafetyOptions::check_horizon
  double stop_line_s = -1.0;  // the ego arm's stop line on the ego's path [m] (< 0: no stop sign, or not obeyed)
  double line_s = 0.0;        // the ego arm's stop line on the ego's path [m] (a give-way's too)
  bool gives_way = false;     // some road user may have the right of way over the ego (GiveWayOptions)
};

struct PlannerWorkspace::Impl {
  std::vector<GameData> duels;  // per-cycle states and samples of each route's game (hypotheses)
  GameData solo;
  std::vector<GameData> players;  // the played road users' games' data (PlannerSpec::max_players - 1 slots)
  // The played game's solver by its number of agents (2..max_players; one sized for each).
  std::array<std::unique_ptr<CompositeSolver>, kMaxPlayers + 1> solvers;
  // ... and the best-response solvers that look for an equilibrium keeping the orders of passage
  // (SelectionOptions::keep_order; null when off).
  std::array<std::unique_ptr<CompositeSolver>, kMaxPlayers + 1> order_keepers;
  planner_detail::Played played;
  std::vector<planner_detail::Candidate> candidates;
  int num_candidates = 0;
  std::vector<planner_detail::Hypothesis> hypotheses;
  int num_hypotheses = 0;
  std::vector<OrientedBox> boxes;
  // Ego centre arc length from which it can no longer stop before every zone ahead: the first
  // candidate zone's stop limit [m] (the goes hypothesis holds only before it).
  double first_stop_limit = 1e300;
  // Warm start: the last equilibrium, for the same road users on the same routes (in any order).
  Profile warm{};
  bool have_warm = false;
  int warm_n = 0;
  std::array<std::int64_t, kMaxPlayers - 1> warm_id{};
  std::array<int, kMaxPlayers - 1> warm_route{};
  planner_detail::PassageMemory orders;  // the last decided cycle's orders of passage
  LeaderState leader;  // this cycle's car ahead on the ego's path (inactive: none; leader.cpp)
  // The stop sign (stop_sign.cpp): the ego has made its full stop (or passed the line), and since
  // when it is at rest before the line [s] (-1: not).
  bool stop_done = false;
  double rest_since = -1.0;
  bool give_way_stop = false;  // the last cycle published the give-way stop at the line (give_way.cpp)
  bool yield_stop = false;     // the last cycle published the safety layer's stop before the zone (safety.cpp)
  // The last published strategy plan (re-published for up to reuse_for on a failed cycle).
  PlannedTrajectory last;
  bool have_last = false;
  double last_time = -1e300;
  // The lateral offset curve of the last published strategy plan (its heading and curvature are
  // handed over along the lane: ContinuityOptions::heading), and the one of the plan being made.
  OffsetCurve last_curve{}, plan_curve{};
  std::uint64_t seed = 1, cycle = 0;  // cycle: since the memory last started over (plan())
  bool have_cycle = false;            // a snapshot was planned since the workspace was made
  double last_cycle_time = 0.0;       // its time [s]
};

namespace planner_detail {

// The plans the next one continues (ContinuityOptions; kept as the last plan) and giving way
// judges: the strategy plans and the safety layer's stop before the zone.
inline bool continued_plan(PlanStatus s) noexcept {
  return s == PlanStatus::kEquilibrium || s == PlanStatus::kChecked || s == PlanStatus::kEgoAlone ||
         s == PlanStatus::kEvade || s == PlanStatus::kYield;
}

// What a plan starts from (ContinuityOptions): the last published plan's command at this
// snapshot's time when it agrees with the measurement, else the measurement (re-anchoring).
struct Handover {
  EgoPose ego;             // the measured pose with the commanded speed and acceleration
  bool continued = false;  // speed and acceleration from the last plan
  bool jerk = false;       // ... and its jerk (the slope of its acceleration samples) [m/s^3]
  bool heading = false;    // ... and its lateral offset's slope and curvature along the lane
  double j = 0.0;
};
Handover handover(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const WorldSnapshot& snap) noexcept;
// The ego's game state at (s, d) on its path from the handover (continuity.cpp gives the rules).
AgentState ego_state(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const Handover& h, double s,
                     double d) noexcept;

// Map matching: the ego on its route (false: off its lane), and every object on every route its
// lane and heading allow (counts in result).
bool match_ego(const PlannerModel::Impl& m, const EgoPose& ego, double* s, double* d) noexcept;
void match_objects(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap, double ego_s,
                   PlanResult* result) noexcept;

// The car ahead on the ego's path (leader.cpp): the nearest object on it ahead of ego_s
// (FollowOptions) as the ego's LeaderState (inactive: none, or follow off), written to r.
LeaderState find_leader(const PlannerModel::Impl& m, const WorldSnapshot& snap, double ego_s, PlanResult* r) noexcept;
// Why agent 0 (the ego) of g has no feasible strategy: kLeaderGap when one is within every limit
// but the leader's gap, else kNoEgoStrategy.
PlanReason no_strategy_reason(const GameRef& g, const LeaderState& l) noexcept;
// The arc length at or before which the ego's centre must stop behind the leader braking hard [m]
// (1e300: no leader).
double leader_stop_limit(const LeaderState& l) noexcept;
// A planned jerk-limited stop along path from (v, a) (a > 0 ramps down at jerk): as the
// minimum-risk stop's integrator (jerk_limited_stop), writes out when not null; the distance [m].
double planned_stop(const ReferencePath* path, double s0, double d0, const EgoPose& ego, double decel, double jerk,
                    double dt, PlannedTrajectory* out) noexcept;
// The stop sign on the ego's arm (stop_sign.cpp, StopSignOptions): updates the workspace's memory
// of the ego's full stop (r->stop_sign, r->stop_line_gap); measured_v: the measured speed [m/s].
void stop_sign_state(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, double time, double ego_s,
                     double measured_v, PlanResult* r) noexcept;
// While the stop is to be made: when braking at StopSignOptions::decel must begin (or has), the
// plan is the stop with its front at the line (status kStopSign; true), or behind the car ahead
// where that one would stop first (LeaderState; too close to it: false, its rule decides). Before
// that: false, planned as usual (behind a car ahead by its rule). From the measured (v, a): the stop
// plans are not the continuity's last plan (each one continues the one before by construction).
bool stop_at_line(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const EgoPose& ego, double ego_s,
                  double ego_d, PlanResult* r) noexcept;

// A planned stop with the ego's front margin before its line at line_s [m] (StopSignOptions'
// braking), or behind the car ahead where that one would stop first. kNotYet: braking at decel
// from the next cycle on still ends before the line (not asked once the stop is under_way: it
// goes on with the braking it began), or at rest short of it (roll up); kTooLate:
// even d_max ends past it (with late_stop the d_max stop is planned, else nothing); kPlanned: in
// r->ego. Too close to a car ahead to stop at the line: kTooLate, nothing planned (its rule decides).
enum class LineStop : std::uint8_t { kNotYet, kPlanned, kTooLate };
// How stop_before plans: late_stop (too late: the d_max stop anyway), under_way (begun: no kNotYet
// for braking later), roll_up (at rest short of the stop: kNotYet, roll up to it).
struct StopMode {
  bool late_stop = false;
  bool under_way = false;
  bool roll_up = true;
};
// The same stop with the ego's centre at stop_s [m] at the latest (what stop_before_line plans
// with stop_s = line_s - margin - half the ego's length).
LineStop stop_before(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const EgoPose& ego, double ego_s,
                     double ego_d, double stop_s, StopMode mode, PlanResult* r) noexcept;
LineStop stop_before_line(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const EgoPose& ego, double ego_s,
                          double ego_d, double line_s, bool late_stop, bool under_way, PlanResult* r) noexcept;
// Giving way (give_way.cpp, GiveWayOptions) on the cycle's strategy plan in r->ego: r->give_way
// and give_way_to set, and where the ego must wait, the plan replaced by the stop at its line
// (status kGiveWay); a cycle that re-uses or falls back while that stop is under way goes on with
// the stop. From the measured (v, a), as the stop sign's stop.
// What the cycle's strategy plan was chosen from (null played: nothing to choose from).
struct EgoChoice {
  const Played* played = nullptr;
  const int* k_players = nullptr;  // the played road users' equilibrium strategies
  AgentState ego{};                // the ego's game state
};
// ... where the plan is in the way but a strategy of the played game takes a gap (its rear leaves
// every such zone clear_margin before that road user can arrive, feasible against the played
// strategies, passing the safety layer's hypotheses): the cheapest such one (status kChecked).
void give_way(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap,
              const EgoPose& measured, const EgoChoice& choice, PlanResult* r) noexcept;
// The ego's offset curve of strategy k (agent 0 of g) from its state (what the game sampled it from).
OffsetCurve ego_curve(const GameRef& g, int k, const AgentState& ego) noexcept;

// The safety layer (safety.cpp).
int constant_speed_strategy(const GameRef& g, double v) noexcept;
int goes_strategy(const GameRef& g, int check_steps) noexcept;
// Adds the hypotheses of candidate c, whose route's game holds its state.
void add_hypotheses(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const GameRef& g, int c,
                    const WorldObject& o, double ego_s, double ego_v) noexcept;
// Smallest footprint gap [m] of Ego's strategy k (in game g) to every hypothesis.
double hypotheses_gap(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const GameRef& g,
                      int k) noexcept;
// Smallest footprint gap [m] over check_steps of Ego's strategy k_ego (agent 0 of ego) and road
// user strategy k_opp (agent 1 of opp).
double pair_gap(const GameRef& ego, int k_ego, const GameRef& opp, int k_opp, int check_steps) noexcept;
// ... and to every played road user's strategy k_players[p] (p < played.n; k < 0: skipped).
double players_gap(const Played& played, int k_ego, const int* k_players, int check_steps) noexcept;
// True when Ego's strategy comes to rest in (or at the edge of) the zone of a candidate's route.
bool rests_in_zone(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const GameRef& g, int k,
                   double ego_s) noexcept;
// The checked Ego strategy (the ego's feasible strategies are drivable: AgentSpec::drivable_only):
// k_ego if it passes; else the cheapest that passes (feasible against every played road user's
// strategy k_players[p], costed with the composite game); else the one with the widest gap to
// every prediction; -1: no feasible strategy.
// *passed: the returned strategy keeps the margin and does not rest in a zone (not the widest).
int safety_check(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const Played& played, int k_ego,
                 const int* k_players, double ego_s, double* gap, bool* passed) noexcept;
// Smallest footprint gap [m] of a published plan (at rest after its last point) to every hypothesis.
double plan_hypotheses_gap(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w,
                           const PlannedTrajectory& plan) noexcept;
// Where no strategy passed the safety layer (SafetyOptions::yield): while even the hardest planned
// stop keeps the front out of the first conflict zone ahead, the planned jerk-limited stop with the
// front rest_margin before it (stop_before: from ego, the handover's pose and commanded (v, a),
// once braking must begin, going on once under_way) replaces the cycle's plan in r (status kYield,
// reason kUnsafe; true). Else false, r unchanged.
bool yield_before_zone(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const EgoPose& ego,
                       bool under_way, PlanResult* r) noexcept;
// Of two candidates for the widest gap when nothing passes: true when (rests, gap) beats the best
// so far (best < 0: none yet); one not resting in a zone first, then the wider gap.
inline bool wider_choice(bool rests, double gap, int best, bool best_rests, double best_gap) noexcept {
  return best < 0 || (best_rests && !rests) || (best_rests == rests && gap > best_gap);
}

// Time [s] at which a sampled trajectory's driven distance first reaches `distance` [m] (1e300:
// not within it; passage.cpp).
double time_to_reach(const TrajectoryView& tv, double distance) noexcept;
// The order of passage (passage.cpp) of the ego's strategy k_ego (agent 0 of ego, from arc length
// ego_s) and the road user's strategy k (agent 1 of opp, from arc length s on route `route`).
PassageOrder passage_order(const PlannerModel::Impl& m, const GameRef& ego, int k_ego, double ego_s, const GameRef& opp,
                           int route, double s, int k) noexcept;
// Played road users (k_players[p] >= 0) whose order against Ego's strategy k_ego is decided and
// differs from the one PassageMemory remembers for them (decided).
int order_changes(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const WorldSnapshot& snap,
                  const Played& played, int k_ego, const int* k_players, double ego_s) noexcept;

// The solve (solve.cpp). Agent i of g has a strategy within its own limits (the ego's: drivable).
bool has_feasible_strategy(const CompositeGame& g, int i) noexcept;
// The played game's equilibrium (k_ego, k_players; status kEquilibrium or kEvade), warm-started
// from the last one against the same road users on the same routes, the orders of passage kept
// (SelectionOptions::keep_order); false (and the fallback done: fail) when there is no profile.
bool solve_game(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap, const Played& pl,
                double ego_s, std::uint64_t seed, Clock::time_point deadline, int* k_ego, int* k_players,
                PlanStatus* status, PlanResult* r) noexcept;
// A failed cycle (plan.cpp): the last plan while younger than reuse_for (may_reuse: a model
// failure only), else the minimum-risk manoeuvre; reason `why`.
void fail(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const GameRef* g, double now, const EgoPose& ego,
          bool may_reuse, PlanReason why, PlanResult* r) noexcept;

// The fallback (fallback.cpp): the minimum-risk manoeuvre.
void minimum_risk(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const GameRef* g, double ego_s,
                  double ego_d, const EgoPose& ego, bool ego_matched, PlanResult* result) noexcept;

// Output: strategy k of agent i of game g as a world-frame trajectory.
void write_trajectory(const GameRef& g, int agent, int k, std::int64_t id, int route,
                      PlannedTrajectory* out) noexcept;

}  // namespace planner_detail
}  // namespace gnep
