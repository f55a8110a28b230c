// Solvers of the discretised GNEP: gnep's PSO (certified, real-time), the paper's plain PSO,
// iterated best response and exhaustive enumeration. setup (create) allocates; solve never
// allocates, never throws, never prints, and honours the caller's deadline (monotonic clock).
#pragma once

#include "gnep/common.hpp"
#include "gnep/model/composite_game.hpp"
#include "gnep/model/game.hpp"
#include "gnep/model/table_game.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace gnep {

using Clock = std::chrono::steady_clock;

// A certificate is only ever given for a profile whose exact J, computed to the end over every
// agent's whole grid (pruned only where pruning is exact), is <= tolerance. A computation that the
// deadline or the work budget cut short is discarded, never recorded as exact.
enum class SolveStatus : std::uint8_t {
  kCertified = 0,    // exact J <= tolerance over every agent's whole grid: a pure GNE of the grid
  kApproximate = 1,  // no certificate: the profile of smallest exact J found; epsilon = j_exact
  kDeadline = 2,     // the deadline or work budget came first, before any certificate: the best
                     // profile whose exact J was computed to the end (j_exact), else +inf
  kInfeasible = 3,   // no feasible profile was found (exhaustive: none exists)
  kInvalidInput = 4, // the game does not fit the workspace, a request field is bad, or the game
                     // returned a cost the pruning cannot rest on (negative/NaN interaction cost,
                     // non-finite unary cost of a feasible strategy)
};
const char* to_string(SolveStatus s) noexcept;

enum class SolverKind : std::uint8_t { kPso = 0, kPsoPaper = 1, kIbr = 2, kExhaustive = 3 };
const char* to_string(SolverKind k) noexcept;       // "pso", "pso-paper", "ibr", "exhaustive"
bool parse_solver_kind(const char* name, SolverKind* out) noexcept;

// Which certified equilibrium is returned when several were found.
enum class SelectionRule : std::uint8_t {
  kMinTotalCost = 0,  // smallest sum of Q_i (default)
  kMinEgoCost = 1,    // smallest Q of agent SolverOptions::ego
  kFirstFound = 2,    // the first certified one
};

struct SolverOptions {
  SolverKind kind = SolverKind::kPso;
  int threads = 2;           // 1 or 2 (the caller's thread + one persistent worker)
  // threads = 2: the worker's scheduling. 0: its creator's policy and priority (inherited);
  // 1..99: SCHED_FIFO at that priority (Linux; needs CAP_SYS_NICE or RLIMIT_RTPRIO >= it), so
  // that no normal process can hold the worker's core; create() fails (kNotPermitted, naming
  // this option) where the system refuses. Answers do not depend on it.
  int worker_priority = 0;
  // threads = 2: measure each solve's time per chunk with the worker and alone, and run the
  // solves the faster way (probing the other every 512th solve); false: the worker in every solve.
  bool worker_adaptive = true;
  int particles = 16;
  int max_iterations = 100;
  int sample_size = 12;      // |S_hat_i|: deviations sampled per agent per evaluation
  int elite_size = 4;        // (pso) the lowest-unary-cost strategies always in S_hat_i
  double omega = 0.72, c1 = 1.49, c2 = 1.49;  // inertia, cognitive and social coefficients
  double c_dev = 1.0;        // (pso) pull towards the best deviation that J_hat found
  double tolerance = 1e-9;   // certified when exact J <= tolerance
  int max_equilibria = 16;   // distinct certified equilibria kept
  // (pso, pso-paper) keep searching after the first certificate, until max_iterations, to list
  // more equilibria. The returned profile is the one the same solve without collecting returns
  // (the selection rule over the equilibria found up to the first certificate): collecting only
  // adds to the list.
  bool collect_equilibria = false;
  SelectionRule selection = SelectionRule::kMinTotalCost;
  int ego = 0;
  int max_ibr_rounds = 200;  // (ibr) rounds of best responses before giving up (cycling)

  static SolverOptions paper();  // the paper's plain PSO: random S_hat, no steering, no pruning
  static SolverOptions of(SolverKind kind);  // a kind's defaults: paper() for kPsoPaper, else these
};

