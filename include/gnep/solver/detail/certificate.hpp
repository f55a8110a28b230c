// What every solver shares: the criterion over the memo, the worker thread, the exact J of a
// profile (computed to the end on both threads, or not at all), and the record of the certified
// equilibria and of the smallest exact J seen. Every J that reaches the record was computed to
// the end; a computation cut by the deadline or the budget is dropped by its caller.
#pragma once

#include "gnep/solver/detail/criterion.hpp"
#include "gnep/solver/detail/worker.hpp"
#include "gnep/solver/solver.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <vector>

namespace gnep::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The distinct certified equilibria of one solve (up to the capacity), with their total and ego
// costs, and the profile of smallest exact J seen.
struct EquilibriumRecord {
  std::vector<Profile> eq;
  std::vector<double> total, ego, j;
  int count = 0;          // distinct certified equilibria found (may exceed the capacity)
  int select_limit = -1;  // the selection considers the first select_limit of them; -1: all
  Profile best{};
  double best_j = kInf;

  void size(int capacity) {
    eq.assign(capacity, Profile{});
    total.assign(capacity, 0.0);
    ego.assign(capacity, 0.0);
    j.assign(capacity, 0.0);
  }
  void reset() noexcept {
    count = 0;
    select_limit = -1;
    best_j = kInf;
  }
  int capacity() const noexcept { return static_cast<int>(eq.size()); }
  int stored() const noexcept { return std::min(count, capacity()); }
  bool contains(const Profile& s, int n) const noexcept {
    for (int e = 0; e < stored(); ++e)
      if (same_profile(eq[e], s, n)) return true;
    return false;
  }
  // Index of the equilibrium the rule picks among those the selection considers (count > 0).
  int pick(SelectionRule rule) const noexcept {
    int considered = stored();
    if (select_limit > 0) considered = std::min(considered, select_limit);
    int p = 0;
    for (int e = 1; e < considered; ++e) {
      if (rule == SelectionRule::kMinTotalCost && total[e] < total[p]) p = e;
      if (rule == SelectionRule::kMinEgoCost && ego[e] < ego[p]) p = e;
    }
    return p;
  }
  std::size_t bytes() const noexcept { return eq.size() * sizeof(Profile) + (total.size() + ego.size() + j.size()) * sizeof(double); }
};

template <class Game>
struct SolverCore {
  SolverOptions opt;
  int n = 0;
  std::array<int, kMaxAgents> K{};
  Criterion<Game> crit;
  Worker worker;
  EquilibriumRecord record;

  SolverCore(bool two_threads, bool adaptive) : worker(two_threads, Worker::kSolvesAloneAfterStall, adaptive) {}

  // J(s) into *j (+inf if s is infeasible) and each agent's exact best response (br) and gain
  // (gains), on both threads. Returns false if the solve was stopped before J was computed to the
  // end: *j is then meaningless and must not be recorded.
  bool exact_j(const Profile& s, bool prune, double* j, Profile* br, std::array<double, kMaxAgents>* gains) noexcept {
    *j = kInf;
    if (!crit.feasible(0, s)) return !crit.stopped();
    task_.profile = s;
    task_.prune = prune;
    worker.run(&exact_task, this, n);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!task_.complete[i]) return false;
      const double q = crit.cost(0, s, i, s[i]);
      const double gain = std::max(q - task_.min[i], 0.0);
      sum += gain;
      if (br != nullptr) (*br)[i] = task_.arg[i] >= 0 ? task_.arg[i] : s[i];
      if (gains != nullptr) (*gains)[i] = gain;
    }
    *j = sum;
    return !crit.stopped();
  }

  // Exact J on one thread (inside a parallel task), with each agent's best response in br; NaN
  // if the solve was stopped before it was computed to the end (the caller then discards it).
  double exact_j_local(int thread, const Profile& s, Profile* br) noexcept {
    *br = s;
    if (!crit.feasible(thread, s)) return crit.stopped() ? kNaN : kInf;
    double j = 0.0;
    for (int i = 0; i < n; ++i) {
      int k = -1;
      double m;
      if (!crit.best_response(thread, s, i, true, &m, &k)) return kNaN;
      j += std::max(crit.cost(thread, s, i, s[i]) - m, 0.0);
      if (k >= 0) (*br)[i] = k;
    }
    return j;
  }

  // Records a profile's exact J (computed to the end): the best seen, and an equilibrium if
  // j <= tolerance.
  void note_exact(const Profile& s, double j) noexcept {
    if (j < record.best_j) {
      record.best_j = j;
      record.best = s;
    }
    if (j > opt.tolerance) return;
    for (int e = 0; e < record.count && e < record.capacity(); ++e)
      if (same_profile(record.eq[e], s, n)) return;
    if (record.count < record.capacity()) {
      const int e = record.count;
      record.eq[e] = s;
      double total = 0.0;
      for (int i = 0; i < n; ++i) total += crit.cost(0, s, i, s[i]);
      record.total[e] = total;
      record.ego[e] = crit.cost(0, s, opt.ego, s[opt.ego]);
      record.j[e] = j;
    }
    ++record.count;
  }

  Profile unary_best() const noexcept {  // every agent's cheapest feasible strategy
    Profile p{};
    for (int i = 0; i < n; ++i) p[i] = crit.feasible_count(i) > 0 ? crit.ordered(i, 0) : 0;
    return p;
  }

 private:
  struct ExactTask {
    Profile profile{};
    bool prune = true;
    std::array<double, kMaxAgents> min{};
    std::array<int, kMaxAgents> arg{};
    std::array<bool, kMaxAgents> complete{};
  };
  static void exact_task(void* ctx, int agent, int thread) noexcept {
    auto* self = static_cast<SolverCore*>(ctx);
    ExactTask& t = self->task_;
    t.complete[agent] = self->crit.best_response(thread, t.profile, agent, t.prune, &t.min[agent], &t.arg[agent]);
  }
  ExactTask task_;
};

}  // namespace gnep::detail
