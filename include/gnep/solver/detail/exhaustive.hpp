// Exhaustive enumeration: every profile in mixed radix (agent 0's index changes fastest, as in
// Gambit's .nfg), its exact J from a table of best-response minima per agent and others' profile,
// filled lazily. The table caches only minima computed to the end; a cut stops the scan there.
#pragma once

#include "gnep/solver/detail/certificate.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace gnep::detail {

class Enumeration {
 public:
  static constexpr std::int64_t kMaxProfiles = 50'000'000;

  // Sizes the table for grids K[0..n); false if there are more than kMaxProfiles profiles.
  bool setup(int n, const std::array<int, kMaxAgents>& K) {
    total_ = 1;
    for (int i = 0; i < n; ++i) total_ = std::min<std::int64_t>(total_ * K[i], std::int64_t{1} << 40);
    if (total_ > kMaxProfiles) return false;
    std::int64_t off = 0;
    for (int i = 0; i < n; ++i) {
      offset_[i] = off;
      off += total_ / K[i];
    }
    table_.assign(static_cast<std::size_t>(off), 0.0);
    return true;
  }
  std::size_t bytes() const noexcept { return table_.size() * sizeof(double); }

  template <class Game>
  void run(SolverCore<Game>& core, SolveResult& res) noexcept {
    std::fill(table_.begin(), table_.end(), kNaN);
    Profile s{};
    std::int64_t checked = 0;
    for (std::int64_t idx = 0; idx < total_ && !core.crit.stopped(); ++idx) {
      if ((idx & 255) == 0 && core.crit.past_deadline(0)) break;
      if (core.crit.feasible(0, s)) {
        double j;
        if (!exact_j(core, s, &j)) break;
        core.note_exact(s, j);
      }
      ++checked;
      for (int i = 0; i < core.n; ++i) {  // next profile
        if (++s[i] < core.K[i]) break;
        s[i] = 0;
      }
    }
    res.iterations = static_cast<int>(std::min<std::int64_t>(checked, 0x7fffffff));
  }

 private:
  // J of a feasible profile from the table (computing missing minima); false if cut short.
  template <class Game>
  bool exact_j(SolverCore<Game>& core, const Profile& s, double* j) noexcept {
    double sum = 0.0;
    for (int i = 0; i < core.n; ++i) {
      std::int64_t o = 0, mul = 1;  // index of s_-i among the others' profiles
      for (int a = 0; a < core.n; ++a) {
        if (a == i) continue;
        o += s[a] * mul;
        mul *= core.K[a];
      }
      double& m = table_[static_cast<std::size_t>(offset_[i] + o)];
      if (std::isnan(m)) {
        int k;
        double min;
        if (!core.crit.best_response(0, s, i, false, &min, &k)) return false;
        m = min;
      }
      sum += std::max(core.crit.cost(0, s, i, s[i]) - m, 0.0);
    }
    *j = sum;
    return !core.crit.stopped();
  }

  std::int64_t total_ = 0;
  std::vector<double> table_;
  std::array<std::int64_t, kMaxAgents> offset_{};
};

}  // namespace gnep::detail
