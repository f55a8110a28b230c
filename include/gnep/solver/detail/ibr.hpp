// Iterated best response: round-robin full (unpruned) best responses from the warm start or every
// agent's cheapest strategy, until no agent improves (then the exact J certifies) or the round cap.
#pragma once

#include "gnep/solver/detail/certificate.hpp"

namespace gnep::detail {

template <class Game>
void run_ibr(SolverCore<Game>& core, const SolveRequest& req, SolveResult& res) noexcept {
  auto& crit = core.crit;
  Profile s = req.warm_start != nullptr ? *req.warm_start : core.unary_best();
  int rounds = 0;
  bool stable = false;
  for (; rounds < core.opt.max_ibr_rounds && !stable; ++rounds) {
    stable = true;
    for (int i = 0; i < core.n; ++i) {
      if (crit.past_deadline(0)) break;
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
    if (core.exact_j(s, false, &j, nullptr, nullptr)) core.note_exact(s, j);
  }
  res.profile = s;
}

}  // namespace gnep::detail
