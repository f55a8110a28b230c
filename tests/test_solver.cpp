// Solvers: criterion properties, certificates against exhaustive enumeration, determinism,
// deadlines, warm starts, equilibria lists, N players, bad input.
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <thread>

using namespace gnep;
using fixtures::solve;

namespace {

gnep_testing::ModelData make(const ScenarioSpec& sc) {
  auto g = gnep_testing::make_game(sc);
  INFO((g.ok() ? std::string() : g.error().message));
  REQUIRE(g.ok());
  return std::move(g.value());
}

// J_hat of a profile with a given sample, computed directly from the game (no memo).
template <class Model>
double direct_j_hat(const Model& m, const typename Model::Data& d, const Profile& s,
                    const std::vector<std::vector<int>>& samples) {
  const double J = exact_criterion(m, d, s);
  if (!std::isfinite(J)) return J;
  auto cost = [&](int i, int k) -> double {
    if (!unary_feasible(m, d, i, k)) return INFINITY;
    double q = unary_cost(m, d, i, k);
    for (int j = 0; j < m.num_agents(); ++j) {
      if (j == i) continue;
      double ci, cj;
      const bool ok = i < j ? pair_costs(m, d, i, j, k, s[j], &ci, &cj) : pair_costs(m, d, j, i, s[j], k, &cj, &ci);
      if (!ok) return INFINITY;
      q += ci;
    }
    return q;
  };
  double total = 0.0;
  for (int i = 0; i < m.num_agents(); ++i) {
    double gain = 0.0;
    for (int k : samples[i])
      if (k != s[i] && std::isfinite(cost(i, k))) gain = std::max(gain, cost(i, s[i]) - cost(i, k));
    total += gain;
  }
  return total;
}

}  // namespace

TEST_CASE("J_hat lies in [0, J] and J >= 0 on random profiles", "[solver][criterion]") {
  std::mt19937_64 rng(99);
  int finite = 0;
  for (int sc = 0; sc < 20; ++sc) {
    const gnep_testing::ModelData g = make(fixtures::random_scenario(1000 + sc));
    for (int trial = 0; trial < 30; ++trial) {
      Profile s{};
      std::vector<std::vector<int>> samples(2);
      for (int i = 0; i < 2; ++i) {
        s[i] = static_cast<int>(rng() % g.model.num_strategies(i));
        for (int r = 0; r < 5; ++r) samples[i].push_back(static_cast<int>(rng() % g.model.num_strategies(i)));
      }
      const double J = exact_criterion(g.model, g.data, s), Jh = direct_j_hat(g.model, g.data, s, samples);
      REQUIRE(J >= 0.0);
      if (!std::isfinite(J)) {
        REQUIRE(std::isinf(Jh));
        continue;
      }
      ++finite;
      REQUIRE(Jh >= 0.0);
      REQUIRE(Jh <= J + 1e-12);
    }
  }
  CHECK(finite > 100);
}

TEST_CASE("J = 0 exactly at every pure equilibrium that exhaustive enumeration lists", "[solver][exhaustive]") {
  int equilibria = 0;
  for (int sc = 0; sc < 15; ++sc) {
    const gnep_testing::ModelData g = make(fixtures::random_scenario(2000 + sc));
    SolverOptions o;
    o.max_equilibria = 100000;
    auto ex = Solver::create(g.model, [&] { o.kind = SolverKind::kExhaustive; return o; }());
    const SolveResult r = ex->solve(g.model, g.data, SolveRequest{});
    // Brute force over every profile with the direct reference.
    int brute = 0;
    double min_j = INFINITY;
    for (int a = 0; a < g.model.num_strategies(0); ++a)
      for (int b = 0; b < g.model.num_strategies(1); ++b) {
        const double J = exact_criterion(g.model, g.data, Profile{a, b});
        min_j = std::min(min_j, J);
        if (J == 0.0) ++brute;
      }
    REQUIRE(ex->num_equilibria() == brute);
    for (int e = 0; e < ex->num_equilibria(); ++e) REQUIRE(exact_criterion(g.model, g.data, ex->equilibrium(e)) == 0.0);
    if (brute > 0) {
      CHECK(r.status == SolveStatus::kCertified);
      CHECK(r.j_exact == 0.0);
    } else if (std::isfinite(min_j)) {
      CHECK(r.status == SolveStatus::kApproximate);
      CHECK(r.j_exact == Approx(min_j));
    } else {
      CHECK(r.status == SolveStatus::kInfeasible);
    }
    equilibria += brute;
  }
  CHECK(equilibria > 0);
}

