// The template implementation of BasicSolver<Model>. Included by src/solver/solver.cpp, which
// pre-instantiates it for GameModel and TableGame; include it to solve another model type (the
// model concept: gnep/solver/solver.hpp). Internally a solve plays a detail::BoundGame, the
// (model, data) pair it was given.
// The rooms: criterion.hpp (Q_i, best responses, J_hat over the memo), certificate.hpp (exact J,
// the equilibria record), pso.hpp (both PSOs as policies), ibr.hpp, exhaustive.hpp.
#pragma once

#include "gnep/solver/detail/bound_game.hpp"
#include "gnep/solver/detail/certificate.hpp"
#include "gnep/solver/detail/exhaustive.hpp"
#include "gnep/solver/detail/ibr.hpp"
#include "gnep/solver/detail/pso.hpp"
#include "gnep/solver/solver.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace gnep {

template <class Model>
struct BasicSolver<Model>::Impl {
  using Game = detail::BoundGame<Model>;
  detail::SolverCore<Game> core;
  detail::Swarm<Game> swarm;
  detail::Enumeration enumeration;

  Impl(bool two_threads, bool adaptive) : core(two_threads, adaptive) {}
  void finish(SolveResult& res, Clock::time_point start) noexcept;
};

template <class Model>
void BasicSolver<Model>::Impl::finish(SolveResult& res, Clock::time_point start) noexcept {
  auto& crit = core.crit;
  auto& record = core.record;
  res.evaluations = crit.evaluations();
  res.work = crit.lookups();
  res.cut_short = crit.stopped();
  res.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (crit.stop_reason() == detail::StopReason::kInvalidGame) {  // nothing of this solve holds
    res.status = SolveStatus::kInvalidInput;
    res.profile = Profile{};
    res.j_exact = res.j_hat = detail::kInf;
    res.num_equilibria = record.count = 0;
    return;
  }
  res.num_equilibria = record.count;
  res.j_exact = detail::kInf;  // the exact J of the answer, as computed (to the end) when it was evaluated
  if (record.count > 0) {
    const int pick = record.pick(core.opt.selection);
    res.profile = record.eq[pick];
    res.j_exact = record.j[pick];
    res.status = SolveStatus::kCertified;
  } else if (std::isfinite(record.best_j)) {
    res.profile = record.best;
    res.j_exact = record.best_j;
    res.status = crit.stopped() ? SolveStatus::kDeadline : SolveStatus::kApproximate;
  } else {
    res.status = crit.stopped() ? SolveStatus::kDeadline : SolveStatus::kInfeasible;
  }
  for (int i = 0; i < core.n; ++i) res.cost[i] = crit.cost(0, res.profile, i, res.profile[i]);
  if (core.opt.kind == SolverKind::kIbr || core.opt.kind == SolverKind::kExhaustive) res.j_hat = res.j_exact;
}

// ---- BasicSolver ------------------------------------------------------------------------------

template <class Model>
Expected<BasicSolver<Model>> BasicSolver<Model>::create(const Model& model, const SolverOptions& o) {
  const detail::BoundGame<Model> game{&model, nullptr};  // sizes only
  const int n = game.num_agents();
  if (n < 2 || n > kMaxAgents)
    return make_error(Errc::kOutOfRange, "game: the solvers take 2.." + std::to_string(kMaxAgents) + " agents");
  if (o.threads < 1 || o.threads > 2) return make_error(Errc::kOutOfRange, "options.threads: must be 1 or 2");
  if (o.worker_priority < 0 || o.worker_priority > 99)
    return make_error(Errc::kOutOfRange, "options.worker_priority: must be 0 (inherit) or a SCHED_FIFO priority 1..99");
  if (o.worker_priority > 0 && o.threads != 2)
    return make_error(Errc::kInvalidArgument, "options.worker_priority: needs threads = 2 (there is no worker)");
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
  s.impl_ = std::make_unique<Impl>(o.threads == 2, o.worker_adaptive);
  Impl& m = *s.impl_;
  if (o.worker_priority > 0) {
    if (const int e = m.core.worker.set_fifo(o.worker_priority); e != 0)
      return make_error(Errc::kNotPermitted, "options.worker_priority: SCHED_FIFO priority " + std::to_string(o.worker_priority) +
                                                 " refused: " + std::strerror(e) +
                                                 " (needs CAP_SYS_NICE or RLIMIT_RTPRIO >= it; 0 keeps the creator's scheduling)");
  }
  m.core.opt = o;
  m.core.n = n;
  for (int i = 0; i < n; ++i) {
    m.core.K[i] = game.num_strategies(i);
    if (m.core.K[i] < 1) return make_error(Errc::kEmptyGrid, "game: agent " + std::to_string(i) + " has no strategy");
  }
  m.core.crit.setup(game);
  if (o.kind == SolverKind::kExhaustive && !m.enumeration.setup(n, m.core.K))
    return make_error(Errc::kCapacityExceeded, "exhaustive: more than 5e7 profiles");
  const bool pso = o.kind == SolverKind::kPso || o.kind == SolverKind::kPsoPaper;
  m.swarm.setup(game, n, pso ? o.particles : 0, o.max_iterations);
  m.core.record.size(o.max_equilibria);
  return s;
}

