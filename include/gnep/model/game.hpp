// The intersection game: an immutable GameModel (built once) and a GameData workspace per user of
// it (sized once), and the per-cycle steps as free functions on (model, data). One cycle:
//   GameModel model = GameModel::create(spec).value();   // setup: validates, allocates
//   GameData data = model.create_data();                  // setup: allocates
//   set_states(model, data, states, n);                   // each cycle: re-samples, no allocation
//   solver.solve(model, data, request);                   // each cycle: no allocation
// The layers: docs/architecture.md.
#pragma once

#include "gnep/geometry/ellipse.hpp"
#include "gnep/model/game_data.hpp"
#include "gnep/model/game_model.hpp"

namespace gnep {

// Re-samples every strategy from new agent states (one planning cycle): each strategy's unary
// cost, terms, constraints and feasibility now; its trajectory, safety ellipses and broad-phase
// boxes on first read (the values a full sampling writes, bit for bit). Never allocates.
// Returns kInvalidArgument if data was not made for model's sizes or count is wrong, kNonFinite,
// kOffRoad or kOutOfRange for a bad state (see GameModel::check_state); data is then unchanged.
Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count) noexcept;
// How much of an agent set_states re-samples: nothing (the agent keeps its previous state and
// samples), all (kTrajectories and kFull are the same since the interaction data is sampled on
// first read; kTrajectories is kept for callers that name it), or kOnDemand: its speed profiles
// now, each strategy's unary cost, terms, constraints and feasibility (and its path's table)
// only when sample_unary() asks for it. A kOnDemand strategy's unary values and samples must
// not be read before sample_unary(model, data, i, k) (the planner's hypothesis games read a few).
enum class Sampling : std::uint8_t { kNone = 0, kTrajectories = 1, kFull = 2, kOnDemand = 3 };
// The same, each agent i sampled as levels[i] says (levels: count entries; null: every agent in
// full). For a caller that reads only part of the game: the planner's hypothesis games read only
// the road user's trajectories and feasibility. Every state is checked, sampled or not.
Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count,
                const Sampling* levels) noexcept;
// A second thread for set_states (a solver's: Solver::chunk_runner()): run(self, task, ctx, n)
// calls task(ctx, c, thread) once for every c in [0, n) on the calling thread (thread 0) and the
// other one (thread 1), returning when all are done. run == nullptr: one thread.
struct ChunkRunner {
  using Task = void (*)(void* ctx, int chunk, int thread);
  void (*run)(void* self, Task task, void* ctx, int chunks) noexcept = nullptr;
  void* self = nullptr;
};
// The same, the agents sampled side by side on runner's two threads (each agent's values are
// those of one thread, bit for bit). runner null or without run: one thread.
Errc set_states(const GameModel& model, GameData& data, const AgentState* states, int count, const Sampling* levels,
                const ChunkRunner* runner) noexcept;

// Strategy k of agent i, sampled kOnDemand this cycle: its path table (if not yet) and its unary
// cost, terms, constraints and feasibility, the values kFull gives. A no-op once done or when
// the agent was sampled in full. Not thread-safe (the caller's thread, before any reader).
void sample_unary(const GameModel& model, GameData& data, int i, int k) noexcept;

// Hot path: weighted interaction costs P_i(ki, kj) and P_j(kj, ki) (i < j); false if the
// footprints collide (the pair is infeasible; costs then undefined). No allocation, thread-safe.
// Precondition (not checked here: the solver checks it once per solve): data.fits(model).
bool pair_costs(const GameModel& model, const GameData& data, int i, int j, int ki, int kj, double* cost_i,
                double* cost_j) noexcept;
// The same pair with its raw terms, every step evaluated (no culling): for reports and tests.
PairTerms pair_terms(const GameModel& model, const GameData& data, int i, int j, int ki, int kj) noexcept;

// An agent of a game: agent `agent` of (model, data). Two agents of different games (a composite
// game: gnep/model/composite_game.hpp) interact as agents of one game do when both games have the
// same horizon and perspective groups (games built from the same vehicles, zones and grids, e.g.
// one per route of the same road users); the same game's agents give pair_costs' values exactly.
struct AgentRef {
  const GameModel* model = nullptr;
  const GameData* data = nullptr;
  int agent = 0;
};
bool pair_costs(const AgentRef& a, const AgentRef& b, int ka, int kb, double* cost_a, double* cost_b) noexcept;
PairTerms pair_terms(const AgentRef& a, const AgentRef& b, int ka, int kb) noexcept;

// The solvers' view of the unary part (see gnep/solver/solver.hpp for the model concept).
inline double unary_cost(const GameModel&, const GameData& data, int i, int k) noexcept { return data.unary_cost(i, k); }
inline bool unary_feasible(const GameModel&, const GameData& data, int i, int k) noexcept {
  return data.unary_feasible(i, k);
}

struct ProfileReport {
  bool feasible = false;
  int num_agents = 0;
  std::array<double, kMaxAgents> cost{};              // Q_i
  std::array<double, kMaxAgents> unary_cost{};        // U_i
  std::array<double, kMaxAgents> interaction_cost{};  // sum_j P_i
  std::array<UnaryTerms, kMaxAgents> unary{};
  std::array<UnaryConstraints, kMaxAgents> constraints{};
  double worst_collision = -1e9;  // max over pairs of -min footprint separation [m]; <= 0 ok
  double min_scale = 1e9;         // smallest contact scale over pairs (agent 0's perspective)
};
// Q_i, terms and constraints of a whole profile (costs bit-identical to pair_costs); infeasible
// if a strategy index is out of range or data was not made for model.
ProfileReport evaluate(const GameModel& model, const GameData& data, const Profile& profile) noexcept;

// Agent i's car at `step` of strategy k: its safety ellipse as agent `perspective` sizes it, and
// its footprint.
Ellipse safety_ellipse(const GameModel& model, const GameData& data, int perspective, int i, int k, int step) noexcept;
OrientedBox footprint(const GameModel& model, const GameData& data, int i, int k, int step) noexcept;

// A profile of one model mapped onto another model's grids (same agents): each agent's strategy
// becomes the nearest one of the new grid. For warm starts when the grid changes.
Profile map_profile(const GameModel& from, const Profile& profile, const GameModel& to) noexcept;

}  // namespace gnep
