// The composite game (the planner's N-player games): agents taken from two-agent games, one per
// road user, cost what they cost in the one N-agent game of the same agents (the oracle), bit for
// bit; its solves equal the N-agent game's; assign() refuses what it cannot rest on.
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"
#include "support/test_scale.hpp"

#include <gnep/model/composite_game.hpp>

#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

using namespace gnep;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The N-agent game of sc, and one two-agent game (agent 0, agent i) per other agent.
struct Split {
  gnep_testing::ModelData whole;
  std::vector<gnep_testing::ModelData> duels;  // duels[i - 1]: agents 0 and i
  CompositeGame composite;
};

Split split(const ScenarioSpec& sc) {
  Split s{gnep_testing::make_game(sc).value(), {}, {}};
  for (std::size_t i = 1; i < sc.agents.size(); ++i) {
    ScenarioSpec duel = sc;
    duel.agents = {sc.agents[0], sc.agents[i]};
    s.duels.push_back(gnep_testing::make_game(duel).value());
  }
  std::vector<AgentRef> src{AgentRef{&s.duels[0].model, &s.duels[0].data, 0}};
  for (auto& d : s.duels) src.push_back(AgentRef{&d.model, &d.data, 1});
  REQUIRE(s.composite.assign(src.data(), static_cast<int>(src.size())) == Errc::kOk);
  return s;
}

}  // namespace

TEST_CASE("composite game: agents of two-agent games cost what they cost in the N-agent game, bit for bit",
          "[solver][composite]") {
  std::mt19937_64 rng(7);
  int pairs = 0;
  const int seeds = gnep_testing::scaled(30, 6);  // GNEP_TEST_SCALE: tests/support/test_scale.hpp
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    const int agents = 2 + static_cast<int>(seed % 3);
    Split s = split(fixtures::random_scenario(seed, agents));
    const GameModel& m = s.whole.model;
    const CompositeGame& c = s.composite;
    REQUIRE(c.num_agents() == agents);
    for (int i = 0; i < agents; ++i) {
      REQUIRE(c.num_strategies(i) == m.num_strategies(i));
      REQUIRE(c.num_axes(i) == m.num_axes(i));
      for (int k = 0; k < m.num_strategies(i); ++k) {
        CHECK(c.unary_feasible(i, k) == s.whole.data.unary_feasible(i, k));
        CHECK(same_bits(c.unary_cost(i, k), s.whole.data.unary_cost(i, k)));
      }
    }
    for (int i = 0; i < agents; ++i)
      for (int j = i + 1; j < agents; ++j)
        for (int q = 0; q < 40; ++q) {
          const int ki = static_cast<int>(rng() % static_cast<unsigned>(m.num_strategies(i)));
          const int kj = static_cast<int>(rng() % static_cast<unsigned>(m.num_strategies(j)));
          double a_i = 0, a_j = 0, b_i = 0, b_j = 0;
          const bool a = pair_costs(m, s.whole.data, i, j, ki, kj, &a_i, &a_j);
          const bool b = c.pair_costs(i, j, ki, kj, &b_i, &b_j);
          CAPTURE(seed, i, j, ki, kj);
          REQUIRE(a == b);
          if (a) {
            CHECK(same_bits(a_i, b_i));
            CHECK(same_bits(a_j, b_j));
          }
          const PairTerms ta = pair_terms(m, s.whole.data, i, j, ki, kj);
          const PairTerms tb = pair_terms(c.source(i), c.source(j), ki, kj);
          CHECK(same_bits(ta.min_separation, tb.min_separation));
          CHECK(same_bits(ta.min_scale, tb.min_scale));
          ++pairs;
        }
  }
  CHECK(pairs > 100 * seeds);  // 40 per pair of agents, 2 to 4 agents
}

TEST_CASE("composite game: its solves are the N-agent game's (exhaustive's equilibria, PSO's profile and J)",
          "[solver][composite]") {
  const int seeds = gnep_testing::scaled(12, 4);
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    const int agents = 3 + static_cast<int>(seed % 2);
    Split s = split(fixtures::random_scenario(seed, agents, false, agents == 4 ? 6 : 10));
    CAPTURE(seed, agents);
    SolverOptions all;
    all.max_equilibria = 64;
    all.kind = SolverKind::kExhaustive;
    all.threads = 1;
    auto ex_whole = Solver::create(s.whole.model, all).value();
    auto ex_comp = CompositeSolver::create(s.composite, all).value();
    const SolveResult a = ex_whole.solve(s.whole.model, s.whole.data, SolveRequest{});
    const SolveResult b = ex_comp.solve(s.composite, CompositeGame::Data{}, SolveRequest{});
    REQUIRE(a.status == b.status);
    REQUIRE(ex_whole.num_equilibria() == ex_comp.num_equilibria());
    for (int e = 0; e < ex_whole.num_equilibria(); ++e) CHECK(ex_whole.equilibrium(e) == ex_comp.equilibrium(e));
    for (int threads : {1, 2}) {
      const SolveResult p = fixtures::solve(s.whole.model, s.whole.data, SolverKind::kPso, seed, threads);
      const SolveResult q = fixtures::solve(s.composite, CompositeGame::Data{}, SolverKind::kPso, seed, threads);
      CHECK(p.status == q.status);
      CHECK(p.profile == q.profile);
      CHECK(same_bits(p.j_exact, q.j_exact));
      CHECK(p.evaluations == q.evaluations);
    }
  }
}

TEST_CASE("composite game: assign refuses null, unknown agents, unfit data and games of other horizons or zones",
          "[solver][composite]") {
  Split s = split(fixtures::random_scenario(3, 3));
  CompositeGame c = s.composite;
  const AgentRef ok0{&s.duels[0].model, &s.duels[0].data, 0}, ok1{&s.duels[0].model, &s.duels[0].data, 1};
  auto refused = [&](std::vector<AgentRef> src) {
    const Errc e = c.assign(src.data(), static_cast<int>(src.size()));
    CHECK(c.num_agents() == 3);  // unchanged
    return e == Errc::kInvalidArgument;
  };
  CHECK(c.assign(nullptr, 2) == Errc::kInvalidArgument);
  CHECK(refused({}));
  CHECK(refused(std::vector<AgentRef>(kMaxAgents + 1, ok0)));
  CHECK(refused({ok0, AgentRef{nullptr, &s.duels[0].data, 1}}));
  CHECK(refused({ok0, AgentRef{&s.duels[0].model, nullptr, 1}}));
  CHECK(refused({ok0, AgentRef{&s.duels[0].model, &s.duels[0].data, 2}}));
  CHECK(refused({ok0, AgentRef{&s.duels[0].model, &s.duels[0].data, -1}}));
  CHECK(refused({ok0, AgentRef{&s.duels[0].model, &s.whole.data, 1}}));  // data of a 3-agent game
  ScenarioSpec longer = fixtures::random_scenario(3, 2);
  longer.horizon.duration = 6.0;
  auto other = gnep_testing::make_game(longer).value();
  CHECK(refused({ok0, ok1, AgentRef{&other.model, &other.data, 1}}));
  ScenarioSpec zoned = fixtures::random_scenario(3, 2);
  zoned.agents[1].zone.lat_margin += 0.2;  // another perspective group
  auto wary = gnep_testing::make_game(zoned).value();
  CHECK(refused({ok0, ok1, AgentRef{&wary.model, &wary.data, 1}}));
  // The same game's agents in any order are a game.
  const AgentRef swapped[2] = {ok1, ok0};
  CHECK(c.assign(swapped, 2) == Errc::kOk);
  CHECK(c.num_agents() == 2);
}
