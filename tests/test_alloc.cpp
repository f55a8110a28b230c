// "Allocation-free" proven: a counting global allocator, armed around the calls under test,
// counts the allocations of every thread (the solver's worker included).
#include <gnep/gnep.hpp>

#include "counting_allocator.hpp"
#include "gnep/solver/detail/worker.hpp"
#include "support/game_fixture.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <thread>

using gnep_testing::AllocationScope;
using namespace gnep;

TEST_CASE("the counting allocator sees allocations, on both threads", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  static int* volatile sink_int = nullptr;  // volatile: the new/delete pairs cannot be elided
  static double* volatile sink_double = nullptr;
  long here = 0, there = 0;
  {
    AllocationScope a;
    sink_int = new int(3);
    delete sink_int;
    here = a.count();
  }
  {
    std::thread t;  // constructed unarmed
    AllocationScope a;
    t = std::thread([] {
      sink_double = new double(1.0);
      delete sink_double;
    });
    t.join();
    there = a.count();  // the thread's state and its double
  }
  CHECK(here == 1);
  CHECK(there >= 2);
  CHECK(gnep_testing::counting_available());
}

TEST_CASE("solve() and set_states() allocate nothing on a warm workspace", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    auto game = gnep_testing::make_game(paper_scenario(c, 160, 160));
    REQUIRE(game.ok());
    for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive})
      for (int threads : {1, 2}) {
        SolverOptions o = kind == SolverKind::kPsoPaper ? SolverOptions::paper() : SolverOptions{};
        o.kind = kind;
        o.threads = threads;
        o.collect_equilibria = kind == SolverKind::kPso;
        auto solver = Solver::create(game->model, o);
        REQUIRE(solver.ok());
        SolveRequest req;
        solver->solve(game->model, game->data, req);  // warm-up (the worker thread is already running)
        AgentState st[2] = {game->data.state(0), game->data.state(1)};
        long allocations = 0;
        {
          AllocationScope a;
          for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            for (AgentState& s : st) s.s += 0.2;
            REQUIRE(set_states(game->model, game->data, st, 2) == Errc::kOk);
            req.seed = seed;
            const SolveResult r = solver->solve(game->model, game->data, req);
            req.warm_start = nullptr;
            (void)r;
          }
          allocations = a.count();
        }
        CAPTURE(to_string(kind), threads);
        CHECK(allocations == 0);
      }
  }
}

namespace {
std::atomic<int> g_worker_chunks{0};
void stall_every_third(int) {  // the worker sleeps in every third chunk: the caller's take-over path
  if (g_worker_chunks.fetch_add(1) % 3 == 2) std::this_thread::sleep_for(std::chrono::microseconds(200));
}
}  // namespace

TEST_CASE("solve() allocates nothing when the worker stalls and the caller takes over", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  auto game = gnep_testing::make_game(paper_scenario(PaperCase::kSimultaneousCrossing, 100, 100));
  REQUIRE(game.ok());
  SolverOptions o;
  o.threads = 2;
  o.collect_equilibria = true;  // every iteration: long enough for the worker to join
  o.worker_adaptive = false;    // the worker in every solve (the adaptive choice would leave a stalling one out)
  auto solver = Solver::create(game->model, o);
  REQUIRE(solver.ok());
  SolveRequest req;
  solver->solve(game->model, game->data, req);  // warm-up
  g_worker_chunks = 0;
  detail::Worker::test_stall_hook = &stall_every_third;
  long allocations = 0;
  {
    AllocationScope a;
    // 20 solves, more until the worker slept in a chunk (on a loaded machine the worker, kept off
    // the caller's CPU, may not be scheduled in a solve; then the caller runs it all).
    for (std::uint64_t seed = 1; seed <= 20 || (seed <= 400 && g_worker_chunks.load() < 3); ++seed) {
      req.seed = seed;
      (void)solver->solve(game->model, game->data, req);
    }
    allocations = a.count();
  }
  detail::Worker::test_stall_hook = nullptr;
  CHECK(allocations == 0);
  CHECK(g_worker_chunks.load() >= 3);  // the worker slept in a chunk at least once
}