TEST_CASE("the default selection picks the certified equilibrium of least total cost", "[solver]") {
  RandomGameSpec spec;
  spec.sizes = {{30, 30}};
  spec.pair_density = 0.2;
  int multi = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const TableGame t = TableGame::random(spec, seed);
    SolverOptions o;
    o.kind = SolverKind::kExhaustive;
    o.max_equilibria = 1000;
    auto ex = BasicSolver<TableGame>::create(t, o);
    const SolveResult r = ex->solve(t, SolveRequest{});
    if (ex->num_equilibria() < 2) continue;
    ++multi;
    double best = INFINITY;
    for (int e = 0; e < ex->num_equilibria(); ++e) {
      const Profile& p = ex->equilibrium(e);
      double ci, cj;
      t.pair_costs(0, 1, p[0], p[1], &ci, &cj);
      best = std::min(best, t.unary_cost(0, p[0]) + ci + t.unary_cost(1, p[1]) + cj);
    }
    CHECK(r.cost[0] + r.cost[1] == Approx(best));
    o.selection = SelectionRule::kMinEgoCost;
    auto ex2 = BasicSolver<TableGame>::create(t, o);
    const SolveResult r2 = ex2->solve(t, SolveRequest{});
    CHECK(r2.cost[0] <= r.cost[0] + 1e-12);
  }
  CHECK(multi > 3);
}

TEST_CASE("results are bit-identical for 1 and 2 threads and across repeated runs", "[solver][determinism]") {
  const gnep_testing::ModelData g = make(paper_scenario(PaperCase::kSimultaneousCrossing, 100, 100));
  for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive})
    for (std::uint64_t seed : {1u, 7u, 12345u}) {
      SolverOptions o = kind == SolverKind::kPsoPaper ? SolverOptions::paper() : SolverOptions{};
      o.kind = kind;
      o.max_iterations = 60;
      o.threads = 1;
      auto s1 = Solver::create(g.model, o);
      o.threads = 2;
      auto s2 = Solver::create(g.model, o);
      SolveRequest req;
      req.seed = seed;
      const SolveResult a = s1->solve(g.model, g.data, req), b = s2->solve(g.model, g.data, req), c = s2->solve(g.model, g.data, req);
      CAPTURE(to_string(kind), seed);
      for (const SolveResult* r : {&b, &c}) {
        CHECK(r->status == a.status);
        CHECK(r->profile == a.profile);
        CHECK(std::memcmp(&r->j_exact, &a.j_exact, sizeof(double)) == 0);
        CHECK(std::memcmp(&r->j_hat, &a.j_hat, sizeof(double)) == 0);
        CHECK(r->evaluations == a.evaluations);
        CHECK(r->iterations == a.iterations);
      }
      REQUIRE(s1->history_size() == s2->history_size());
      for (int it = 0; it < s1->history_size(); ++it) {
        CHECK(std::memcmp(&s1->history_best()[it], &s2->history_best()[it], sizeof(double)) == 0);
        CHECK(std::memcmp(&s1->history_mean()[it], &s2->history_mean()[it], sizeof(double)) == 0);
      }
    }
}

