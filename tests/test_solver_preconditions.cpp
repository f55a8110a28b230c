// What the certificate rests on, enforced: the pruning's precondition (interaction costs >= 0) where
// data enters and again on every cost a game returns; collecting equilibria never changes the
// answer; no certificate where no equilibrium exists (2 to 4 players).
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"

#include <gnep/solver/detail/solver_impl.hpp>  // to solve a game type of the test's own

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace gnep;
using fixtures::solve;

namespace precondition_test {

constexpr SolverKind kKinds[] = {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive};

// The counterexample: 2000 x 1, U_0(k) = 0.001 k, and P_0(1999, 0) = extra. With extra =
// -10 the only GNE is (1999, 0) (J of (0, 0) is 8.001), which pruning by U cannot see.
struct Counterexample {
  struct Data {};  // no per-cycle data
  double extra = -10.0;  // P_0(1999, 0)
  double nan_unary_at = -1;  // >= 0: U_0 of that strategy is NaN (a feasible strategy)
  int num_agents() const noexcept { return 2; }
  int num_strategies(int i) const noexcept { return i == 0 ? 2000 : 1; }
  int num_axes(int) const noexcept { return 1; }
  int axis_size(int i, int) const noexcept { return num_strategies(i); }
  int axis_stride(int, int) const noexcept { return 1; }
  double unary_cost(int i, int k) const noexcept {
    if (i == 0 && k == static_cast<int>(nan_unary_at)) return std::nan("");
    return i == 0 ? 0.001 * k : 0.0;
  }
  bool unary_feasible(int, int) const noexcept { return true; }
  bool pair_costs(int, int, int ki, int, double* ci, double* cj) const noexcept {
    *ci = ki == 1999 ? extra : 0.0;
    *cj = 0.0;
    return true;
  }
};
// The model concept's free functions.
double unary_cost(const Counterexample& g, const Counterexample::Data&, int i, int k) noexcept { return g.unary_cost(i, k); }
bool unary_feasible(const Counterexample& g, const Counterexample::Data&, int i, int k) noexcept {
  return g.unary_feasible(i, k);
}
bool pair_costs(const Counterexample& g, const Counterexample::Data&, int i, int j, int ki, int kj, double* ci,
                double* cj) noexcept {
  return g.pair_costs(i, j, ki, kj, ci, cj);
}

}  // namespace precondition_test

using namespace precondition_test;

TEST_CASE("a negative interaction cost is refused where it enters a table, naming the entry", "[solver][preconditions]") {
  const int sizes[2] = {2000, 1};
  auto t = TableGame::create(2, sizes);
  REQUIRE(t.ok());
  for (int k = 0; k < 2000; ++k) REQUIRE(t->set_unary(0, k, 0.001 * k, true).code == Errc::kOk);
  const Error e = t->set_pair(0, 1, 1999, 0, -10.0, 0.0, true);
  CHECK(e.code == Errc::kOutOfRange);
  CHECK(e.message.find("pair(0,1)[1999][0].cost_i") != std::string::npos);
  CHECK(e.message.find(">= 0") != std::string::npos);
  CHECK(t->set_pair(0, 1, 1999, 0, 0.0, std::nan(""), true).code == Errc::kNonFinite);
  CHECK(t->set_pair(0, 1, 1999, 0, 0.0, INFINITY, true).code == Errc::kNonFinite);
  CHECK(t->set_unary(0, 5, INFINITY, true).code == Errc::kNonFinite);
  CHECK(t->set_unary(0, 5, INFINITY, false).code == Errc::kOk);  // never read: allowed
  CHECK(t->set_pair(0, 1, 3, 0, -1.0, -1.0, false).code == Errc::kOk);  // an infeasible pair's costs are never read
  CHECK(t->set_pair(1, 0, 0, 0, 1.0, 1.0, true).code == Errc::kOutOfRange);  // needs i < j
  CHECK(t->set_pair(0, 1, 2000, 0, 1.0, 1.0, true).code == Errc::kOutOfRange);
  CHECK(t->set_unary(2, 0, 1.0, true).code == Errc::kOutOfRange);
  CHECK(t->set_unary(0, -1, 1.0, true).code == Errc::kOutOfRange);
  // The refused entry left the table as it was: every solver certifies (0, 0), the true GNE.
  double ci, cj;
  CHECK(t->pair_costs(0, 1, 1999, 0, &ci, &cj));
  CHECK(ci == 0.0);
  for (SolverKind kind : kKinds) {
    const SolveResult r = solve(t.value(), kind);
    CAPTURE(to_string(kind));
    if (r.status == SolveStatus::kCertified) CHECK(exact_criterion(t.value(), r.profile) == 0.0);
  }
}

