// The template implementation of BasicSolver<Game>. Included by src/solver/solver.cpp, which
// pre-instantiates it for IntersectionGame and TableGame; include it to solve another Game type.
// A Game provides: num_agents(), num_strategies(i), num_axes(i), axis_size(i, d), axis_stride(i, d),
// unary_cost(i, k), unary_feasible(i, k) and pair_costs(i, j, ki, kj, &ci, &cj) (noexcept, i < j,
// interaction costs >= 0, false if the pair is infeasible).
#pragma once

#include "gnep/solver/detail/criterion.hpp"
#include "gnep/solver/solver.hpp"
#include "gnep/solver/worker.hpp"

#include <cmath>
#include <vector>

namespace gnep {

template <class Game>
struct BasicSolver<Game>::Impl {
  SolverOptions opt;
  int n = 0;
  std::array<int, kMaxAgents> K{};
  // Swarm coordinates: one per grid axis of every agent.
  int dims = 0;
  std::array<int, 3 * kMaxAgents> dim_agent{}, dim_size{}, dim_stride{};
  detail::Criterion<Game> crit;
  Worker worker;
  // Particles (P x dims positions and velocities, personal bests), their profiles and streams.
  int P = 0;
  std::vector<double> X, V, PB, G;
  std::vector<double> cur_val, pbest_val;
  std::vector<int> stall;  // iterations since each particle's personal best improved
  std::vector<Profile> cur, pbest, dev;
  std::vector<Rng> rng;
  Profile gbest{};
  double gbest_val = detail::kInf;
  // History of the last solve, sized max_iterations.
  std::vector<double> hist_best, hist_mean, hist_exact;
  std::vector<std::int64_t> hist_evals;
  int hist_n = 0;
  // Certified equilibria and the smallest exact J seen.
  std::vector<Profile> eq;
  std::vector<double> eq_total, eq_ego, eq_j;
  int n_eq = 0;
  Profile best_exact{};
  double best_exact_j = detail::kInf;
  // Exhaustive: min over k of Q_i(k, s_-i) per agent and others-profile (lazily filled).
  std::vector<double> br_table;
  std::array<std::int64_t, kMaxAgents> br_offset{};
  // Parallel exact J: the profile and each agent's result.
  Profile task_profile{};
  bool task_prune = true;
  std::array<double, kMaxAgents> task_min{};
  std::array<int, kMaxAgents> task_arg{};
  std::array<bool, kMaxAgents> task_complete{};
  // Equilibria the selection rule chooses from: those found up to the first certificate (pso with
  // collect_equilibria keeps listing after it); -1: all of them.
  int select_limit = -1;
  // gnep's PSO switches to the exact J once best responses cycle (no potential to descend).
  bool exact_mode = false;

  explicit Impl(bool two_threads) : worker(two_threads) {}