TEST_CASE("gnep's PSO certifies the paper's Table I grids", "[solver][paper]") {
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing})
    for (auto [n, m] : {std::pair{50, 50}, {100, 100}, {100, 160}, {160, 160}}) {
      const gnep_testing::ModelData g = make(paper_scenario(c, n, m));
      const SolveResult ex = solve(g.model, g.data, SolverKind::kExhaustive);
      REQUIRE(ex.status == SolveStatus::kCertified);
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const SolveResult r = solve(g.model, g.data, SolverKind::kPso, seed);
        CAPTURE(static_cast<int>(c), n, m, seed);
        REQUIRE(r.status == SolveStatus::kCertified);
        CHECK(r.j_exact == 0.0);
        CHECK(exact_criterion(g.model, g.data, r.profile) == 0.0);
        CHECK(r.evaluations <= n * m / 10);
      }
    }
}

TEST_CASE("the deadline is honoured: too little time returns status deadline", "[solver][deadline]") {
  const gnep_testing::ModelData g = make(paper_scenario(PaperCase::kSimultaneousCrossing, 160, 160));
  for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive}) {
    SolverOptions o = kind == SolverKind::kPsoPaper ? SolverOptions::paper() : SolverOptions{};
    o.kind = kind;
    auto s = Solver::create(g.model, o);
    SolveRequest req;
    req.deadline = Clock::now();  // already passed
    const SolveResult r = s->solve(g.model, g.data, req);
    CAPTURE(to_string(kind));
    CHECK(r.status == SolveStatus::kDeadline);
    CHECK(r.profile[0] >= 0);
    CHECK(r.profile[0] < 160);
    // And with plenty of time, the same solver answers normally.
    req.deadline = Clock::now() + std::chrono::seconds(30);
    CHECK(s->solve(g.model, g.data, req).status != SolveStatus::kDeadline);
  }
}

TEST_CASE("a warm start from the last cycle's equilibrium certifies at once", "[solver][warm-start]") {
  gnep_testing::ModelData g = make(paper_scenario(PaperCase::kSimultaneousCrossing, 160, 160));
  auto s = Solver::create(g.model, SolverOptions{});
  SolveRequest req;
  const SolveResult cold = s->solve(g.model, g.data, req);
  REQUIRE(cold.status == SolveStatus::kCertified);
  // Next cycle: both cars 0.1 s further along.
  AgentState st[2] = {g.data.state(0), g.data.state(1)};
  for (AgentState& a : st) a.s += a.v * 0.1;
  REQUIRE(set_states(g.model, g.data, st, 2) == Errc::kOk);
  const SolveResult fresh = s->solve(g.model, g.data, req);
  req.warm_start = &cold.profile;
  const SolveResult warm = s->solve(g.model, g.data, req);
  REQUIRE(warm.status == SolveStatus::kCertified);
  CHECK(warm.iterations == 1);
  CHECK(warm.evaluations <= fresh.evaluations);
  Profile bad{999, 0};
  req.warm_start = &bad;
  CHECK(s->solve(g.model, g.data, req).status == SolveStatus::kInvalidInput);
  // Across a change of grid: the equilibrium mapped onto a finer grid seeds the swarm.
  const gnep_testing::ModelData coarse = make(paper_scenario(PaperCase::kSimultaneousCrossing, 50, 50));
  const SolveResult rc = fixtures::solve(coarse.model, coarse.data, SolverKind::kPso);
  REQUIRE(rc.status == SolveStatus::kCertified);
  const gnep_testing::ModelData fine = make(paper_scenario(PaperCase::kSimultaneousCrossing, 160, 160));
  const Profile mapped = map_profile(coarse.model, rc.profile, fine.model);
  for (int i = 0; i < 2; ++i) {
    const Strategy& a = coarse.model.grid(i).strategies[rc.profile[i]];
    const Strategy& b = fine.model.grid(i).strategies[mapped[i]];
    CHECK(std::fabs(a.speed.v_target - b.speed.v_target) <= 0.5);
    CHECK(std::fabs(a.path.offsets[1] - b.path.offsets[1]) <= 0.31);
  }
  auto sf = Solver::create(fine.model, SolverOptions{});
  SolveRequest rq;
  rq.warm_start = &mapped;
  CHECK(sf->solve(fine.model, fine.data, rq).status == SolveStatus::kCertified);
}

