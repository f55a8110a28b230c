#include "gnep_sim/exhaustive_gne.hpp"

#include <algorithm>
#include <limits>

namespace gnep_sim {

const char* to_string(GneResult::Status s) noexcept {
  switch (s) {
    case GneResult::Status::kCertified: return "certified";
    case GneResult::Status::kApproximate: return "approximate";
    case GneResult::Status::kInfeasible: return "infeasible";
  }
  return "?";
}

GneResult ExhaustiveGne::solve(const gnep::IntersectionGame& g) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int K0 = g.num_strategies(0), K1 = g.num_strategies(1);
  const std::size_t n = static_cast<std::size_t>(K0) * K1;
  q0_.assign(n, kInf);
  q1_.assign(n, kInf);
  best0_.assign(K1, kInf);
  best1_.assign(K0, kInf);
  GneResult r;
  for (int k0 = 0; k0 < K0; ++k0) {
    if (!g.unary_feasible(0, k0)) continue;
    for (int k1 = 0; k1 < K1; ++k1) {
      if (!g.unary_feasible(1, k1)) continue;
      double c0 = 0.0, c1 = 0.0;
      ++r.evaluations;
      if (!g.pair_costs(0, 1, k0, k1, &c0, &c1)) continue;
      const std::size_t q = static_cast<std::size_t>(k0) * K1 + k1;
      q0_[q] = g.unary_cost(0, k0) + c0;
      q1_[q] = g.unary_cost(1, k1) + c1;
      best0_[k1] = std::min(best0_[k1], q0_[q]);
      best1_[k0] = std::min(best1_[k0], q1_[q]);
    }
  }
  double best_total = kInf, best_j = kInf;
  gnep::Profile approx{};
  for (int k0 = 0; k0 < K0; ++k0)
    for (int k1 = 0; k1 < K1; ++k1) {
      const std::size_t q = static_cast<std::size_t>(k0) * K1 + k1;
      if (q0_[q] == kInf) continue;
      const double j = (q0_[q] - best0_[k1]) + (q1_[q] - best1_[k0]);
      if (j <= 1e-9) {
        ++r.num_equilibria;
        if (q0_[q] + q1_[q] < best_total) {
          best_total = q0_[q] + q1_[q];
          r.profile[0] = k0;
          r.profile[1] = k1;
        }
      } else if (j < best_j) {
        best_j = j;
        approx[0] = k0;
        approx[1] = k1;
      }
    }
  if (r.num_equilibria > 0) {
    r.status = GneResult::Status::kCertified;
    r.j_exact = 0.0;
  } else if (best_j < kInf) {
    r.status = GneResult::Status::kApproximate;
    r.profile = approx;
    r.j_exact = best_j;
  }
  return r;
}

}  // namespace gnep_sim
