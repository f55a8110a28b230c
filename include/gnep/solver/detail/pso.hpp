// The particle swarm over the strategy grids (one coordinate per grid axis of every agent), run
// with a policy: gnep's PSO (elite samples, a particle at the cheapest strategies, a pull towards
// the best sampled deviation, exact best responses followed from the global best, exact J once
// they cycle) or the paper's plain PSO (Sec. IV: random samples, a certificate only where J_hat
// reached 0). Buffers are sized once in setup; run never allocates.
#pragma once

#include "gnep/solver/detail/certificate.hpp"
#include "gnep/rng.hpp"

#include <cmath>
#include <vector>

namespace gnep::detail {

struct GnepPso {
  static constexpr bool kElites = true;          // S_hat_i starts with the lowest-U strategies
  static constexpr bool kSeedCheapest = true;    // a particle at every agent's cheapest strategy
  static constexpr bool kFollowBestResponses = true;  // pruned certificate chain; exact J once it cycles
  static constexpr bool kSteer = true;           // velocity pull towards the best sampled deviation
};
struct PaperPso {
  static constexpr bool kElites = false;
  static constexpr bool kSeedCheapest = false;
  static constexpr bool kFollowBestResponses = false;  // one unpruned check, only where J_hat = 0
  static constexpr bool kSteer = false;
};

template <class Game>
class Swarm {
 public:
  // Sizes positions, velocities, bests and the history for `particles` particles on the game's axes.
  void setup(const Game& game, int n, int particles, int max_iterations) {
    dims_ = 0;
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < game.num_axes(i); ++d) {
        agent_[dims_] = i;
        size_[dims_] = game.axis_size(i, d);
        stride_[dims_] = game.axis_stride(i, d);
        ++dims_;
      }
    P_ = particles;
    const std::size_t pd = static_cast<std::size_t>(P_) * dims_;
    X_.assign(pd, 0.0);
    V_.assign(pd, 0.0);
    PB_.assign(pd, 0.0);
    G_.assign(static_cast<std::size_t>(dims_), 0.0);
    cur_val_.assign(P_, 0.0);
    pbest_val_.assign(P_, 0.0);
    stall_.assign(P_, 0);
    cur_.assign(P_, Profile{});
    pbest_.assign(P_, Profile{});
    dev_.assign(P_, Profile{});
    rng_.assign(P_, Rng{});
    hist_best.assign(max_iterations, 0.0);
    hist_mean.assign(max_iterations, 0.0);
    hist_exact.assign(max_iterations, 0.0);
    hist_evals.assign(max_iterations, 0);
  }

  template <class Policy>
  void run(SolverCore<Game>& core, const SolveRequest& req, SolveResult& res) noexcept {
    core_ = &core;
    elites_ = Policy::kElites ? core.opt.elite_size : 0;
    init<Policy>(req);
    int it = 0;
    for (; it < core.opt.max_iterations; ++it) {
      if (core.crit.past_deadline(0)) break;
      core.worker.run(&evaluate_task, this, P_);
      if (core.crit.stopped()) break;  // some values may be partial: discard the whole iteration
      hist_mean[it] = update_bests();
      certify_global_best<Policy>();
      hist_best[it] = gbest_val_;
      hist_exact[it] = core.record.best_j;
      hist_evals[it] = core.crit.evaluations();
      hist_n = it + 1;
      if (certified_ && !core.opt.collect_equilibria) { ++it; break; }
      if (core.opt.collect_equilibria && certified_) collect<Policy>();
      move<Policy>();
    }
    res.iterations = it;
    // Without a certificate, report the exact J of the best profile (computed now if need be).
    if (core.record.count == 0 && std::isfinite(gbest_val_) && !core.crit.stopped()) {
      if (!(checked_any_ && same_profile(gbest_, core.record.best, core.n))) {
        double j;
        if (core.exact_j(gbest_, true, &j, nullptr, nullptr)) core.note_exact(gbest_, j);
      }
    }
    res.j_hat = gbest_val_;
    if (core.record.count == 0 && !std::isfinite(core.record.best_j)) res.profile = gbest_;
  }

  std::size_t bytes() const noexcept {
    return (X_.size() + V_.size() + PB_.size() + G_.size() + cur_val_.size() + pbest_val_.size() + stall_.size() +
            hist_best.size() + hist_mean.size() + hist_exact.size() + hist_evals.size()) * sizeof(double) +
           (cur_.size() + pbest_.size() + dev_.size()) * sizeof(Profile) + rng_.size() * sizeof(Rng);
  }

  // Convergence profile of the last run, per iteration.
  std::vector<double> hist_best, hist_mean, hist_exact;
  std::vector<std::int64_t> hist_evals;
  int hist_n = 0;