TEST_CASE("three players: PSO certifies wherever exhaustive finds an equilibrium", "[solver][n-player]") {
  int certified = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const gnep_testing::ModelData g = make(fixtures::random_scenario(3000 + seed, 3));
    const SolveResult ex = solve(g.model, g.data, SolverKind::kExhaustive);
    const SolveResult ps = solve(g.model, g.data, SolverKind::kPso, seed + 1);
    CAPTURE(seed);
    if (ex.status == SolveStatus::kCertified) {
      CHECK(ps.status == SolveStatus::kCertified);
      CHECK(exact_criterion(g.model, g.data, ps.profile) == 0.0);
      ++certified;
    } else {
      CHECK(ps.status != SolveStatus::kCertified);  // no certificate where no equilibrium exists
    }
  }
  CHECK(certified > 5);
  RandomGameSpec spec;
  spec.agents = 3;
  spec.sizes = {{12, 9, 15}};
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const TableGame t = TableGame::random(spec, seed);
    const SolveResult ex = solve(t, SolverKind::kExhaustive);
    const SolveResult ps = solve(t, SolverKind::kPso, seed + 1);
    CAPTURE(seed);
    if (ex.status == SolveStatus::kCertified) CHECK(ps.status == SolveStatus::kCertified);
    else CHECK(ps.status != SolveStatus::kCertified);
    if (ps.status == SolveStatus::kCertified) CHECK(exact_criterion(t, ps.profile) == 0.0);
  }
}

TEST_CASE("solver setup and solve reject bad input", "[solver][bad-input]") {
  const gnep_testing::ModelData g = make(paper_scenario(PaperCase::kEarlyCrossing, 20, 20));
  auto bad = [&](auto edit) {
    SolverOptions o;
    edit(o);
    return !Solver::create(g.model, o).ok();
  };
  CHECK(bad([](SolverOptions& o) { o.threads = 3; }));
  CHECK(bad([](SolverOptions& o) { o.threads = 0; }));
  CHECK(bad([](SolverOptions& o) { o.particles = 0; }));
  CHECK(bad([](SolverOptions& o) { o.max_iterations = 0; }));
  CHECK(bad([](SolverOptions& o) { o.sample_size = 0; }));
  CHECK(bad([](SolverOptions& o) { o.elite_size = 50; }));
  CHECK(bad([](SolverOptions& o) { o.omega = std::nan(""); }));
  CHECK(bad([](SolverOptions& o) { o.c1 = -1.0; }));
  CHECK(bad([](SolverOptions& o) { o.tolerance = INFINITY; }));
  CHECK(bad([](SolverOptions& o) { o.ego = 5; }));
  CHECK(bad([](SolverOptions& o) { o.max_equilibria = 0; }));
  // One agent: the solvers need two or more.
  ScenarioSpec one = paper_scenario(PaperCase::kEarlyCrossing, 20, 20);
  one.agents.resize(1);
  const gnep_testing::ModelData g1 = make(one);
  CHECK_FALSE(Solver::create(g1.model, SolverOptions{}).ok());
  // A game of another size than the workspace: invalid input, no crash.
  auto s = Solver::create(g.model, SolverOptions{});
  const gnep_testing::ModelData other = make(paper_scenario(PaperCase::kEarlyCrossing, 30, 20));
  CHECK(s->solve(other.model, other.data, SolveRequest{}).status == SolveStatus::kInvalidInput);
  CHECK(s->solve(g.model, g.data, SolveRequest{}).status == SolveStatus::kCertified);
  // Exhaustive refuses grids it cannot enumerate.
  RandomGameSpec big;
  big.agents = 3;
  big.sizes = {{400, 400, 400}};
  big.pair_density = 0.0;
  SolverOptions ex;
  ex.kind = SolverKind::kExhaustive;
  CHECK_FALSE(BasicSolver<TableGame>::create(TableGame::random(big, 1), ex).ok());
}

