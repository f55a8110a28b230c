// "Allocation-free" proven: a counting global allocator, armed around the calls under test,
// counts the allocations of every thread (the solver's worker included).
#include <gnep/gnep.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <thread>

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void* counted(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

struct Armed {
  Armed() { g_allocations = 0; g_armed = true; }
  ~Armed() { g_armed = false; }
  long count() const { return g_allocations.load(); }
};
}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return g_armed ? (g_allocations++, std::malloc(n)) : std::malloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return g_armed ? (g_allocations++, std::malloc(n)) : std::malloc(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace gnep;

TEST_CASE("the counting allocator sees allocations, on both threads", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  {
    Armed a;
    auto* p = new int(3);
    delete p;
    std::thread([] { auto* q = new double(1.0); delete q; }).join();
    CHECK(a.count() >= 2);
  }
}

TEST_CASE("solve() and set_states() allocate nothing on a warm workspace", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    auto game = IntersectionGame::create(paper_scenario(c, 160, 160));
    REQUIRE(game.ok());
    for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive})
      for (int threads : {1, 2}) {
        SolverOptions o = kind == SolverKind::kPsoPaper ? SolverOptions::paper() : SolverOptions{};
        o.kind = kind;
        o.threads = threads;
        o.collect_equilibria = kind == SolverKind::kPso;
        auto solver = Solver::create(game.value(), o);
        REQUIRE(solver.ok());
        SolveRequest req;
        solver->solve(game.value(), req);  // warm-up (the worker thread is already running)
        AgentState st[2] = {game->state(0), game->state(1)};
        long allocations = 0;
        {
          Armed a;
          for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            for (AgentState& s : st) s.s += 0.2;
            REQUIRE(game->set_states(st, 2) == Errc::kOk);
            req.seed = seed;
            const SolveResult r = solver->solve(game.value(), req);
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
