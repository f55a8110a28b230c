// The crowded scenarios (three-cars, four-cars and their case-2 variants, up to 8 cars): valid
// games whose added cars interact with the others, certified by gnep's PSO wherever exhaustive
// enumeration proves an equilibrium, its answer one of enumeration's equilibria.
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

using namespace gnep;

namespace {

// Some strategy pair of agent j with an earlier agent collides or costs something.
bool interacts(const gnep_testing::ModelData& g, int j) {
  for (int i = 0; i < j; ++i)
    for (int ki = 0; ki < g.model.num_strategies(i); ++ki)
      for (int kj = 0; kj < g.model.num_strategies(j); ++kj) {
        double ci = 0, cj = 0;
        if (!pair_costs(g.model, g.data, i, j, ki, kj, &ci, &cj) || ci > 0 || cj > 0) return true;
      }
  return false;
}

}  // namespace

TEST_CASE("crowded scenarios: names, 2..8 valid agents on mixed manoeuvres, every added car interacting", "[solver][crowded]") {
  CHECK(crowded_scenario(PaperCase::kSimultaneousCrossing, 3).name == "three-cars");
  CHECK(crowded_scenario(PaperCase::kSimultaneousCrossing, 4).name == "four-cars");
  CHECK(crowded_scenario(PaperCase::kEarlyCrossing, 3).name == "three-cars-case2");
  CHECK(crowded_scenario(PaperCase::kEarlyCrossing, 4).name == "four-cars-case2");
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing})
    for (int agents = 2; agents <= kMaxAgents; ++agents) {
      const ScenarioSpec sc = crowded_scenario(c, agents, 10, 8);
      CAPTURE(static_cast<int>(c), agents);
      REQUIRE(static_cast<int>(sc.agents.size()) == agents);
      auto g = gnep_testing::make_game(sc);
      REQUIRE(g.ok());
      CHECK(g->model.num_strategies(0) == 10);
      for (int j = 1; j < agents; ++j) {
        CHECK(g->model.num_strategies(j) == 8);
        CHECK(interacts(*g, j));
      }
    }
  const ScenarioSpec four = crowded_scenario(PaperCase::kSimultaneousCrossing, 4);
  CHECK(four.agents[2].route.manoeuvre == Manoeuvre::kStraight);
  CHECK(four.agents[3].route.manoeuvre == Manoeuvre::kRight);
  CHECK(four.agents[0].route.manoeuvre == Manoeuvre::kLeft);
}

TEST_CASE("gnep's PSO certifies three and four cars wherever exhaustive enumeration does", "[solver][crowded]") {
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing})
    for (auto [agents, n] : {std::pair{3, 30}, {4, 14}, {3, 80}}) {
      auto g = gnep_testing::make_game(crowded_scenario(c, agents, n, n));
      REQUIRE(g.ok());
      SolverOptions all;
      all.max_equilibria = 64;
      const SolveResult ex = fixtures::solve(g->model, g->data, SolverKind::kExhaustive, 1, 2, all);
      CAPTURE(static_cast<int>(c), agents, n, to_string(ex.status), ex.num_equilibria);
      REQUIRE(ex.status == SolveStatus::kCertified);
      auto exs = Solver::create(g->model, [&] { SolverOptions o = all; o.kind = SolverKind::kExhaustive; return o; }());
      exs->solve(g->model, g->data, SolveRequest{});
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const SolveResult r = fixtures::solve(g->model, g->data, SolverKind::kPso, seed);
        CAPTURE(seed);
        REQUIRE(r.status == SolveStatus::kCertified);
        CHECK(exact_criterion(g->model, g->data, r.profile) == 0.0);
        if (exs->num_equilibria() < all.max_equilibria) {  // the list is complete: the answer is in it
          bool found = false;
          for (int e = 0; e < exs->num_equilibria(); ++e) found = found || exs->equilibrium(e) == r.profile;
          CHECK(found);
        }
      }
    }
  // Four cars at Table I's 80 strategies: PSO only (enumeration takes ~0.5-1 s there), checked exactly.
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    auto g = gnep_testing::make_game(crowded_scenario(c, 4, 80, 80));
    REQUIRE(g.ok());
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const SolveResult r = fixtures::solve(g->model, g->data, SolverKind::kPso, seed);
      REQUIRE(r.status == SolveStatus::kCertified);
      CHECK(exact_criterion(g->model, g->data, r.profile) == 0.0);
    }
  }
}
