// Exhaustive pure-GNE search of a two-agent IntersectionGame grid: every pair is evaluated, each
// agent's best response is taken over the strategies jointly feasible with the other's, and the
// equilibrium of least total cost is returned (the library solver's default selection rule).
// The gnep planner's fallback while the library's PSO solver is not built, and a cross-check.
#pragma once

#include <gnep/model/game.hpp>

#include <cstdint>
#include <vector>

namespace gnep_sim {

struct GneResult {
  enum class Status { kCertified, kApproximate, kInfeasible } status = Status::kInfeasible;
  gnep::Profile profile{};
  double j_exact = 0.0;           // sum of both agents' best-deviation gains at profile
  std::int64_t evaluations = 0;   // pair evaluations
  int num_equilibria = 0;
};
const char* to_string(GneResult::Status s) noexcept;

class ExhaustiveGne {
 public:
  GneResult solve(const gnep::IntersectionGame& game);

 private:
  std::vector<double> q0_, q1_, best0_, best1_;  // Q_i per pair [k0 * K1 + k1]; best responses
};

}  // namespace gnep_sim
