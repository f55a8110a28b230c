#include "plan_solver.hpp"

#include <cmath>
#include <limits>

#ifdef GNEP_LCMD_HAVE_SOLVER
#include <gnep/solver/solver.hpp>
#endif

namespace gnep::lcmd {

namespace {

#ifdef GNEP_LCMD_HAVE_SOLVER
constexpr bool kHaveGnepSolver = true;
#else
constexpr bool kHaveGnepSolver = false;
#endif

double elapsed_ms(MonoClock::time_point since) noexcept {
  return std::chrono::duration<double, std::milli>(MonoClock::now() - since).count();
}

#ifdef GNEP_LCMD_HAVE_SOLVER
class PsoDuelSolver final : public DuelSolver {
 public:
  explicit PsoDuelSolver(std::unique_ptr<Solver> solver) : solver_(std::move(solver)) {}
  DuelResult solve(const IntersectionGame& game, std::uint64_t seed, MonoClock::time_point deadline,
                   const Profile* warm_start) noexcept override {
    SolveRequest request;
    request.seed = seed;
    request.deadline = deadline;
    request.warm_start = warm_start;
    const SolveResult r = solver_->solve(game, request);
    DuelResult out;
    switch (r.status) {
      case SolveStatus::kCertified: out.status = DuelStatus::kCertified; break;
      case SolveStatus::kApproximate: out.status = DuelStatus::kApproximate; break;
      case SolveStatus::kDeadline: out.status = DuelStatus::kDeadline; break;
      case SolveStatus::kInfeasible: out.status = DuelStatus::kInfeasible; break;
      default: out.status = DuelStatus::kInvalid; break;
    }
    out.profile = r.profile;
    out.j_exact = r.j_exact;
    out.evaluations = r.evaluations;
    out.time_ms = r.time_ms;
    return out;
  }
  const char* name() const noexcept override { return to_string(solver_->options().kind); }

 private:
  std::unique_ptr<Solver> solver_;
};
#endif

// Iterated best response over the full grids (agents alternate), from the warm start or each
// agent's best unary strategy.
class BestResponseDuelSolver final : public DuelSolver {
 public:
  DuelResult solve(const IntersectionGame& game, std::uint64_t /*seed*/, MonoClock::time_point deadline,
                   const Profile* warm_start) noexcept override {
    const MonoClock::time_point start = MonoClock::now();
    DuelResult out;
    if (game.num_agents() != 2) return out;
    Profile p{};
    for (int i = 0; i < 2; ++i) {
      const int n = game.num_strategies(i);
      p[i] = (warm_start != nullptr && (*warm_start)[i] >= 0 && (*warm_start)[i] < n) ? (*warm_start)[i]
                                                                                      : best_unary(game, i);
    }
    bool stable = false;
    constexpr int kRounds = 20;
    for (int round = 0; round < kRounds && !stable; ++round) {
      stable = true;
      for (int i = 0; i < 2; ++i) {
        if (MonoClock::now() >= deadline) {
          out.status = DuelStatus::kDeadline;
          return finish(game, p, out, start);
        }
        const int j = 1 - i;
        double best = std::numeric_limits<double>::infinity();
        int best_k = -1;
        for (int k = 0; k < game.num_strategies(i); ++k) {
          if (!game.unary_feasible(i, k)) continue;
          double ci = 0.0, cj = 0.0;
          ++out.evaluations;
          if (!game.pair_costs(i, j, k, p[j], &ci, &cj)) continue;
          const double c = game.unary_cost(i, k) + ci;
          if (c < best - 1e-12 || (k == p[i] && c <= best + 1e-12)) {
            best = c;
            best_k = k;
          }
        }
        if (best_k < 0) {
          out.status = DuelStatus::kInfeasible;
          return finish(game, p, out, start);
        }
        if (best_k != p[i]) {
          p[i] = best_k;
          stable = false;
        }
      }
    }
    out.status = stable ? DuelStatus::kCertified : DuelStatus::kApproximate;
    out.j_exact = stable ? 0.0 : std::numeric_limits<double>::infinity();
    return finish(game, p, out, start);
  }
  const char* name() const noexcept override { return "best-response"; }

 private:
  static int best_unary(const IntersectionGame& game, int i) noexcept {
    int best = 0;
    for (int k = 1; k < game.num_strategies(i); ++k) {
      const bool fk = game.unary_feasible(i, k), fb = game.unary_feasible(i, best);
      if ((fk && !fb) || (fk == fb && game.unary_cost(i, k) < game.unary_cost(i, best))) best = k;
    }
    return best;
  }
  static DuelResult& finish(const IntersectionGame&, const Profile& p, DuelResult& out,
                            MonoClock::time_point start) noexcept {
    out.profile = p;
    if (out.status != DuelStatus::kCertified) out.j_exact = std::numeric_limits<double>::infinity();
    out.time_ms = elapsed_ms(start);
    return out;
  }
};

}  // namespace

std::unique_ptr<DuelSolver> DuelSolver::create(const IntersectionGame& game, const std::string& kind, int threads,
                                               std::string* error) {
  if (kind == "best-response" || (kind == "auto" && !kHaveGnepSolver)) {
    (void)threads;
    if (game.num_agents() != 2) {
      if (error != nullptr) *error = "the duel solver needs a two-agent game";
      return nullptr;
    }
    return std::make_unique<BestResponseDuelSolver>();
  }
#ifdef GNEP_LCMD_HAVE_SOLVER
  SolverOptions options;
  if (kind != "auto" && !parse_solver_kind(kind.c_str(), &options.kind)) {
    if (error != nullptr) *error = "unknown solver '" + kind + "' (pso, pso-paper, ibr, exhaustive)";
    return nullptr;
  }
  if (options.kind == SolverKind::kPsoPaper) options = SolverOptions::paper();
  options.threads = threads;
  Expected<Solver> solver = Solver::create(game, options);
  if (!solver) {
    if (error != nullptr) *error = solver.error().message;
    return nullptr;
  }
  return std::make_unique<PsoDuelSolver>(std::make_unique<Solver>(std::move(solver.value())));
#else
  if (error != nullptr) *error = "solver '" + kind + "': this build has no gnep::Solver (use best-response)";
  return nullptr;
#endif
}

int best_solo_strategy(const IntersectionGame& solo) noexcept {
  int best = -1;
  for (int k = 0; k < solo.num_strategies(0); ++k) {
    if (!solo.unary_feasible(0, k)) continue;
    if (best < 0 || solo.unary_cost(0, k) < solo.unary_cost(0, best)) best = k;
  }
  return best;
}

}  // namespace gnep::lcmd
