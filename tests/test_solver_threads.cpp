// The two-thread evaluation (detail::Worker): every chunk runs exactly once whichever thread
// claims it, and the solvers' answers over seeded random games are bit-identical with 1 and 2
// threads (the chunks write only their own outputs; the caller never waits for an unstarted one).
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"

#include "gnep/solver/detail/worker.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

using namespace gnep;

namespace {

struct ChunkLog {
  std::vector<std::atomic<int>> runs;  // times each chunk ran
  std::vector<int> thread;             // who ran it (written once per chunk)
  std::vector<double> out;
  explicit ChunkLog(int n) : runs(static_cast<std::size_t>(n)), thread(static_cast<std::size_t>(n), -1), out(static_cast<std::size_t>(n), 0.0) {}
};

void chunk_task(void* ctx, int c, int thread) noexcept {
  auto* log = static_cast<ChunkLog*>(ctx);
  log->runs[static_cast<std::size_t>(c)].fetch_add(1);
  log->thread[static_cast<std::size_t>(c)] = thread;
  double x = c;
  for (int k = 0; k < 50 * (c % 7); ++k) x = x * 1.0000001 + 0.5;  // uneven chunk lengths
  log->out[static_cast<std::size_t>(c)] = x;
}

template <class Model>
void require_identical(const Model& m, const typename Model::Data& d, SolverKind kind, std::uint64_t seed) {
  const SolveResult a = fixtures::solve(m, d, kind, seed, 1), b = fixtures::solve(m, d, kind, seed, 2);
  CAPTURE(to_string(kind), seed, to_string(a.status), to_string(b.status));
  REQUIRE(a.status == b.status);
  REQUIRE(a.profile == b.profile);
  REQUIRE(std::memcmp(&a.j_exact, &b.j_exact, sizeof(double)) == 0);
  REQUIRE(std::memcmp(&a.j_hat, &b.j_hat, sizeof(double)) == 0);
  REQUIRE(a.evaluations == b.evaluations);
  REQUIRE(a.iterations == b.iterations);
  REQUIRE(a.num_equilibria == b.num_equilibria);
}

}  // namespace

TEST_CASE("the worker runs every chunk exactly once, on either thread, for any chunk count", "[solver][threads]") {
  std::mt19937 rng(14);
  for (bool parallel : {false, true}) {
    detail::Worker w(parallel);
    REQUIRE(w.parallel() == parallel);
    int by_worker = 0;
    for (int task = 0; task < 400; ++task) {
      const int n = 1 + static_cast<int>(rng() % 97);
      ChunkLog log(n);
      w.run(&chunk_task, &log, n);
      if (task % 50 == 49) w.park();  // the next run wakes it
      for (int c = 0; c < n; ++c) {
        CAPTURE(parallel, task, n, c);
        REQUIRE(log.runs[static_cast<std::size_t>(c)].load() == 1);
        double x = c;
        for (int k = 0; k < 50 * (c % 7); ++k) x = x * 1.0000001 + 0.5;
        REQUIRE(log.out[static_cast<std::size_t>(c)] == x);
        REQUIRE((log.thread[static_cast<std::size_t>(c)] == 0 || (parallel && log.thread[static_cast<std::size_t>(c)] == 1)));
        by_worker += log.thread[static_cast<std::size_t>(c)] == 1;
      }
    }
    if (!parallel) CHECK(by_worker == 0);
  }
  detail::Worker idle(true);
  idle.run(&chunk_task, nullptr, 0);  // no chunk: returns at once, fn never called
}

TEST_CASE("chunked evaluation: 1 and 2 threads give bit-identical answers over seeded random games", "[solver][threads][determinism]") {
  const SolverKind kinds[] = {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive};
  // Sizes kept small: the ThreadSanitizer suite runs this too (~60x slower).
  for (std::uint64_t seed = 0; seed < 12; ++seed) {  // intersections, 2 to 4 agents
    auto g = gnep_testing::make_game(fixtures::random_scenario(seed, 2 + static_cast<int>(seed % 3), seed % 2 == 1));
    REQUIRE(g.ok());
    for (SolverKind k : kinds) require_identical(g->model, g->data, k, seed + 1);
  }
  for (std::uint64_t seed = 0; seed < 24; ++seed) {  // tables: potential and not, 2 to 5 agents
    RandomGameSpec spec;
    spec.agents = 2 + static_cast<int>(seed % 4);
    spec.potential = seed % 2 == 0;
    for (int i = 0; i < spec.agents; ++i) spec.sizes[i] = 4 + static_cast<int>((seed * (i + 3)) % 17);
    const TableGame t = TableGame::random(spec, 5000 + seed);
    for (SolverKind k : kinds) require_identical(t, TableData{}, k, seed + 1);
  }
}

TEST_CASE("two threads reading a cycle's rows at once (the pair costs) see the full sampling's values", "[solver][threads][lazy]") {
  // The rows of a GameData are sampled on first read; both solver threads read them. Two threads
  // evaluate every pair of a fresh cycle in opposite orders (racing for the same rows); each pair's
  // costs must be those of a workspace sampled in full before any read. TSan runs this too.
  const GameModel model = GameModel::create(paper_scenario(PaperCase::kSimultaneousCrossing, 24, 24)).value();
  GameData shared = model.create_data(), full = model.create_data();
  std::mt19937_64 rng(1216);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int K0 = model.num_strategies(0), K1 = model.num_strategies(1), pairs = K0 * K1;
  struct Cost { double c0 = 0.0, c1 = 0.0; bool ok = false; };
  std::vector<Cost> got[2] = {std::vector<Cost>(static_cast<std::size_t>(pairs)), std::vector<Cost>(static_cast<std::size_t>(pairs))};
  for (int cycle = 0; cycle < 30; ++cycle) {
    AgentState st[2] = {model.agent(0).initial, model.agent(1).initial};
    for (AgentState& x : st) {
      x.s += 20.0 * U(rng);
      x.v = 1.0 + 8.0 * U(rng);
      x.a = -2.0 + 3.0 * U(rng);
    }
    REQUIRE(set_states(model, shared, st, 2) == Errc::kOk);
    REQUIRE(set_states(model, full, st, 2) == Errc::kOk);
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < model.num_strategies(i); ++k) full.sample_row(i, k);
    auto reader = [&](int who) {
      for (int n = 0; n < pairs; ++n) {
        const int p = who == 0 ? n : pairs - 1 - n;
        Cost& c = got[who][static_cast<std::size_t>(p)];
        c.ok = pair_costs(model, shared, 0, 1, p / K1, p % K1, &c.c0, &c.c1);
      }
    };
    std::thread other(reader, 1);
    reader(0);
    other.join();
    for (int p = 0; p < pairs; ++p) {
      Cost ref;
      ref.ok = pair_costs(model, full, 0, 1, p / K1, p % K1, &ref.c0, &ref.c1);
      for (const auto& g : got) {
        const Cost& c = g[static_cast<std::size_t>(p)];
        REQUIRE(c.ok == ref.ok);
        if (ref.ok) REQUIRE((std::memcmp(&c.c0, &ref.c0, sizeof(double)) == 0 && std::memcmp(&c.c1, &ref.c1, sizeof(double)) == 0));
      }
    }
    const TrajectoryView a = shared.trajectory(0, cycle % K0), b = full.trajectory(0, cycle % K0);
    REQUIRE(std::memcmp(a.x, b.x, sizeof(double) * static_cast<std::size_t>(a.steps)) == 0);
  }
}