TEST_CASE("an infeasible game is reported as infeasible", "[solver]") {
  RandomGameSpec spec;
  spec.sizes = {{8, 8}};
  spec.infeasible_pair = 1.0;  // every pair collides
  const TableGame g = TableGame::random(spec, 3);
  for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive}) {
    const SolveResult r = solve(g, kind);
    CAPTURE(to_string(kind));
    CHECK(r.status == SolveStatus::kInfeasible);
    CHECK(std::isinf(r.j_exact));
  }
}

TEST_CASE("iterated best response certifies potential games", "[solver][ibr]") {
  RandomGameSpec spec;
  spec.sizes = {{25, 25}};
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const TableGame g = TableGame::random(spec, seed);
    const SolveResult ex = solve(g, SolverKind::kExhaustive);
    const SolveResult ibr = solve(g, SolverKind::kIbr);
    if (ex.status == SolveStatus::kCertified && ibr.status != SolveStatus::kInfeasible)
      CHECK((ibr.status == SolveStatus::kCertified || ibr.status == SolveStatus::kApproximate));
    if (ibr.status == SolveStatus::kCertified) CHECK(exact_criterion(g, ibr.profile) == 0.0);
  }
}

TEST_CASE("one model, a workspace and a solver per thread: concurrent solves equal sequential ones", "[solver][data]") {
  const GameModel model = GameModel::create(paper_scenario(PaperCase::kSimultaneousCrossing, 60, 60)).value();
  constexpr int kThreads = 2, kCycles = 12;
  auto states_of = [&](int thread, int cycle) {
    AgentState st[2] = {model.agent(0).initial, model.agent(1).initial};
    st[0].s += 0.4 * cycle + 0.1 * thread;
    st[1].s += 0.5 * cycle;
    return std::array<AgentState, 2>{st[0], st[1]};
  };
  auto run = [&](int thread, std::vector<SolveResult>* out) {
    GameData data = model.create_data();
    SolverOptions o;
    o.threads = 1;
    auto solver = Solver::create(model, o);
    for (int c = 0; c < kCycles; ++c) {
      const auto st = states_of(thread, c);
      if (set_states(model, data, st.data(), 2) != Errc::kOk) return;
      SolveRequest req;
      req.seed = static_cast<std::uint64_t>(c + 1);
      out->push_back(solver->solve(model, data, req));
    }
  };
  std::vector<SolveResult> seq[kThreads], par[kThreads];
  for (int t = 0; t < kThreads; ++t) run(t, &seq[t]);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) pool.emplace_back(run, t, &par[t]);
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < kThreads; ++t) {
    REQUIRE(par[t].size() == static_cast<std::size_t>(kCycles));
    REQUIRE(seq[t].size() == par[t].size());
    for (int c = 0; c < kCycles; ++c) {
      CAPTURE(t, c);
      CHECK(par[t][c].status == seq[t][c].status);
      CHECK(par[t][c].profile == seq[t][c].profile);
      CHECK(par[t][c].j_exact == seq[t][c].j_exact);
      CHECK(par[t][c].evaluations == seq[t][c].evaluations);
    }
  }
}

TEST_CASE("a solve with a workspace of another model is invalid input", "[solver][data][bad-input]") {
  const GameModel a = GameModel::create(paper_scenario(PaperCase::kEarlyCrossing, 20, 20)).value();
  const GameModel b = GameModel::create(paper_scenario(PaperCase::kEarlyCrossing, 30, 20)).value();
  const GameData data_b = b.create_data();
  auto s = Solver::create(a, SolverOptions{});
  REQUIRE(s.ok());
  CHECK(s->solve(a, data_b, SolveRequest{}).status == SolveStatus::kInvalidInput);
  CHECK(s->solve(a, GameData{}, SolveRequest{}).status == SolveStatus::kInvalidInput);
  CHECK(s->solve(a, a.create_data(), SolveRequest{}).status == SolveStatus::kCertified);
}