  // ---- exact criterion, both threads ------------------------------------------------------
  static void exact_task(void* ctx, int agent, int thread) noexcept {
    auto* self = static_cast<Impl*>(ctx);
    self->task_complete[agent] = self->crit.best_response(thread, self->task_profile, agent, self->task_prune,
                                                          &self->task_min[agent], &self->task_arg[agent]);
  }
  // J(s) into *j (+inf if s is infeasible) and each agent's exact best response (in br), on both
  // threads. Returns false if the solve was stopped before J was computed to the end: *j is then
  // meaningless and must not be recorded.
  bool exact_j(const Profile& s, bool prune, double* j, Profile* br, std::array<double, kMaxAgents>* gains) noexcept {
    *j = detail::kInf;
    if (!crit.feasible(0, s)) return !crit.stopped();
    task_profile = s;
    task_prune = prune;
    worker.run(&exact_task, this, n);
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!task_complete[i]) return false;
      const double q = crit.cost(0, s, i, s[i]);
      const double gain = std::max(q - task_min[i], 0.0);
      total += gain;
      if (br != nullptr) (*br)[i] = task_arg[i] >= 0 ? task_arg[i] : s[i];
      if (gains != nullptr) (*gains)[i] = gain;
    }
    *j = total;
    return !crit.stopped();
  }

  void note_exact(const Profile& s, double j) noexcept {
    if (j < best_exact_j) { best_exact_j = j; best_exact = s; }
    if (j <= opt.tolerance) add_equilibrium(s, j);
  }
  void add_equilibrium(const Profile& s, double j) noexcept {
    for (int e = 0; e < n_eq && e < opt.max_equilibria; ++e)
      if (detail::same_profile(eq[e], s, n)) return;
    if (n_eq < opt.max_equilibria) {
      eq[n_eq] = s;
      double total = 0.0;
      for (int i = 0; i < n; ++i) total += crit.cost(0, s, i, s[i]);
      eq_total[n_eq] = total;
      eq_ego[n_eq] = crit.cost(0, s, opt.ego, s[opt.ego]);
      eq_j[n_eq] = j;
    }
    ++n_eq;
  }

  // ---- swarm ---------------------------------------------------------------------------------
  Profile to_profile(const double* x) const noexcept {
    Profile p{};
    for (int d = 0; d < dims; ++d) {
      const int idx = std::clamp(static_cast<int>(std::lround(x[d])), 0, dim_size[d] - 1);
      p[dim_agent[d]] += idx * dim_stride[d];
    }
    return p;
  }
  void to_position(const Profile& p, double* x) const noexcept {
    for (int d = 0; d < dims; ++d) x[d] = static_cast<double>((p[dim_agent[d]] / dim_stride[d]) % dim_size[d]);
  }
  static void evaluate_task(void* ctx, int p, int thread) noexcept {
    auto* self = static_cast<Impl*>(ctx);
    const bool paper = self->opt.kind == SolverKind::kPsoPaper;
    self->cur[p] = self->to_profile(&self->X[static_cast<std::size_t>(p) * self->dims]);
    if (self->crit.past_deadline()) {  // the iteration is discarded
      self->cur_val[p] = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    if (self->exact_mode) {  // the swarm minimises the exact J; deviations are exact best responses
      self->cur_val[p] = self->exact_j_local(thread, self->cur[p], &self->dev[p]);
      return;
    }
    self->cur_val[p] = self->crit.sampled(thread, self->cur[p], self->opt.sample_size, paper ? 0 : self->opt.elite_size,
                                          self->rng[p], &self->dev[p]);
  }
  // Exact J on one thread (inside a parallel task), with each agent's best response in br; NaN
  // if the solve was stopped before it was computed to the end (the caller then discards it).
  double exact_j_local(int thread, const Profile& s, Profile* br) noexcept {
    *br = s;
    if (!crit.feasible(thread, s)) return crit.stopped() ? std::numeric_limits<double>::quiet_NaN() : detail::kInf;
    double j = 0.0;
    for (int i = 0; i < n; ++i) {
      int k = -1;
      double m;
      if (!crit.best_response(thread, s, i, true, &m, &k)) return std::numeric_limits<double>::quiet_NaN();
      j += std::max(crit.cost(thread, s, i, s[i]) - m, 0.0);
      if (k >= 0) (*br)[i] = k;
    }
    return j;
  }

  SolveResult run_pso(const Game& game, const SolveRequest& req, SolveResult& res) noexcept;
  SolveResult run_ibr(const Game& game, const SolveRequest& req, SolveResult& res) noexcept;
  SolveResult run_exhaustive(SolveResult& res) noexcept;
  void finish(SolveResult& res, Clock::time_point start) noexcept;
  Profile unary_best() const noexcept {
    Profile p{};
    for (int i = 0; i < n; ++i) p[i] = crit.feasible_count(i) > 0 ? crit.ordered(i, 0) : 0;
    return p;
  }
};

