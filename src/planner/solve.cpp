// (3) The solve: the played game's equilibrium, warm-started from the last cycle's; the order of
// passage kept where the solver's changes it (SelectionOptions::keep_order); an evasion where
// every pair collides; the fallback where there is no profile. Never allocates, throws or prints.
#include "planner/impl.hpp"

#include <cmath>

namespace gnep::planner_detail {

// Agent i has a strategy within its own limits (the ego's: drivable too).
bool has_feasible_strategy(const CompositeGame& g, int i) noexcept {
  for (int k = 0; k < g.num_strategies(i); ++k)
    if (g.unary_feasible(i, k)) return true;
  return false;
}

namespace {

// Each agent has a strategy within its own limits: no feasible profile means every pair collides.
bool interaction_infeasible(const CompositeGame& g) noexcept {
  for (int i = 0; i < g.num_agents(); ++i)
    if (!has_feasible_strategy(g, i)) return false;
  return true;
}

// Every pair collides in the model: the widest gap to every played road user's constant-speed
// hypothesis, of the strategies not coming to rest in a zone first (braking to rest inside the
// zone is what the human hits). False if Ego has no strategy at all.
bool evade(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const WorldSnapshot& snap, const Played& pl,
           double ego_s, int* k_ego, int* k_players) noexcept {
  for (int p = 0; p < pl.n; ++p) {
    const Candidate& cand = w.candidates[static_cast<std::size_t>(pl.candidate[static_cast<std::size_t>(p)])];
    k_players[p] = constant_speed_strategy(pl.game[static_cast<std::size_t>(p)], snap.objects[cand.object].v);
  }
  const GameRef& g = pl.ego();
  double widest = -1e300;
  int best = -1;
  bool best_rests = true;
  for (int k = 0; k < g.num_strategies(0); ++k) {
    if (!g.unary_feasible(0, k)) continue;
    const double gap = players_gap(pl, k, k_players, m.check_steps);
    const bool rests = rests_in_zone(m, w, g, k, ego_s);
    if (wider_choice(rests, gap, best, best_rests, widest)) {
      widest = gap;
      best = k;
      best_rests = rests;
    }
  }
  if (best < 0) return false;
  *k_ego = best;
  return true;
}

// The warm start: the last equilibrium when it was against the same road users on the same routes
// (in any order: each one's strategy moves with it).
bool warm_profile(const PlannerWorkspace::Impl& w, const WorldSnapshot& snap, const Played& pl, Profile* warm) noexcept {
  if (!w.have_warm || w.warm_n != pl.n) return false;
  bool used[kMaxPlayers - 1] = {};
  *warm = Profile{};
  (*warm)[0] = w.warm[0];
  for (int p = 0; p < pl.n; ++p) {
    const Candidate& cand = w.candidates[static_cast<std::size_t>(pl.candidate[static_cast<std::size_t>(p)])];
    const std::int64_t id = snap.objects[cand.object].id;
    int q = 0;
    while (q < w.warm_n && (used[q] || w.warm_id[static_cast<std::size_t>(q)] != id ||
                            w.warm_route[static_cast<std::size_t>(q)] != cand.route))
      ++q;
    if (q == w.warm_n) return false;
    used[q] = true;
    (*warm)[static_cast<std::size_t>(p + 1)] = w.warm[static_cast<std::size_t>(q + 1)];
  }
  return true;
}

// (3b) Where the solver's equilibrium (k_ego, k_players; costs `cost`) changes a remembered order of
// passage: best responses from the last equilibrium `warm` (SelectionOptions::keep_order). Their
// equilibrium replaces it when certified, changing fewer orders, and not worse by the solver's
// own selection rule (total cost, or the ego's).
void keep_order(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap, const Played& pl,
                const Profile& warm, double ego_s, Clock::time_point deadline, const std::array<double, kMaxAgents>& cost,
                int* k_ego, int* k_players, PlanResult* r) noexcept {
  CompositeSolver* keeper = w.order_keepers[static_cast<std::size_t>(pl.n + 1)].get();
  if (keeper == nullptr) return;
  const int changes = order_changes(m, w, snap, pl, *k_ego, k_players, ego_s);
  if (changes == 0) return;
  SolveRequest req;
  req.deadline = deadline;
  req.warm_start = &warm;
  const SolveResult s = keeper->solve(pl.composite, CompositeGame::Data{}, req);
  if (s.status != SolveStatus::kCertified) return;
  int kept[kMaxPlayers - 1];
  for (int p = 0; p < pl.n; ++p) kept[p] = s.profile[static_cast<std::size_t>(p + 1)];
  if (order_changes(m, w, snap, pl, s.profile[0], kept, ego_s) >= changes) return;
  auto rank = [&](const std::array<double, kMaxAgents>& c) {
    if (m.spec.solver.selection == SelectionRule::kMinEgoCost) return c[0];
    double total = 0.0;
    for (int i = 0; i <= pl.n; ++i) total += c[static_cast<std::size_t>(i)];
    return total;
  };
  if (m.spec.solver.selection != SelectionRule::kFirstFound && rank(s.cost) > rank(cost)) return;
  *k_ego = s.profile[0];
  for (int p = 0; p < pl.n; ++p) k_players[p] = kept[p];
  r->order_kept = true;
  r->j_exact = s.j_exact;
  r->evaluations += s.evaluations;
}

}  // namespace

// (3) The solve, warm-started from the last equilibrium against the same road users on the same
// routes; an evasion where every pair collides. False (and the fallback done) when there is no profile.
bool solve_game(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap, const Played& pl,
                double ego_s, std::uint64_t seed, Clock::time_point deadline, int* k_ego, int* k_players,
                PlanStatus* status, PlanResult* r) noexcept {
  SolveRequest req;
  req.seed = seed;
  req.deadline = deadline;
  Profile warm;
  const bool use_warm = m.spec.solver.kind != SolverKind::kExhaustive && warm_profile(w, snap, pl, &warm);
  req.warm_start = use_warm ? &warm : nullptr;
  const CompositeGame& game = pl.composite;
  const SolveResult s = w.solvers[static_cast<std::size_t>(pl.n + 1)]->solve(game, CompositeGame::Data{}, req);
  r->solved = true;
  r->solve_status = s.status;
  r->j_exact = s.j_exact;
  r->evaluations = s.evaluations;
  bool ok = s.status == SolveStatus::kCertified || s.status == SolveStatus::kApproximate ||
            (s.status == SolveStatus::kDeadline && std::isfinite(s.j_exact));
  *k_ego = ok ? s.profile[0] : -1;
  for (int p = 0; p < pl.n; ++p) k_players[p] = ok ? s.profile[static_cast<std::size_t>(p + 1)] : -1;
  *status = PlanStatus::kEquilibrium;
  if (ok && use_warm) keep_order(m, w, snap, pl, warm, ego_s, deadline, s.cost, k_ego, k_players, r);
  if (!ok && s.status == SolveStatus::kInfeasible && interaction_infeasible(game) && evade(m, w, snap, pl, ego_s, k_ego, k_players)) {
    ok = true;
    *status = PlanStatus::kEvade;
  }
  if (!ok) {
    // Without a profile: the ego has no drivable strategy within its limits, or a road user's
    // model has none within its limits, or every profile collides.
    bool players_feasible = true;
    for (int i = 1; i < game.num_agents(); ++i) players_feasible = players_feasible && has_feasible_strategy(game, i);
    const PlanReason why = s.status == SolveStatus::kDeadline   ? PlanReason::kDeadline
                           : !has_feasible_strategy(game, 0)  ? PlanReason::kNoEgoStrategy
                           : !players_feasible                 ? PlanReason::kNoOpponentStrategy
                                                               : PlanReason::kNoFeasibleProfile;
    // A model failure or a deadline miss: the last plan was checked a cycle ago. Every pair
    // colliding (no evade found): no reuse.
    fail(m, w, &pl.ego(), snap.time, snap.ego, why != PlanReason::kNoFeasibleProfile, why, r);
  }
  return ok;
}

}  // namespace gnep::planner_detail