TEST_CASE("a game that does not declare its interaction costs >= 0 is never pruned: the true GNE is found",
          "[solver][preconditions]") {
  Counterexample g;  // declares nothing: negative interaction costs are allowed, pruning is not
  REQUIRE(exact_criterion(g, Profile{0, 0}) == Approx(8.001));  // (0, 0) is no equilibrium
  REQUIRE(exact_criterion(g, Profile{1999, 0}) == 0.0);
  for (SolverKind kind : kKinds)
    for (int threads : {1, 2})
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        const SolveResult r = solve(g, kind, seed, threads);
        CAPTURE(to_string(kind), threads, seed);
        if (r.status == SolveStatus::kCertified) CHECK(r.profile == Profile{1999, 0});
        if (kind != SolverKind::kPsoPaper) CHECK(r.status == SolveStatus::kCertified);  // (plain PSO: no promise)
        if (std::isfinite(r.j_exact)) CHECK(r.j_exact == Approx(exact_criterion(g, r.profile)).margin(1e-12));
      }
}

namespace precondition_test {
// The same game declaring (wrongly) that its interaction costs are >= 0.
struct DeclaredCounterexample : Counterexample {
  static constexpr bool interaction_costs_nonnegative() noexcept { return true; }
};
}  // namespace precondition_test

TEST_CASE("a cost the game returns that breaks its declaration, or NaN, is invalid input, never a certificate",
          "[solver][preconditions]") {
  Counterexample nan_unary;
  nan_unary.extra = 0.0;
  nan_unary.nan_unary_at = 7;
  Counterexample nan_pair;
  nan_pair.extra = std::nan("");
  for (const Counterexample* g : {&nan_unary, &nan_pair})
    for (SolverKind kind : kKinds)
      for (int threads : {1, 2})
        for (std::uint64_t seed : {1u, 2u, 3u}) {
          const SolveResult r = solve(*g, kind, seed, threads);
          CAPTURE(to_string(kind), threads, seed, g->extra, g->nan_unary_at);
          CHECK(r.status == SolveStatus::kInvalidInput);
          CHECK(std::isinf(r.j_exact));
          CHECK(r.num_equilibria == 0);
        }
  // A negative cost in a game that declared them >= 0 is refused wherever a solver reads it; the
  // full scans (exhaustive, IBR) read every pair against the profile they check.
  DeclaredCounterexample lying;
  for (SolverKind kind : {SolverKind::kIbr, SolverKind::kExhaustive}) {
    const SolveResult r = solve(lying, kind);
    CAPTURE(to_string(kind));
    CHECK(r.status == SolveStatus::kInvalidInput);
  }
}

TEST_CASE("negative unary costs keep the pruning exact: PSO and exhaustive agree (100 seeds)", "[solver][preconditions]") {
  int with_eq = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    RandomGameSpec spec;
    spec.sizes = {{12 + static_cast<int>(seed % 9), 10 + static_cast<int>(seed % 7)}};
    TableGame g = TableGame::random(spec, 500 + seed);
    for (int i = 0; i < 2; ++i)  // shift every unary cost below zero, keeping feasibility
      for (int k = 0; k < g.num_strategies(i); ++k)
        REQUIRE(g.set_unary(i, k, g.unary_cost(i, k) - 3.0 - 0.1 * k, g.unary_feasible(i, k)).code == Errc::kOk);
    const SolveResult ex = solve(g, SolverKind::kExhaustive);
    const SolveResult ps = solve(g, SolverKind::kPso, seed + 1);
    CAPTURE(seed, to_string(ex.status), to_string(ps.status));
    if (ps.status == SolveStatus::kCertified) CHECK(exact_criterion(g, ps.profile) == 0.0);
    if (ex.status != SolveStatus::kCertified) CHECK(ps.status != SolveStatus::kCertified);
    if (ex.status == SolveStatus::kCertified) {
      ++with_eq;
      CHECK(ps.status == SolveStatus::kCertified);  // a potential game: PSO must find one
    }
    if (std::isfinite(ps.j_exact)) CHECK(ps.j_exact == Approx(exact_criterion(g, ps.profile)).margin(1e-12));
  }
  CHECK(with_eq >= 90);
}