template <class Game>
SolveResult BasicSolver<Game>::Impl::run_pso(const Game&, const SolveRequest& req, SolveResult& res) noexcept {
  const bool paper = opt.kind == SolverKind::kPsoPaper;
  const std::size_t D = static_cast<std::size_t>(dims);
  // Initial swarm: uniform in the grid's box; particle 0 at the warm start, and (gnep's PSO) particle
  // 1 at every agent's cheapest feasible strategy.
  for (int p = 0; p < P; ++p) {
    rng[p].seed(req.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(p) + 1);
    for (std::size_t d = 0; d < D; ++d) {
      X[p * D + d] = rng[p].uniform() * (dim_size[d] - 1);
      V[p * D + d] = (rng[p].uniform() - 0.5) * 0.5 * (dim_size[d] - 1);
    }
    pbest_val[p] = detail::kInf;
  }
  int seeded = 0;
  if (req.warm_start != nullptr) {
    to_position(*req.warm_start, &X[0]);
    ++seeded;
  }
  if (!paper && seeded < P) to_position(unary_best(), &X[static_cast<std::size_t>(seeded) * D]);
  // Nothing carries over from the previous solve: personal and global bests start at the swarm.
  std::copy(X.begin(), X.end(), PB.begin());
  std::copy(X.begin(), X.begin() + static_cast<std::ptrdiff_t>(D), G.begin());
  for (int p = 0; p < P; ++p) {
    pbest[p] = cur[p] = dev[p] = to_profile(&X[p * D]);
    stall[p] = 0;
  }
  gbest = pbest[0];
  gbest_val = detail::kInf;
  exact_mode = false;
  Profile last_checked{};
  bool checked_any = false, certified = false;
  int it = 0;
  for (; it < opt.max_iterations; ++it) {
    if (crit.past_deadline()) break;
    worker.run(&evaluate_task, this, P);
    if (crit.stopped()) break;  // some values may be partial: discard the whole iteration
    double sum = 0.0;
    int finite = 0;
    for (int p = 0; p < P; ++p) {
      if (exact_mode) note_exact(cur[p], cur_val[p]);
      if (std::isfinite(cur_val[p])) { sum += cur_val[p]; ++finite; }
      if (cur_val[p] < pbest_val[p]) {
        pbest_val[p] = cur_val[p];
        pbest[p] = cur[p];
        std::copy(&X[p * D], &X[p * D] + D, &PB[p * D]);
        stall[p] = 0;
      } else {
        ++stall[p];
      }
      if (pbest_val[p] < gbest_val) {
        gbest_val = pbest_val[p];
        gbest = pbest[p];
        std::copy(&PB[p * D], &PB[p * D] + D, G.begin());
      }
    }
    hist_mean[it] = finite > 0 ? sum / finite : detail::kInf;
    // Certify the global best. gnep's PSO follows exact best responses from it (the deviations J
    // finds steer the swarm); the paper's checks only profiles whose J_hat reached 0.
    const bool changed = !checked_any || !detail::same_profile(gbest, last_checked, n);
    if (changed && std::isfinite(gbest_val) && (!paper || gbest_val <= opt.tolerance)) {
      checked_any = true;
      last_checked = gbest;
      Profile cand = gbest, br{};
      std::array<double, kMaxAgents> gains{};
      const int chain = paper ? 1 : 8 * n;
      for (int step = 0; step < chain && !crit.stopped(); ++step) {
        double j;
        if (!exact_j(cand, !paper, &j, &br, &gains)) break;
        note_exact(cand, j);
        if (j <= opt.tolerance) {
          certified = true;
          if (select_limit < 0) select_limit = n_eq;
          break;
        }
        if (paper || !std::isfinite(j)) break;
        if (step > 0 && detail::same_profile(cand, gbest, n)) break;  // back where it started: a cycle
        int worst = 0;
        for (int i = 1; i < n; ++i)
          if (gains[i] > gains[worst]) worst = i;
        cand[worst] = br[worst];
      }
      if (!paper && !certified) exact_mode = true;
      if (!paper && !detail::same_profile(cand, gbest, n)) {
        // Move the global best to where the best responses led; its J bounds its J_hat.
        const double jc = detail::same_profile(cand, best_exact, n) ? best_exact_j : detail::kInf;
        if (jc < gbest_val || certified) {
          gbest = cand;
          gbest_val = std::min(jc, gbest_val);
          to_position(cand, G.data());
          last_checked = cand;
        }
      }
    }
    hist_best[it] = gbest_val;
    hist_exact[it] = best_exact_j;
    hist_evals[it] = crit.evaluations();
    hist_n = it + 1;
    if (certified && !opt.collect_equilibria) { ++it; break; }
    // After the first certificate (so that the search up to it, and the profile returned, are those
    // of the solve without collecting), certify particles whose J_hat is 0, a few per iteration.
    if (opt.collect_equilibria && certified) {
      int checks = 0;
      for (int p = 0; p < P && checks < 4 && n_eq < opt.max_equilibria; ++p) {
        if (cur_val[p] > opt.tolerance) continue;
        bool known = false;
        for (int e = 0; e < n_eq && !known; ++e) known = detail::same_profile(eq[e], cur[p], n);
        if (known) continue;
        ++checks;
        double j;
        if (!exact_j(cur[p], !paper, &j, nullptr, nullptr)) break;
        note_exact(cur[p], j);
      }
    }
    // Velocity and position update (the paper's Eq. update), plus gnep's pull to the deviations.
    // In exact mode a particle stuck for kStallLimit iterations restarts anywhere (exploration).
    constexpr int kStallLimit = 4;
    for (int p = 0; p < P; ++p) {
      if (exact_mode && stall[p] >= kStallLimit) {
        for (std::size_t d = 0; d < D; ++d) {
          X[p * D + d] = rng[p].uniform() * (dim_size[d] - 1);
          V[p * D + d] = 0.0;
        }
        stall[p] = 0;
        continue;
      }
      Profile dv = dev[p];
      double dpos[3 * kMaxAgents];
      if (!paper) to_position(dv, dpos);
      for (std::size_t d = 0; d < D; ++d) {
        const std::size_t q = p * D + d;
        const double r1 = rng[p].uniform(), r2 = rng[p].uniform();
        double v = opt.omega * V[q] + opt.c1 * r1 * (PB[q] - X[q]) + opt.c2 * r2 * (G[d] - X[q]);
        if (!paper) v += opt.c_dev * rng[p].uniform() * (dpos[d] - X[q]);
        const double vmax = 0.5 * dim_size[d];
        v = std::clamp(v, -vmax, vmax);
        double x = X[q] + v;
        const double top = dim_size[d] - 1;
        if (x < 0.0) { x = 0.0; v = 0.0; }
        if (x > top) { x = top; v = 0.0; }
        X[q] = x;
        V[q] = v;
      }
    }
  }
  res.iterations = it;
  // Without a certificate, report the exact J of the best profile (computed now if need be).
  if (n_eq == 0 && std::isfinite(gbest_val) && !crit.stopped()) {
    if (!(checked_any && detail::same_profile(gbest, best_exact, n))) {
      double j;
      if (exact_j(gbest, true, &j, nullptr, nullptr)) note_exact(gbest, j);
    }
  }
  res.j_hat = gbest_val;
  if (n_eq == 0 && !std::isfinite(best_exact_j)) res.profile = gbest;
  return res;
}