 private:
  Profile to_profile(const double* x) const noexcept {
    Profile p{};
    for (int d = 0; d < dims_; ++d) {
      const int idx = std::clamp(static_cast<int>(std::lround(x[d])), 0, size_[d] - 1);
      p[agent_[d]] += idx * stride_[d];
    }
    return p;
  }
  void to_position(const Profile& p, double* x) const noexcept {
    for (int d = 0; d < dims_; ++d) x[d] = static_cast<double>((p[agent_[d]] / stride_[d]) % size_[d]);
  }
  double* x(int p) noexcept { return &X_[static_cast<std::size_t>(p) * dims_]; }

  // Uniform in the grid's box; particle 0 at the warm start, then (gnep) one at the cheapest
  // strategies. Nothing carries over from the previous solve.
  template <class Policy>
  void init(const SolveRequest& req) noexcept {
    const std::size_t D = static_cast<std::size_t>(dims_);
    for (int p = 0; p < P_; ++p) {
      rng_[p].seed(req.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(p) + 1);
      for (std::size_t d = 0; d < D; ++d) {
        X_[p * D + d] = rng_[p].uniform() * (size_[d] - 1);
        V_[p * D + d] = (rng_[p].uniform() - 0.5) * 0.5 * (size_[d] - 1);
      }
      pbest_val_[p] = kInf;
    }
    int seeded = 0;
    if (req.warm_start != nullptr) {
      to_position(*req.warm_start, x(0));
      ++seeded;
    }
    if (Policy::kSeedCheapest && seeded < P_) to_position(core_->unary_best(), x(seeded));
    std::copy(X_.begin(), X_.end(), PB_.begin());
    std::copy(X_.begin(), X_.begin() + static_cast<std::ptrdiff_t>(D), G_.begin());
    for (int p = 0; p < P_; ++p) {
      pbest_[p] = cur_[p] = dev_[p] = to_profile(x(p));
      stall_[p] = 0;
    }
    gbest_ = pbest_[0];
    gbest_val_ = kInf;
    exact_mode_ = false;
    checked_any_ = certified_ = false;
    last_checked_ = Profile{};
  }

  // One particle's value (a parallel chunk): J_hat with its best sampled deviation, or in exact
  // mode J with the exact best responses. NaN when the solve was stopped (the iteration is dropped).
  static void evaluate_task(void* ctx, int p, int thread) noexcept {
    auto* self = static_cast<Swarm*>(ctx);
    SolverCore<Game>& core = *self->core_;
    self->cur_[p] = self->to_profile(self->x(p));
    if (core.crit.past_deadline(thread)) {
      self->cur_val_[p] = kNaN;
      return;
    }
    if (self->exact_mode_) {
      self->cur_val_[p] = core.exact_j_local(thread, self->cur_[p], &self->dev_[p]);
      return;
    }
    self->cur_val_[p] = core.crit.sampled(thread, self->cur_[p], core.opt.sample_size, self->elites_, self->rng_[p],
                                          &self->dev_[p]);
  }

  // Personal and global bests after an evaluation; returns the swarm's mean finite value.
  double update_bests() noexcept {
    const std::size_t D = static_cast<std::size_t>(dims_);
    double sum = 0.0;
    int finite = 0;
    for (int p = 0; p < P_; ++p) {
      if (exact_mode_) core_->note_exact(cur_[p], cur_val_[p]);
      if (std::isfinite(cur_val_[p])) { sum += cur_val_[p]; ++finite; }
      if (cur_val_[p] < pbest_val_[p]) {
        pbest_val_[p] = cur_val_[p];
        pbest_[p] = cur_[p];
        std::copy(x(p), x(p) + D, &PB_[p * D]);
        stall_[p] = 0;
      } else {
        ++stall_[p];
      }
      if (pbest_val_[p] < gbest_val_) {
        gbest_val_ = pbest_val_[p];
        gbest_ = pbest_[p];
        std::copy(&PB_[p * D], &PB_[p * D] + D, G_.begin());
      }
    }
    return finite > 0 ? sum / finite : kInf;
  }

