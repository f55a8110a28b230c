#include "plan_solver.hpp"

#include <cmath>
#include <limits>

#include <gnep/solver/solver.hpp>

namespace gnep::lcmd {

namespace {


class PsoDuelSolver final : public DuelSolver {
 public:
  explicit PsoDuelSolver(std::unique_ptr<Solver> solver) : solver_(std::move(solver)) {}
  DuelResult solve(const GameModel& game, const GameData& data, std::uint64_t seed, MonoClock::time_point deadline,
                   const Profile* warm_start) noexcept override {
    SolveRequest request;
    request.seed = seed;
    request.deadline = deadline;
    request.warm_start = warm_start;
    const SolveResult r = solver_->solve(game, data, request);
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
}  // namespace

std::unique_ptr<DuelSolver> DuelSolver::create(const GameModel& game, const std::string& kind, int threads,
                                               std::string* error) {
  if (game.num_agents() != 2) {
    if (error != nullptr) *error = "the duel solver needs a two-agent game";
    return nullptr;
  }
  SolverOptions options;
  if (!parse_solver_kind(kind.c_str(), &options.kind)) {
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
}

int best_solo_strategy(const GameModel& solo, const GameData& data) noexcept {
  int best = -1;
  for (int k = 0; k < solo.num_strategies(0); ++k) {
    if (!data.unary_feasible(0, k)) continue;
    if (best < 0 || data.unary_cost(0, k) < data.unary_cost(0, best)) best = k;
  }
  return best;
}

}  // namespace gnep::lcmd