template <class Game>
SolveResult BasicSolver<Game>::Impl::run_ibr(const Game&, const SolveRequest& req, SolveResult& res) noexcept {
  Profile s = req.warm_start != nullptr ? *req.warm_start : unary_best();
  int rounds = 0;
  bool stable = false;
  for (; rounds < opt.max_ibr_rounds && !stable; ++rounds) {
    stable = true;
    for (int i = 0; i < n; ++i) {
      if (crit.past_deadline()) break;
      int k = -1;
      double best;
      if (!crit.best_response(0, s, i, false, &best, &k)) break;
      if (k >= 0 && best < crit.cost(0, s, i, s[i])) {
        s[i] = k;
        stable = false;
      }
    }
    if (crit.stopped()) break;
  }
  res.iterations = rounds;
  if (!crit.stopped()) {
    double j;
    if (exact_j(s, false, &j, nullptr, nullptr)) note_exact(s, j);
  }
  res.profile = s;
  return res;
}

template <class Game>
SolveResult BasicSolver<Game>::Impl::run_exhaustive(SolveResult& res) noexcept {
  // Every profile, in mixed radix (agent 0's index changes fastest, as in Gambit's .nfg). The
  // best-response table caches only minima computed to the end; a cut stops the scan there.
  std::int64_t total = 1;
  for (int i = 0; i < n; ++i) total *= K[i];
  std::fill(br_table.begin(), br_table.end(), std::numeric_limits<double>::quiet_NaN());
  Profile s{};
  std::int64_t checked = 0;
  for (std::int64_t idx = 0; idx < total && !crit.stopped(); ++idx) {
    if ((idx & 255) == 0 && crit.past_deadline()) break;
    if (crit.feasible(0, s)) {
      double j = 0.0;
      bool complete = true;
      for (int i = 0; i < n && complete; ++i) {
        // Index of s_-i among the others' profiles.
        std::int64_t o = 0, mul = 1;
        for (int a = 0; a < n; ++a) {
          if (a == i) continue;
          o += s[a] * mul;
          mul *= K[a];
        }
        double& m = br_table[static_cast<std::size_t>(br_offset[i] + o)];
        if (std::isnan(m)) {
          int k;
          double min;
          complete = crit.best_response(0, s, i, false, &min, &k);
          if (complete) m = min;
        }
        if (complete) j += std::max(crit.cost(0, s, i, s[i]) - m, 0.0);
      }
      if (!complete || crit.stopped()) break;
      note_exact(s, j);
    }
    ++checked;
    for (int i = 0; i < n; ++i) {  // next profile
      if (++s[i] < K[i]) break;
      s[i] = 0;
    }
  }
  res.iterations = static_cast<int>(std::min<std::int64_t>(checked, 0x7fffffff));
  return res;
}

