// The costs, deviations and criteria a solver evaluates, over the pair memo:
//   Q_i(k, s_-i)          cost of agent i playing k against the others' strategies in s,
//   min_k Q_i(k, s_-i)    over k feasible against s_-i (exact best response; pruned by U_i),
//   J(s)                  sum_i max(0, Q_i(s) - min_k Q_i(k, s_-i)), +inf if s is infeasible,
//   J_hat(s)              the same with the min over sampled deviations S_hat_i (a lower bound).
// Pruning is exact because every interaction cost is >= 0: Q_i(k, .) >= U_i(k). A Game declares
// that with `interaction_costs_nonnegative()` returning true (GameModel and TableGame do,
// and enforce it where data enters); a Game that does not declare it is never pruned: every best
// response scans the whole grid. Checked again here on every cost the game returns: a NaN
// interaction cost of a feasible pair, a negative one in a game that declared them >= 0, or a
// non-finite unary cost of a feasible strategy stops the solve as invalid input.
// A solve stops early at the caller's deadline or work budget; a best response cut short says so
// (returns false) and nothing computed from it may be recorded as exact.
#pragma once

#include "gnep/solver/detail/bound_game.hpp"
#include "gnep/solver/detail/pair_memo.hpp"
#include "gnep/rng.hpp"
#include "gnep/solver/solver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace gnep::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline bool same_profile(const Profile& a, const Profile& b, int n) noexcept {
  for (int i = 0; i < n; ++i)
    if (a[i] != b[i]) return false;
  return true;
}

// Counters of one thread: plain, written and read by that thread only while a solve runs (read
// by the caller after a parallel region, which the worker's hand-off orders); the lookups are
// published to `published` at each deadline check, where the other thread reads them.
struct alignas(64) ThreadCounter {
  std::int64_t evaluations = 0;  // unique pair evaluations (memo entries computed)
  std::int64_t lookups = 0;      // pair-cost lookups, memo hits included (the work budget's unit)
  std::atomic<std::int64_t> published{0};
};

// Why a solve stopped before its own end.
enum class StopReason : std::uint8_t { kNone = 0, kDeadline = 1, kBudget = 2, kInvalidGame = 3 };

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
  // work_budget: pair-cost lookups after which the solve stops as at a deadline (0: none).
  void begin(const Game& game, Clock::time_point deadline, std::int64_t work_budget) noexcept {
    game_ = &game;
    deadline_ = deadline;
    budget_ = work_budget;
    prunable_ = prunable(game);
    stop_.store(static_cast<std::uint8_t>(StopReason::kNone), std::memory_order_relaxed);
    memo_.begin_generation();
    for (auto& c : counters_) {
      c.evaluations = c.lookups = 0;
      c.published.store(0, std::memory_order_relaxed);
    }
    for (int i = 0; i < n_; ++i) {
      int m = 0;
      const int K = game.num_strategies(i);
      for (int k = 0; k < K; ++k) {
        if (!game.unary_feasible(i, k)) continue;
        if (!std::isfinite(game.unary_cost(i, k))) {  // no order, no bound: refuse the game
          stop(StopReason::kInvalidGame);
          feasible_count_[i] = 0;
          return;
        }
        order_[i][m++] = k;
      }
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
  // Both threads' counts: call from the caller's thread outside a parallel region.
  std::int64_t evaluations() const noexcept { return counters_[0].evaluations + counters_[1].evaluations; }
  std::int64_t lookups() const noexcept { return counters_[0].lookups + counters_[1].lookups; }
  StopReason stop_reason() const noexcept { return static_cast<StopReason>(stop_.load(std::memory_order_relaxed)); }
  bool stopped() const noexcept { return stop_reason() != StopReason::kNone; }
  // Records why the solve stops; an invalid game overrides a deadline or budget.
  void stop(StopReason r) noexcept {
    if (r == StopReason::kInvalidGame) {
      stop_.store(static_cast<std::uint8_t>(r), std::memory_order_relaxed);
      return;
    }
    std::uint8_t none = 0;
    stop_.compare_exchange_strong(none, static_cast<std::uint8_t>(r), std::memory_order_relaxed);
  }
  // True once the solve must stop: already stopped, the deadline passed or the budget is spent
  // (this thread's lookups and the other's as last published). tid: the calling thread.
  bool past_deadline(int tid) noexcept {
    if (stopped()) return true;
    if (budget_ > 0) {
      ThreadCounter& own = counters_[tid];
      own.published.store(own.lookups, std::memory_order_relaxed);
      if (own.lookups + counters_[1 - tid].published.load(std::memory_order_relaxed) >= budget_) stop(StopReason::kBudget);
    }
    if (!stopped() && Clock::now() >= deadline_) stop(StopReason::kDeadline);
    return stopped();
  }
  std::size_t bytes() const noexcept {
    std::size_t b = memo_.bytes();
    for (int i = 0; i < n_; ++i) b += order_[i].size() * sizeof(int);
    return b;
  }

  // Pair (i, j) costs seen from agent i, with i's strategy ki and j's kj (any order of i, j).
  bool pair_cost(int tid, int i, int ki, int j, int kj, double* cost) noexcept {
    ++counters_[tid].lookups;
    const PairValue v = i < j ? memo_.get(*game_, i, j, ki, kj, &counters_[tid].evaluations)
                              : memo_.get(*game_, j, i, kj, ki, &counters_[tid].evaluations);
    if (!v.feasible) return false;
    const bool bad = prunable_ ? !(v.cost_i >= 0.0) || !(v.cost_j >= 0.0) : std::isnan(v.cost_i) || std::isnan(v.cost_j);
    if (bad) {  // NaN, or negative where pruning relies on >= 0
      stop(StopReason::kInvalidGame);
      return false;
    }
    *cost = i < j ? v.cost_i : v.cost_j;
    return true;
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

  // min over feasible k of Q_i(k, s_-i) into *min (+inf: none), and the first k attaining it in
  // scan order into *best_k (-1: none). With prune, scans by increasing U_i and stops once
  // U_i(k) >= the best cost (exact). The clock (and budget) is read before the 1st, 33rd, ...
  // strategy. Returns false if the deadline or budget cut the scan short:
  // then *min is only an upper bound of the true minimum and must not be used as exact.
  bool best_response(int tid, const Profile& s, int i, bool prune, double* min, int* best_k) noexcept {
    double best = kInf;
    int arg = -1;
    bool complete = true;
    if (prune && prunable_) {
      const int m = feasible_count_[i];
      for (int r = 0; r < m; ++r) {
        const int k = order_[i][r];
        if (game_->unary_cost(i, k) >= best) break;
        if ((r & 31) == 0 && past_deadline(tid)) { complete = false; break; }
        const double q = cost(tid, s, i, k);
        if (q < best) { best = q; arg = k; }
      }
    } else {  // the plain scan, in index order
      const int K = game_->num_strategies(i);
      for (int k = 0; k < K; ++k) {
        if ((k & 31) == 0 && past_deadline(tid)) { complete = false; break; }
        const double q = cost(tid, s, i, k);
        if (q < best) { best = q; arg = k; }
      }
    }
    *min = best;
    *best_k = arg;
    return complete && stop_reason() != StopReason::kInvalidGame;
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
  std::int64_t budget_ = 0;
  bool prunable_ = false;
  std::atomic<std::uint8_t> stop_{0};
};

}  // namespace gnep::detail