struct SolveRequest {
  std::uint64_t seed = 1;
  Clock::time_point deadline = Clock::time_point::max();
  const Profile* warm_start = nullptr;  // e.g. the previous cycle's equilibrium, on this grid
  // Pair-cost lookups (memo hits included) after which the solve stops as at its deadline; 0 =
  // no budget. Checked where the clock is; with threads = 1 the cut is deterministic, so a cut
  // can be replayed exactly (tests, embedded worst-case studies).
  std::int64_t work_budget = 0;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kInvalidInput;
  int num_agents = 0;
  Profile profile{};                    // chosen strategy index per agent
  double j_hat = 0.0;                   // sampled criterion at profile (pso, pso-paper): a lower bound of J
  double j_exact = 0.0;                 // exact J of profile over the whole grids, computed to the
                                        // end; +inf if infeasible or not known (never a partial value)
  std::array<double, kMaxAgents> cost{};  // Q_i at profile
  std::int64_t evaluations = 0;         // unique pair evaluations (as Table I counts them)
  std::int64_t work = 0;                // pair-cost lookups, memo hits included (work_budget's unit)
  bool cut_short = false;               // the deadline or work budget stopped the solve before its
                                        // own end (exhaustive: the equilibria list may be partial)
  int iterations = 0;
  double time_ms = 0.0;
  int num_equilibria = 0;               // distinct certified equilibria found
};

// The model concept. A Model provides `using Data = ...` (its per-cycle workspace), the sizes
// num_agents(), num_strategies(i), num_axes(i), axis_size(i, d), axis_stride(i, d), optionally
// interaction_costs_nonnegative() (true lets the solvers prune best responses by unary cost), and
// free functions found by argument-dependent lookup, all noexcept:
//   double unary_cost(const Model&, const Data&, int i, int k);
//   bool unary_feasible(const Model&, const Data&, int i, int k);
//   bool pair_costs(const Model&, const Data&, int i, int j, int ki, int kj, double* ci, double* cj);
//     (i < j; false if the pair is infeasible). GameModel and TableGame are models.

// Exact J of a profile, evaluated directly (no memo): the reference for tests.
template <class Model>
double exact_criterion(const Model& model, const typename Model::Data& data, const Profile& profile) noexcept;

template <class Model, std::enable_if_t<std::is_empty<typename Model::Data>::value, int> = 0>
double exact_criterion(const Model& model, const Profile& profile) noexcept {
  return exact_criterion(model, typename Model::Data{}, profile);
}

template <class Model>
class BasicSolver {
 public:
  using Data = typename Model::Data;
  // Sizes every buffer for `model`'s agents and grids (any model of the same sizes can be solved).
  static Expected<BasicSolver> create(const Model& model, const SolverOptions& options);
  BasicSolver(BasicSolver&&) noexcept;
  BasicSolver& operator=(BasicSolver&&) noexcept;
  ~BasicSolver();

  // One solve of the game (model, data): data as the last set_states left it. kInvalidInput if
  // the model's sizes differ from create()'s or data was not made for them (data.fits(model)).
  SolveResult solve(const Model& model, const Data& data, const SolveRequest& request) noexcept;
  // For models whose data is empty (TableGame).
  template <class D = Data, std::enable_if_t<std::is_empty<D>::value, int> = 0>
  SolveResult solve(const Model& model, const SolveRequest& request) noexcept {
    return solve(model, D{}, request);
  }

  const SolverOptions& options() const noexcept;
  // The solver's second thread for other work between solves (set_states' agents side by side):
  // without run when the solver has one thread. Valid while the solver lives; not during a solve.
  ChunkRunner chunk_runner() noexcept;
  // Convergence profile of the last solve, per iteration (after its certificate step): global best
  // J_hat and swarm mean J_hat (pso, pso-paper).
  int history_size() const noexcept;
  const double* history_best() const noexcept;
  const double* history_mean() const noexcept;
  const double* history_exact() const noexcept;  // smallest exact J known after each iteration (+inf: none)
  const std::int64_t* history_evaluations() const noexcept;  // unique pair evaluations used so far
  // Distinct certified equilibria of the last solve (exhaustive: all pure GNE, up to the cap,
  // unless the result was cut_short). Each one's exact J was computed to the end.
  int num_equilibria() const noexcept;
  const Profile& equilibrium(int e) const noexcept;
  std::size_t workspace_bytes() const noexcept;
  // The two-thread solver's worker since create() (zeros with threads = 1): chunks it ran, stalls
  // the caller detected (a worker preempted inside a chunk), solves the caller then ran alone.
  struct WorkerStats {
    std::int64_t worker_chunks = 0, stalls = 0, solves_alone = 0;
    std::int64_t solves_alone_by_choice = 0;  // worker_adaptive: alone because that measured faster
  };
  WorkerStats worker_stats() const noexcept;

  struct Impl;

 private:
  BasicSolver() = default;
  std::unique_ptr<Impl> impl_;
};

using Solver = BasicSolver<GameModel>;
using CompositeSolver = BasicSolver<CompositeGame>;  // the planner's N-player games

}  // namespace gnep

namespace gnep {
extern template class BasicSolver<GameModel>;
extern template class BasicSolver<TableGame>;
extern template class BasicSolver<CompositeGame>;
}  // namespace gnep