template <class Game>
void BasicSolver<Game>::Impl::finish(SolveResult& res, Clock::time_point start) noexcept {
  res.evaluations = crit.evaluations();
  res.work = crit.lookups();
  res.cut_short = crit.stopped();
  res.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (crit.stop_reason() == detail::StopReason::kInvalidGame) {  // nothing of this solve holds
    res.status = SolveStatus::kInvalidInput;
    res.profile = Profile{};
    res.j_exact = res.j_hat = detail::kInf;
    res.num_equilibria = n_eq = 0;
    return;
  }
  res.num_equilibria = n_eq;
  if (n_eq > 0) {
    int stored = std::min(n_eq, opt.max_equilibria);
    if (select_limit > 0) stored = std::min(stored, select_limit);
    int pick = 0;
    for (int e = 1; e < stored; ++e) {
      if (opt.selection == SelectionRule::kMinTotalCost && eq_total[e] < eq_total[pick]) pick = e;
      if (opt.selection == SelectionRule::kMinEgoCost && eq_ego[e] < eq_ego[pick]) pick = e;
    }
    res.profile = eq[pick];
    res.status = SolveStatus::kCertified;
  } else if (std::isfinite(best_exact_j)) {
    res.profile = best_exact;
    res.status = crit.stopped() ? SolveStatus::kDeadline : SolveStatus::kApproximate;
  } else {
    res.status = crit.stopped() ? SolveStatus::kDeadline : SolveStatus::kInfeasible;
  }
  // Exact J of the answer, as computed (to the end) when it was evaluated.
  res.j_exact = detail::kInf;
  if (n_eq > 0) {
    for (int e = 0; e < std::min(n_eq, opt.max_equilibria); ++e)
      if (detail::same_profile(eq[e], res.profile, n)) res.j_exact = eq_j[e];
  } else if (std::isfinite(best_exact_j)) {
    res.j_exact = best_exact_j;
  }
  for (int i = 0; i < n; ++i) res.cost[i] = crit.cost(0, res.profile, i, res.profile[i]);
  if (opt.kind == SolverKind::kIbr || opt.kind == SolverKind::kExhaustive) res.j_hat = res.j_exact;
}

// ---- BasicSolver ------------------------------------------------------------------------------