  // Certifies the global best when it changed. gnep follows exact best responses from it (the
  // worst deviator moves) and moves the global best to where they led; the paper checks it once,
  // only where J_hat reached 0.
  template <class Policy>
  void certify_global_best() noexcept {
    SolverCore<Game>& core = *core_;
    const int n = core.n;
    const bool changed = !checked_any_ || !same_profile(gbest_, last_checked_, n);
    if (!changed || !std::isfinite(gbest_val_)) return;
    if (!Policy::kFollowBestResponses && !(gbest_val_ <= core.opt.tolerance)) return;
    checked_any_ = true;
    last_checked_ = gbest_;
    Profile cand = gbest_, br{};
    std::array<double, kMaxAgents> gains{};
    const int chain = Policy::kFollowBestResponses ? 8 * n : 1;
    for (int step = 0; step < chain && !core.crit.stopped(); ++step) {
      double j;
      if (!core.exact_j(cand, Policy::kFollowBestResponses, &j, &br, &gains)) break;
      core.note_exact(cand, j);
      if (j <= core.opt.tolerance) {
        certified_ = true;
        if (core.record.select_limit < 0) core.record.select_limit = core.record.count;
        break;
      }
      if (!Policy::kFollowBestResponses || !std::isfinite(j)) break;
      if (step > 0 && same_profile(cand, gbest_, n)) break;  // back where it started: a cycle
      int worst = 0;
      for (int i = 1; i < n; ++i)
        if (gains[i] > gains[worst]) worst = i;
      cand[worst] = br[worst];
    }
    if (!Policy::kFollowBestResponses) return;
    if (!certified_) exact_mode_ = true;
    if (!same_profile(cand, gbest_, n)) {  // its J bounds its J_hat
      const double jc = same_profile(cand, core.record.best, n) ? core.record.best_j : kInf;
      if (jc < gbest_val_ || certified_) {
        gbest_ = cand;
        gbest_val_ = std::min(jc, gbest_val_);
        to_position(cand, G_.data());
        last_checked_ = cand;
      }
    }
  }

  // After the first certificate (so that the search up to it, and the profile returned, are those
  // of the solve without collecting): certifies particles whose J_hat is 0, a few per iteration.
  template <class Policy>
  void collect() noexcept {
    SolverCore<Game>& core = *core_;
    int checks = 0;
    for (int p = 0; p < P_ && checks < 4 && core.record.count < core.record.capacity(); ++p) {
      if (cur_val_[p] > core.opt.tolerance) continue;
      if (core.record.contains(cur_[p], core.n)) continue;
      ++checks;
      double j;
      if (!core.exact_j(cur_[p], Policy::kFollowBestResponses, &j, nullptr, nullptr)) break;
      core.note_exact(cur_[p], j);
    }
  }

  // The paper's velocity and position update (Eq. update), plus gnep's pull to the deviations. In
  // exact mode a particle stuck for kStallLimit iterations restarts anywhere (exploration).
  template <class Policy>
  void move() noexcept {
    const SolverOptions& opt = core_->opt;
    const std::size_t D = static_cast<std::size_t>(dims_);
    constexpr int kStallLimit = 4;
    for (int p = 0; p < P_; ++p) {
      if (exact_mode_ && stall_[p] >= kStallLimit) {
        for (std::size_t d = 0; d < D; ++d) {
          X_[p * D + d] = rng_[p].uniform() * (size_[d] - 1);
          V_[p * D + d] = 0.0;
        }
        stall_[p] = 0;
        continue;
      }
      double dpos[3 * kMaxAgents];
      if (Policy::kSteer) to_position(dev_[p], dpos);
      for (std::size_t d = 0; d < D; ++d) {
        const std::size_t q = p * D + d;
        const double r1 = rng_[p].uniform(), r2 = rng_[p].uniform();
        double v = opt.omega * V_[q] + opt.c1 * r1 * (PB_[q] - X_[q]) + opt.c2 * r2 * (G_[d] - X_[q]);
        if (Policy::kSteer) v += opt.c_dev * rng_[p].uniform() * (dpos[d] - X_[q]);
        const double vmax = 0.5 * size_[d];
        v = std::clamp(v, -vmax, vmax);
        double xq = X_[q] + v;
        const double top = size_[d] - 1;
        if (xq < 0.0) { xq = 0.0; v = 0.0; }
        if (xq > top) { xq = top; v = 0.0; }
        X_[q] = xq;
        V_[q] = v;
      }
    }
  }

  SolverCore<Game>* core_ = nullptr;
  int dims_ = 0, P_ = 0, elites_ = 0;
  std::array<int, 3 * kMaxAgents> agent_{}, size_{}, stride_{};
  std::vector<double> X_, V_, PB_, G_;  // P x dims positions, velocities, personal bests; global best
  std::vector<double> cur_val_, pbest_val_;
  std::vector<int> stall_;  // iterations since each particle's personal best improved
  std::vector<Profile> cur_, pbest_, dev_;
  std::vector<Rng> rng_;
  Profile gbest_{}, last_checked_{};
  double gbest_val_ = kInf;
  bool exact_mode_ = false, checked_any_ = false, certified_ = false;
};

}  // namespace gnep::detail
