// The crowded scenarios (three-cars, four-cars and their case-2 variants, up to 8 cars): valid
// games whose added cars interact with the others, certified by gnep's PSO wherever exhaustive
// enumeration proves an equilibrium, its answer one of enumeration's equilibria.
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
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

// Car j's path crosses or merges with another car's (their corridors, a car's width each, come
// closer than touching: Intersection::conflict_zone), and both reach that zone at their initial
// speeds within the game's horizon and within `max_gap` [s] of each other. Not the same arm: a
// follower behind its leader shares the leader's whole path.
bool meets_in_time(const ScenarioSpec& sc, int j, double max_gap, std::string* why) {
  const Intersection map = Intersection::create(sc.intersection).value();
  auto arrival = [](const AgentSpec& a, double enter) { return std::max(0.0, enter - a.initial.s) / std::max(a.initial.v, 0.1); };
  const AgentSpec& b = sc.agents[static_cast<std::size_t>(j)];
  const ReferencePath pb = map.reference_path(b.route).value();
  double best = 1e9;
  for (int i = 0; i < static_cast<int>(sc.agents.size()); ++i) {
    const AgentSpec& a = sc.agents[static_cast<std::size_t>(i)];
    if (i == j || a.route.from_arm == b.route.from_arm) continue;
    const ReferencePath pa = map.reference_path(a.route).value();
    const ConflictZone z = map.conflict_zone(pa, 0.5 * a.vehicle.width, pb, 0.5 * b.vehicle.width);
    if (!z.exists) continue;
    const double ta = arrival(a, z.a_enter), tb = arrival(b, z.b_enter);
    if (std::max(ta, tb) > sc.horizon.duration) continue;
    best = std::min(best, std::abs(ta - tb));
  }
  *why = "agent " + std::to_string(j) + " (" + b.name + "): closest arrival gap at a shared zone " + std::to_string(best) + " s";
  return best <= max_gap;
}

}  // namespace

TEST_CASE("crowded scenarios: names, 2..8 valid agents on mixed manoeuvres, every car's path met by another's in time", "[solver][crowded]") {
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
        if (agents == 2) continue;  // the paper cases themselves (case 2: Opp far upstream, by design)
        std::string why;
        const bool met = meets_in_time(sc, j, j >= 4 ? 2.5 : 1.5, &why);  // a follower: 14 m behind its leader
        INFO(why);
        CHECK(met);
      }
      if (agents == 2) continue;
      std::string why;
      const bool ego_met = meets_in_time(sc, 0, 1.5, &why);  // Ego too
      INFO(why);
      CHECK(ego_met);
    }
  const ScenarioSpec four = crowded_scenario(PaperCase::kSimultaneousCrossing, 4);
  CHECK(four.agents[2].route.manoeuvre == Manoeuvre::kStraight);
  CHECK(four.agents[3].route.manoeuvre == Manoeuvre::kStraight);
  CHECK(four.agents[3].route.from_arm == kArmSouthEast);
  // The old fourth car, a right turn from the south-east, meets nobody: the check above refuses it.
  ScenarioSpec old = four;
  old.agents[3].route.manoeuvre = Manoeuvre::kRight;
  std::string why;
  CHECK_FALSE(meets_in_time(old, 3, 1.5, &why));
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