template <class Game>
Expected<BasicSolver<Game>> BasicSolver<Game>::create(const Game& game, const SolverOptions& o) {
  const int n = game.num_agents();
  if (n < 2 || n > kMaxAgents)
    return make_error(Errc::kOutOfRange, "game: the solvers take 2.." + std::to_string(kMaxAgents) + " agents");
  if (o.threads < 1 || o.threads > 2) return make_error(Errc::kOutOfRange, "options.threads: must be 1 or 2");
  if (o.particles < 1 || o.particles > 4096) return make_error(Errc::kOutOfRange, "options.particles: must be 1..4096");
  if (o.max_iterations < 1 || o.max_iterations > 1000000)
    return make_error(Errc::kOutOfRange, "options.max_iterations: must be 1..1e6");
  if (o.sample_size < 1 || o.sample_size > 100000) return make_error(Errc::kOutOfRange, "options.sample_size: must be >= 1");
  if (o.elite_size < 0 || o.elite_size > o.sample_size)
    return make_error(Errc::kOutOfRange, "options.elite_size: must be in [0, sample_size]");
  if (!all_finite(o.omega, o.c1, o.c2, o.c_dev, o.tolerance))
    return make_error(Errc::kNonFinite, "options: omega, c1, c2, c_dev and tolerance must be finite");
  if (o.omega < 0 || o.c1 < 0 || o.c2 < 0 || o.c_dev < 0 || o.tolerance < 0)
    return make_error(Errc::kOutOfRange, "options: omega, c1, c2, c_dev and tolerance must be >= 0");
  if (o.max_equilibria < 1 || o.max_equilibria > 10000000)
    return make_error(Errc::kOutOfRange, "options.max_equilibria: must be 1..1e7");
  if (o.ego < 0 || o.ego >= n) return make_error(Errc::kOutOfRange, "options.ego: must name an agent");
  if (o.max_ibr_rounds < 1) return make_error(Errc::kOutOfRange, "options.max_ibr_rounds: must be >= 1");
  BasicSolver s;
  s.impl_ = std::make_unique<Impl>(o.threads == 2);
  Impl& m = *s.impl_;
  m.opt = o;
  m.n = n;
  std::int64_t total = 1;
  for (int i = 0; i < n; ++i) {
    m.K[i] = game.num_strategies(i);
    if (m.K[i] < 1) return make_error(Errc::kEmptyGrid, "game: agent " + std::to_string(i) + " has no strategy");
    total = std::min<std::int64_t>(total * m.K[i], std::int64_t{1} << 40);
    for (int d = 0; d < game.num_axes(i); ++d) {
      m.dim_agent[m.dims] = i;
      m.dim_size[m.dims] = game.axis_size(i, d);
      m.dim_stride[m.dims] = game.axis_stride(i, d);
      ++m.dims;
    }
  }
  m.crit.setup(game);
  if (o.kind == SolverKind::kExhaustive) {
    if (total > 50'000'000) return make_error(Errc::kCapacityExceeded, "exhaustive: more than 5e7 profiles");
    std::int64_t off = 0;
    for (int i = 0; i < n; ++i) {
      m.br_offset[i] = off;
      off += total / m.K[i];
    }
    m.br_table.assign(static_cast<std::size_t>(off), 0.0);
  }
  m.P = (o.kind == SolverKind::kPso || o.kind == SolverKind::kPsoPaper) ? o.particles : 0;
  const std::size_t pd = static_cast<std::size_t>(m.P) * m.dims;
  m.X.assign(pd, 0.0);
  m.V.assign(pd, 0.0);
  m.PB.assign(pd, 0.0);
  m.G.assign(static_cast<std::size_t>(m.dims), 0.0);
  m.cur_val.assign(m.P, 0.0);
  m.pbest_val.assign(m.P, 0.0);
  m.stall.assign(m.P, 0);
  m.cur.assign(m.P, Profile{});
  m.pbest.assign(m.P, Profile{});
  m.dev.assign(m.P, Profile{});
  m.rng.assign(m.P, Rng{});
  m.hist_best.assign(o.max_iterations, 0.0);
  m.hist_mean.assign(o.max_iterations, 0.0);
  m.hist_exact.assign(o.max_iterations, 0.0);
  m.hist_evals.assign(o.max_iterations, 0);
  m.eq.assign(o.max_equilibria, Profile{});
  m.eq_total.assign(o.max_equilibria, 0.0);
  m.eq_ego.assign(o.max_equilibria, 0.0);
  m.eq_j.assign(o.max_equilibria, 0.0);
  return s;
}