TEST_CASE("collecting equilibria never changes the returned profile, and lists only true ones", "[solver][equilibria]") {
  std::vector<ScenarioSpec> specs = {paper_scenario(PaperCase::kSimultaneousCrossing, 12, 12),
                                     paper_scenario(PaperCase::kEarlyCrossing, 40, 40)};
  for (std::uint64_t seed = 0; seed < 20; ++seed) specs.push_back(fixtures::random_scenario(700 + seed, 2 + seed % 2));
  int listed_more = 0;
  for (const ScenarioSpec& sc : specs) {
    auto g = gnep_testing::make_game(sc);
    REQUIRE(g.ok());
    for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper}) {
      for (std::uint64_t seed : {1u, 9u}) {
        SolverOptions o = kind == SolverKind::kPsoPaper ? SolverOptions::paper() : SolverOptions{};
        o.kind = kind;
        auto plain = Solver::create(g->model, o);
        o.collect_equilibria = true;
        o.max_equilibria = 64;
        auto collect = Solver::create(g->model, o);
        SolveRequest req;
        req.seed = seed;
        const SolveResult a = plain->solve(g->model, g->data, req), b = collect->solve(g->model, g->data, req);
        CAPTURE(sc.name, to_string(kind), seed);
        CHECK(b.status == a.status);
        CHECK(b.profile == a.profile);
        CHECK(b.num_equilibria >= a.num_equilibria);
        if (b.num_equilibria > a.num_equilibria) ++listed_more;
        bool listed = a.status != SolveStatus::kCertified;
        for (int e = 0; e < collect->num_equilibria(); ++e) {
          CHECK(exact_criterion(g->model, g->data, collect->equilibrium(e)) <= o.tolerance);
          listed = listed || collect->equilibrium(e) == b.profile;
        }
        CHECK(listed);
      }
    }
  }
  CHECK(listed_more > 0);  // collecting did find more than the first certificate somewhere
}

TEST_CASE("2 to 4 players: a certificate only where an equilibrium exists, and then a true one", "[solver][n-player]") {
  int with_eq = 0, without_eq = 0;
  for (int agents : {2, 3, 4})
    for (std::uint64_t seed = 0; seed < 16; ++seed) {
      const ScenarioSpec sc = fixtures::random_scenario(900 + 100 * agents + seed, agents, seed % 2 == 1,
                                                        agents == 4 ? 4 : 8);
      auto g = gnep_testing::make_game(sc);
      REQUIRE(g.ok());
      SolverOptions o;
      o.kind = SolverKind::kExhaustive;
      o.max_equilibria = 100000;
      auto ex = Solver::create(g->model, o);
      const SolveResult e = ex->solve(g->model, g->data, SolveRequest{});
      for (int q = 0; q < ex->num_equilibria(); ++q) CHECK(exact_criterion(g->model, g->data, ex->equilibrium(q)) <= o.tolerance);
      (e.status == SolveStatus::kCertified ? with_eq : without_eq) += 1;
      for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr}) {
        const SolveResult r = solve(g->model, g->data, kind, seed + 1);
        CAPTURE(agents, seed, to_string(kind), to_string(e.status), to_string(r.status));
        if (e.status != SolveStatus::kCertified) CHECK(r.status != SolveStatus::kCertified);
        if (r.status == SolveStatus::kCertified) CHECK(exact_criterion(g->model, g->data, r.profile) <= o.tolerance);
        if (std::isfinite(r.j_exact)) CHECK(r.j_exact == Approx(exact_criterion(g->model, g->data, r.profile)).margin(1e-12));
      }
    }
  std::printf("2-4 players: %d scenarios with an equilibrium, %d without\n", with_eq, without_eq);
  CHECK(with_eq >= 10);
  CHECK(without_eq >= 1);  // the set does exercise 'no certificate where none exists'
}
