// The costs, deviations and criteria a solver evaluates, over the pair memo:
//   Q_i(k, s_-i)          cost of agent i playing k against the others' strategies in s,
//   min_k Q_i(k, s_-i)    over k feasible against s_-i (exact best response; pruned by U_i),
//   J(s)                  sum_i max(0, Q_i(s) - min_k Q_i(k, s_-i)), +inf if s is infeasible,
//   J_hat(s)              the same with the min over sampled deviations S_hat_i (a lower bound).
// Pruning is exact because every interaction cost is >= 0: Q_i(k, .) >= U_i(k).
#pragma once

#include "gnep/solver/pair_memo.hpp"
#include "gnep/solver/rng.hpp"
#include "gnep/solver/solver.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <vector>

namespace gnep::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline bool same_profile(const Profile& a, const Profile& b, int n) noexcept {
  for (int i = 0; i < n; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

struct alignas(64) ThreadCounter {
  std::int64_t evaluations = 0;
};

template <class Game>
class Criterion {
 public:
  void setup(const Game& game) {
    n_ = game.num_agents();
    int sizes[kMaxAgents] = {};
    for (int i = 0; i < n_; ++i) {
      sizes[i] = game.num_strategies(i);
      order_[i].assign(static_cast<std::size_t>(sizes[i]), 0);
    }
    memo_.reset_shape(n_, sizes);
  }

  // Per solve: new memo generation, strategies of each agent sorted by unary cost (feasible ones).
  void begin(const Game& game, Clock::time_point deadline) noexcept {
    game_ = &game;
    deadline_ = deadline;
    timed_out_.store(false, std::memory_order_relaxed);
    memo_.begin_generation();
    for (auto& c : counters_) c.evaluations = 0;
    for (int i = 0; i < n_; ++i) {
      int m = 0;
      const int K = game.num_strategies(i);
      for (int k = 0; k < K; ++k)
        if (game.unary_feasible(i, k)) order_[i][m++] = k;
      feasible_count_[i] = m;
      std::sort(order_[i].begin(), order_[i].begin() + m, [&](int a, int b) {
        const double ua = game.unary_cost(i, a), ub = game.unary_cost(i, b);
        return ua < ub || (ua == ub && a < b);
      });
    }
  }

  int agents() const noexcept { return n_; }
  const Game& game() const noexcept { return *game_; }
  int feasible_count(int i) const noexcept { return feasible_count_[i]; }
  int ordered(int i, int r) const noexcept { return order_[i][r]; }
  std::int64_t evaluations() const noexcept { return counters_[0].evaluations + counters_[1].evaluations; }
  bool timed_out() const noexcept { return timed_out_.load(std::memory_order_relaxed); }
  bool past_deadline() noexcept {
    if (timed_out()) return true;
    if (Clock::now() >= deadline_) timed_out_.store(true, std::memory_order_relaxed);
    return timed_out();
  }
  PairMemo& memo() noexcept { return memo_; }
  std::int64_t* counter(int tid) noexcept { return &counters_[tid].evaluations; }
  std::size_t bytes() const noexcept {
    std::size_t b = memo_.bytes();
    for (int i = 0; i < n_; ++i) b += order_[i].size() * sizeof(int);
    return b;
  }

  // Pair (i, j) costs seen from agent i, with i's strategy ki and j's kj (any order of i, j).
  bool pair_cost(int tid, int i, int ki, int j, int kj, double* cost) noexcept {
    if (i < j) {
      const PairValue v = memo_.get(*game_, i, j, ki, kj, &counters_[tid].evaluations);
      *cost = v.cost_i;
      return v.feasible;
    }
    const PairValue v = memo_.get(*game_, j, i, kj, ki, &counters_[tid].evaluations);
    *cost = v.cost_j;
    return v.feasible;
  }

  // Q_i(k, s_-i); +inf when k is infeasible against s_-i.
  double cost(int tid, const Profile& s, int i, int k) noexcept {
    if (!game_->unary_feasible(i, k)) return kInf;
    double q = game_->unary_cost(i, k);
    for (int j = 0; j < n_; ++j) {
      if (j == i) continue;
      double c;
      if (!pair_cost(tid, i, k, j, s[j], &c)) return kInf;
      q += c;
    }
    return q;
  }

  // Every constraint of the profile holds (all unary limits, every pair collision-free).
  bool feasible(int tid, const Profile& s) noexcept {
    for (int i = 0; i < n_; ++i)
      if (!game_->unary_feasible(i, s[i])) return false;
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j) {
        double c;
        if (!pair_cost(tid, i, s[i], j, s[j], &c)) return false;
      }
    return true;
  }

  // min over feasible k of Q_i(k, s_-i), and the first k attaining it in scan order. With prune,
  // scans by increasing U_i and stops once U_i(k) >= the best cost (exact). On timeout, returns
  // what it has and sets timed_out().
  double best_response(int tid, const Profile& s, int i, bool prune, int* best_k) noexcept {
    double best = kInf;
    int arg = -1;
    if (prune) {
      const int m = feasible_count_[i];
      for (int r = 0; r < m; ++r) {
        const int k = order_[i][r];
        if (game_->unary_cost(i, k) >= best) break;
        if ((r & 31) == 31 && past_deadline()) break;
        const double q = cost(tid, s, i, k);
        if (q < best) { best = q; arg = k; }
      }
    } else {  // the plain scan, in index order
      const int K = game_->num_strategies(i);
      for (int k = 0; k < K; ++k) {
        if ((k & 31) == 31 && past_deadline()) break;
        const double q = cost(tid, s, i, k);
        if (q < best) { best = q; arg = k; }
      }
    }
    *best_k = arg;
    return best;
  }

  // J_hat(s) with S_hat_i drawn from rng: the elite_size lowest-U strategies, then uniform draws
  // up to sample_size. dev (optional) receives, per agent, the best sampled deviation (or s_i).
  double sampled(int tid, const Profile& s, int sample_size, int elite_size, Rng& rng, Profile* dev) noexcept {
    if (!feasible(tid, s)) {
      if (dev != nullptr) *dev = s;
      return kInf;
    }
    double total = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double q = cost(tid, s, i, s[i]);
      double gain = 0.0;
      int arg = s[i];
      const int K = game_->num_strategies(i);
      const int elites = std::min(elite_size, feasible_count_[i]);
      for (int r = 0; r < sample_size; ++r) {
        const int k = r < elites ? order_[i][r] : rng.below(K);
        if (k == s[i]) continue;
        const double g = q - cost(tid, s, i, k);  // -inf when k is infeasible
        if (g > gain) { gain = g; arg = k; }
      }
      total += gain;
      if (dev != nullptr) (*dev)[i] = arg;
    }
    return total;
  }

 private:
  const Game* game_ = nullptr;
  int n_ = 0;
  PairMemo memo_;
  std::vector<int> order_[kMaxAgents];
  int feasible_count_[kMaxAgents] = {};
  ThreadCounter counters_[2];
  Clock::time_point deadline_{};
  std::atomic<bool> timed_out_{false};
};

}  // namespace gnep::detail