template <class Game>
SolveResult BasicSolver<Game>::solve(const Game& game, const SolveRequest& req) noexcept {
  const Clock::time_point start = Clock::now();
  Impl& m = *impl_;
  SolveResult res;
  res.num_agents = m.n;
  res.status = SolveStatus::kInvalidInput;
  res.j_exact = detail::kInf;
  res.j_hat = detail::kInf;
  m.hist_n = 0;
  m.n_eq = 0;
  m.select_limit = -1;
  m.best_exact_j = detail::kInf;
  bool ok = game.num_agents() == m.n;
  for (int i = 0; ok && i < m.n; ++i) ok = game.num_strategies(i) == m.K[i];
  if (ok && req.warm_start != nullptr)
    for (int i = 0; i < m.n; ++i) ok = ok && (*req.warm_start)[i] >= 0 && (*req.warm_start)[i] < m.K[i];
  if (!ok || req.work_budget < 0) return res;
  m.crit.begin(game, req.deadline, req.work_budget);
  if (m.crit.stop_reason() == detail::StopReason::kInvalidGame) {
    m.finish(res, start);
    return res;
  }
  switch (m.opt.kind) {
    case SolverKind::kPso:
    case SolverKind::kPsoPaper: m.run_pso(game, req, res); break;
    case SolverKind::kIbr: m.run_ibr(game, req, res); break;
    case SolverKind::kExhaustive: m.run_exhaustive(res); break;
  }
  m.finish(res, start);
  m.worker.park();
  return res;
}

template <class Game>
BasicSolver<Game>::BasicSolver(BasicSolver&&) noexcept = default;
template <class Game>
BasicSolver<Game>& BasicSolver<Game>::operator=(BasicSolver&&) noexcept = default;
template <class Game>
BasicSolver<Game>::~BasicSolver() = default;

template <class Game>
const SolverOptions& BasicSolver<Game>::options() const noexcept { return impl_->opt; }
template <class Game>
int BasicSolver<Game>::history_size() const noexcept { return impl_->hist_n; }
template <class Game>
const double* BasicSolver<Game>::history_best() const noexcept { return impl_->hist_best.data(); }
template <class Game>
const double* BasicSolver<Game>::history_mean() const noexcept { return impl_->hist_mean.data(); }
template <class Game>
const double* BasicSolver<Game>::history_exact() const noexcept { return impl_->hist_exact.data(); }
template <class Game>
const std::int64_t* BasicSolver<Game>::history_evaluations() const noexcept { return impl_->hist_evals.data(); }
template <class Game>
int BasicSolver<Game>::num_equilibria() const noexcept { return std::min(impl_->n_eq, impl_->opt.max_equilibria); }
template <class Game>
const Profile& BasicSolver<Game>::equilibrium(int e) const noexcept { return impl_->eq[e]; }
template <class Game>
std::size_t BasicSolver<Game>::workspace_bytes() const noexcept {
  const Impl& m = *impl_;
  return sizeof(Impl) + m.crit.bytes() + (m.X.size() + m.V.size() + m.PB.size() + m.G.size()) * sizeof(double) +
         (m.cur_val.size() + m.pbest_val.size() + m.stall.size() + m.hist_best.size() + m.hist_mean.size() + m.hist_exact.size() + m.hist_evals.size() + m.eq_total.size() +
          m.eq_ego.size() + m.eq_j.size() + m.br_table.size()) * sizeof(double) +
         (m.cur.size() + m.pbest.size() + m.dev.size() + m.eq.size()) * sizeof(Profile) + m.rng.size() * sizeof(Rng);
}

template <class Game>
double exact_criterion(const Game& game, const Profile& s) noexcept {
  // Direct evaluation, no memo, no pruning: the tests' reference for J.
  const int n = game.num_agents();
  auto cost = [&](int i, int k, const Profile& p) {
    if (!game.unary_feasible(i, k)) return detail::kInf;
    double q = game.unary_cost(i, k);
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      double ci, cj;
      const bool ok = i < j ? game.pair_costs(i, j, k, p[j], &ci, &cj) : game.pair_costs(j, i, p[j], k, &cj, &ci);
      if (!ok) return detail::kInf;
      q += ci;
    }
    return q;
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double a, b;
      if (!game.unary_feasible(i, s[i]) || !game.pair_costs(i, j, s[i], s[j], &a, &b)) return detail::kInf;
    }
  double J = 0.0;
  for (int i = 0; i < n; ++i) {
    const double q = cost(i, s[i], s);
    if (!std::isfinite(q)) return detail::kInf;
    double best = detail::kInf;
    for (int k = 0; k < game.num_strategies(i); ++k) best = std::min(best, cost(i, k, s));
    J += std::max(q - best, 0.0);
  }
  return J;
}

}  // namespace gnep
