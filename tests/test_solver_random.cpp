// The PSO against exhaustive enumeration on hundreds of seeded random games. On intersection
// scenarios and potential games it must certify wherever an equilibrium exists; on unstructured
// random tables (no potential, no geometry: neighbouring strategies are unrelated) no sampling
// search can promise that, so there the rates are measured and bounded.
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"
#include "support/test_scale.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

using namespace gnep;
using fixtures::solve;

namespace {

struct Tally {
  int with_eq = 0, certified = 0, without_eq = 0, min_eps = 0, infeasible = 0;
};

// Solves with exhaustive and PSO, checks what must always hold, and counts the rest.
template <class Model>
void compare(const Model& m, const typename Model::Data& d, std::uint64_t seed, Tally* t) {
  const SolveResult ex = solve(m, d, SolverKind::kExhaustive);
  const SolveResult ps = solve(m, d, SolverKind::kPso, seed);
  CAPTURE(seed, to_string(ex.status), to_string(ps.status), ex.j_exact, ps.j_exact);
  const double J = exact_criterion(m, d, ps.profile);
  if (std::isfinite(J)) REQUIRE(ps.j_exact == Approx(J).margin(1e-12));  // the reported J is true
  if (ex.status == SolveStatus::kCertified) {
    ++t->with_eq;
    if (ps.status == SolveStatus::kCertified) {
      REQUIRE(J == 0.0);
      ++t->certified;
    }
  } else if (ex.status == SolveStatus::kApproximate) {
    ++t->without_eq;
    REQUIRE(ps.status == SolveStatus::kApproximate);  // never a false certificate
    REQUIRE(ps.j_exact >= ex.j_exact);
    if (ps.j_exact <= ex.j_exact * (1 + 1e-12)) ++t->min_eps;
  } else {
    ++t->infeasible;
    REQUIRE(ps.status == SolveStatus::kInfeasible);
  }
}

}  // namespace

TEST_CASE("PSO certifies every random intersection scenario that has an equilibrium (220 seeds)", "[solver][random]") {
  Tally t;
  const int seeds = gnep_testing::scaled(220, 20);  // GNEP_TEST_SCALE: tests/support/test_scale.hpp
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(seeds); ++seed) {
    auto g = gnep_testing::make_game(fixtures::random_scenario(seed, 2, seed % 2 == 1));
    REQUIRE(g.ok());
    compare(g->model, g->data, seed + 1, &t);
  }
  std::printf("intersection scenarios: %d with an equilibrium, PSO certified %d; %d without; %d infeasible\n",
              t.with_eq, t.certified, t.without_eq, t.infeasible);
  CHECK(t.with_eq >= seeds * 200 / 220);
  CHECK(t.certified == t.with_eq);
  CHECK(t.min_eps == t.without_eq);
}

TEST_CASE("PSO certifies every random potential game (150 seeds)", "[solver][random]") {
  Tally t;
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    RandomGameSpec spec;
    spec.sizes = {{5 + static_cast<int>(seed % 23), 5 + static_cast<int>((seed * 7) % 31)}};
    spec.pair_density = 0.3 + 0.7 * static_cast<double>(seed % 5) / 4.0;
    compare(TableGame::random(spec, seed), TableData{}, seed + 1, &t);
  }
  std::printf("potential games: %d with an equilibrium, PSO certified %d\n", t.with_eq, t.certified);
  CHECK(t.with_eq == 150);
  CHECK(t.certified == t.with_eq);
}

TEST_CASE("PSO on unstructured random games without a potential (150 seeds): rates", "[solver][random]") {
  Tally t;
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    RandomGameSpec spec;
    spec.potential = false;
    spec.sizes = {{5 + static_cast<int>(seed % 23), 5 + static_cast<int>((seed * 7) % 31)}};
    spec.unary_scale = 0.02 + 0.1 * static_cast<double>(seed % 3);  // interaction dominates
    spec.pair_density = 1.0;
    compare(TableGame::random(spec, 10000 + seed), TableData{}, seed + 1, &t);
  }
  std::printf("non-potential random games: %d with an equilibrium, PSO certified %d; %d without, PSO found the "
              "minimum epsilon in %d\n",
              t.with_eq, t.certified, t.without_eq, t.min_eps);
  CHECK(t.without_eq >= 20);  // the set does exercise the no-equilibrium path
  CHECK(t.certified >= t.with_eq * 95 / 100);
  CHECK(t.min_eps >= t.without_eq * 3 / 4);
}