template <class Model>
SolveResult BasicSolver<Model>::solve(const Model& model, const Data& data, const SolveRequest& req) noexcept {
  const Clock::time_point start = Clock::now();
  const detail::BoundGame<Model> game{&model, &data};  // lives until the solve returns
  Impl& m = *impl_;
  auto& core = m.core;
  SolveResult res;
  res.num_agents = core.n;
  res.status = SolveStatus::kInvalidInput;
  res.j_exact = detail::kInf;
  res.j_hat = detail::kInf;
  m.swarm.hist_n = 0;
  core.record.reset();
  bool ok = game.num_agents() == core.n && detail::data_fits(model, data);
  for (int i = 0; ok && i < core.n; ++i) ok = game.num_strategies(i) == core.K[i];
  if (ok && req.warm_start != nullptr)
    for (int i = 0; i < core.n; ++i) ok = ok && (*req.warm_start)[i] >= 0 && (*req.warm_start)[i] < core.K[i];
  if (!ok || req.work_budget < 0) return res;
  core.crit.begin(game, req.deadline, req.work_budget);
  if (core.crit.stop_reason() == detail::StopReason::kInvalidGame) {
    m.finish(res, start);
    return res;
  }
  switch (core.opt.kind) {
    case SolverKind::kPso: m.swarm.template run<detail::GnepPso>(core, req, res); break;
    case SolverKind::kPsoPaper: m.swarm.template run<detail::PaperPso>(core, req, res); break;
    case SolverKind::kIbr: detail::run_ibr(core, req, res); break;
    case SolverKind::kExhaustive: m.enumeration.run(core, res); break;
  }
  m.finish(res, start);
  core.worker.park();
  return res;
}

template <class Model>
BasicSolver<Model>::BasicSolver(BasicSolver&&) noexcept = default;
template <class Model>
BasicSolver<Model>& BasicSolver<Model>::operator=(BasicSolver&&) noexcept = default;
template <class Model>
BasicSolver<Model>::~BasicSolver() = default;

template <class Model>
const SolverOptions& BasicSolver<Model>::options() const noexcept { return impl_->core.opt; }
template <class Model>
ChunkRunner BasicSolver<Model>::chunk_runner() noexcept {
  ChunkRunner r;
  if (!impl_ || !impl_->core.worker.parallel()) return r;
  r.self = &impl_->core.worker;
  r.run = [](void* self, ChunkRunner::Task task, void* ctx, int chunks) noexcept {
    static_cast<detail::Worker*>(self)->run(task, ctx, chunks);
  };
  return r;
}
template <class Model>
int BasicSolver<Model>::history_size() const noexcept { return impl_->swarm.hist_n; }
template <class Model>
const double* BasicSolver<Model>::history_best() const noexcept { return impl_->swarm.hist_best.data(); }
template <class Model>
const double* BasicSolver<Model>::history_mean() const noexcept { return impl_->swarm.hist_mean.data(); }
template <class Model>
const double* BasicSolver<Model>::history_exact() const noexcept { return impl_->swarm.hist_exact.data(); }
template <class Model>
const std::int64_t* BasicSolver<Model>::history_evaluations() const noexcept { return impl_->swarm.hist_evals.data(); }
template <class Model>
int BasicSolver<Model>::num_equilibria() const noexcept { return impl_->core.record.stored(); }
template <class Model>
const Profile& BasicSolver<Model>::equilibrium(int e) const noexcept { return impl_->core.record.eq[e]; }
template <class Model>
std::size_t BasicSolver<Model>::workspace_bytes() const noexcept {
  const Impl& m = *impl_;
  return sizeof(Impl) + m.core.crit.bytes() + m.swarm.bytes() + m.core.record.bytes() + m.enumeration.bytes();
}

template <class Model>
typename BasicSolver<Model>::WorkerStats BasicSolver<Model>::worker_stats() const noexcept {
  const detail::Worker& w = impl_->core.worker;
  WorkerStats s;
  s.worker_chunks = w.worker_chunks();
  s.stalls = w.stalls();
  s.solves_alone = w.solves_alone();
  s.solves_alone_by_choice = w.solves_by_choice();
  return s;
}

template <class Model>
double exact_criterion(const Model& model, const typename Model::Data& data, const Profile& s) noexcept {
  // Direct evaluation, no memo, no pruning: the tests' reference for J.
  const detail::BoundGame<Model> game{&model, &data};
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
