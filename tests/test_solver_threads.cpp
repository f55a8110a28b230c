// The two-thread evaluation (detail::Worker): every chunk runs exactly once whichever thread
// claims it, and the solvers' answers over seeded random games are bit-identical with 1 and 2
// threads (the chunks write only their own outputs; the caller never waits for an unstarted one).
// A worker stalled inside a chunk (Worker::test_stall_hook sleeps there, as a preemption would)
// is detected by the caller, which runs the rest of the solve alone; park() turns it back on.
#include "solver_fixtures.hpp"
#include "support/game_fixture.hpp"

#include "gnep/solver/detail/worker.hpp"

#include <catch2/catch.hpp>

#if defined(__linux__)
#include <sched.h>
#endif

#include <atomic>
#include <chrono>
#include <cmath>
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

// The stall hook's state. The worker stalls in the chunk where the countdown reaches 0, sleeping
// until the caller has counted a stall (or 2 s: then the caller missed it and the test fails).
// It looks every 1 ms: a preempted thread gets no CPU, and each wake-up costs some (on a VM, a
// timer's exits are the thread's system time), which a finer poll would make look like progress.
std::atomic<const detail::Worker*> g_worker{nullptr};
std::atomic<int> g_countdown{-1};
std::atomic<int> g_stalls_before{0};
std::atomic<bool> g_fired{false}, g_seen{false};

void stall_until_seen(int) {
  if (g_countdown.fetch_sub(1) != 0) return;
  g_fired = true;
  const detail::Worker* w = g_worker.load();
  const int before = g_stalls_before.load();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (w->stalls() == before && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  g_seen = w->stalls() != before;
}

// Every chunk the worker runs sleeps 0.3 ms first (a preemption, in any solver's task).
std::atomic<int> g_sleeps{0};
void stall_always(int) {
  g_sleeps.fetch_add(1);
  std::this_thread::sleep_for(std::chrono::microseconds(300));
}

struct HookGuard {  // the hook is process-wide: cleared even when a REQUIRE throws
  explicit HookGuard(void (*hook)(int)) { detail::Worker::test_stall_hook = hook; }
  ~HookGuard() { detail::Worker::test_stall_hook = nullptr; }
  HookGuard(const HookGuard&) = delete;
  HookGuard& operator=(const HookGuard&) = delete;
};

// A chunk of 2-6 µs, so that a worker woken by run() finds chunks left to claim.
void slow_chunk_task(void* ctx, int c, int thread) noexcept {
  auto* log = static_cast<ChunkLog*>(ctx);
  log->runs[static_cast<std::size_t>(c)].fetch_add(1);
  log->thread[static_cast<std::size_t>(c)] = thread;
  double x = c;
  for (int k = 0; k < 2000 * (1 + c % 3); ++k) x = x * 1.0000001 + 0.5;
  log->out[static_cast<std::size_t>(c)] = x;
}
double slow_chunk_value(int c) {
  double x = c;
  for (int k = 0; k < 2000 * (1 + c % 3); ++k) x = x * 1.0000001 + 0.5;
  return x;
}

template <class Model>
void require_identical(const Model& m, const typename Model::Data& d, SolverKind kind, std::uint64_t seed,
                       SolverOptions opt = {}) {
  const SolveResult a = fixtures::solve(m, d, kind, seed, 1, opt), b = fixtures::solve(m, d, kind, seed, 2, opt);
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

TEST_CASE("a worker stalled in a chunk: the caller takes over, every chunk exactly once, the worker back after park", "[solver][threads][stall]") {
  std::mt19937 rng(1414);
  detail::Worker w(true, 0);  // back on at the next solve
  g_worker = &w;
  HookGuard guard(&stall_until_seen);
  int stalled_solves = 0, unhooked_stalls = 0, unhooked_solves = 0;
  // 200 solves, and on until 30 of them had the hook fire (a loaded machine runs the worker late,
  // and a worker that claims no chunk cannot stall in one): at most 20000.
  for (int solve = 0; solve < 20000 && (solve < 200 || stalled_solves < 30); ++solve) {  // a solve: a few tasks, then park()
    g_stalls_before = w.stalls();
    g_fired = g_seen = false;
    g_countdown = solve % 4 == 3 ? -1000000 : static_cast<int>(rng() % 6);  // every 4th: no stall
    const int tasks = 1 + static_cast<int>(rng() % 6);
    bool after_stall = false;
    for (int task = 0; task < tasks; ++task) {
      const int n = 1 + static_cast<int>(rng() % 97);
      ChunkLog log(n);
      w.run(&slow_chunk_task, &log, n);
      for (int c = 0; c < n; ++c) {
        CAPTURE(solve, task, n, c, after_stall);
        REQUIRE(log.runs[static_cast<std::size_t>(c)].load() == 1);
        REQUIRE(log.out[static_cast<std::size_t>(c)] == slow_chunk_value(c));
        if (after_stall) REQUIRE(log.thread[static_cast<std::size_t>(c)] == 0);  // the rest of the solve alone
      }
      if (g_fired && !after_stall) {
        CAPTURE(solve, task);
        REQUIRE(g_seen.load());  // the caller counted the stall while the worker slept
        REQUIRE(w.disabled());
        REQUIRE(w.stalls() == g_stalls_before + 1);
        after_stall = true;
        ++stalled_solves;
      }
    }
    // Without the hook, a stall is the machine preempting the worker (a real one: it happens on a
    // loaded machine, with the worker on the other core); a detector that took a running worker
    // for stalled would count one in most solves.
    if (!g_fired) {
      unhooked_stalls += w.stalls() - g_stalls_before;
      ++unhooked_solves;
    }
    w.park();
    REQUIRE_FALSE(w.disabled());
  }
  CAPTURE(unhooked_stalls, unhooked_solves);
  CHECK(unhooked_stalls * 10 <= unhooked_solves);
  CHECK(stalled_solves >= 30);  // the worker claimed enough chunks for the hook to fire often
  // Turned back on: the worker takes chunks again.
  detail::Worker::test_stall_hook = nullptr;
  int by_worker = 0;
  for (int task = 0; task < 20000 && by_worker == 0; ++task) {
    ChunkLog log(97);
    w.run(&slow_chunk_task, &log, 97);
    for (int c = 0; c < 97; ++c) by_worker += log.thread[static_cast<std::size_t>(c)] == 1;
  }
  CHECK(by_worker > 0);
}

// Parallel tasks until the worker stalls in one (its first chunk after the countdown): the
// stall counted, the caller alone. Solves in between (the worker claimed nothing) are parked.
void stall_once(detail::Worker& w) {
  g_stalls_before = w.stalls();
  g_fired = g_seen = false;
  g_countdown = 0;  // the worker's next chunk stalls
  for (int task = 0; task < 400 && !g_fired; ++task) {  // until the worker claims one
    ChunkLog log(97);
    w.run(&slow_chunk_task, &log, 97);
    if (!g_fired) w.park();  // a solve without a stall, the worker ran nothing: nothing changes
    REQUIRE(w.stalls() == g_stalls_before + (g_fired ? 1 : 0));
  }
  REQUIRE(g_fired.load());
  REQUIRE(g_seen.load());
  REQUIRE(w.disabled());
  g_countdown = -1000000;
}

// The stalled solve's park, then `alone` solves on the caller alone, then the worker again.
void require_alone_for(detail::Worker& w, int alone) {
  for (int solve = 0; solve <= alone; ++solve) {
    w.park();
    CAPTURE(alone, solve);
    REQUIRE(w.disabled() == (solve < alone));
    if (solve < alone) {
      ChunkLog log(97);
      w.run(&slow_chunk_task, &log, 97);
      for (int c = 0; c < 97; ++c) {
        REQUIRE(log.runs[static_cast<std::size_t>(c)].load() == 1);
        REQUIRE(log.thread[static_cast<std::size_t>(c)] == 0);
      }
    }
  }
}

TEST_CASE("after a stall the caller runs solves alone: the base count, doubled while the worker stalls again on rejoining, "
          "back to the base after a solve it ran chunks in without stalling", "[solver][threads][stall]") {
  constexpr int kAlone = 3;
  detail::Worker w(true, kAlone);
  g_worker = &w;
  HookGuard guard(&stall_until_seen);
  const std::int64_t alone_before = w.solves_alone();
  stall_once(w);
  require_alone_for(w, kAlone);
  REQUIRE(w.next_alone() == 2 * kAlone);
  stall_once(w);  // stalls again in the first solves it rejoins
  require_alone_for(w, 2 * kAlone);
  REQUIRE(w.next_alone() == 4 * kAlone);
  REQUIRE(w.solves_alone() - alone_before == 3 * kAlone);
  // A solve in which the worker ran chunks and did not stall: the base again.
  std::int64_t chunks = w.worker_chunks();
  for (int task = 0; task < 400 && w.worker_chunks() == chunks; ++task) {
    ChunkLog log(97);
    w.run(&slow_chunk_task, &log, 97);
    if (w.worker_chunks() == chunks) w.park();
  }
  REQUIRE(w.worker_chunks() > chunks);
  w.park();
  REQUIRE(w.next_alone() == kAlone);
  stall_once(w);
  require_alone_for(w, kAlone);
  // The doubling's cap.
  detail::Worker big(true, detail::Worker::kMaxSolvesAlone - 1);
  g_worker = &big;
  stall_once(big);
  REQUIRE(big.next_alone() == detail::Worker::kMaxSolvesAlone);
  g_worker = nullptr;
}

TEST_CASE("1 and 2 threads bit-identical with a worker that stalls in its chunks", "[solver][threads][stall][determinism]") {
  HookGuard guard(&stall_always);
  g_sleeps = 0;
  const SolverKind kinds[] = {SolverKind::kPso, SolverKind::kIbr, SolverKind::kExhaustive};
  SolverOptions collect;  // every iteration runs: solves long enough for the worker to join
  collect.collect_equilibria = true;
  // The worker seldom joins solves this short (on a loaded machine, hardly ever): the same set
  // again until it has stalled a few times (every round's answers identical), at most 20 rounds.
  for (int round = 0; round < 20 && g_sleeps.load() < 3; ++round) {
    CAPTURE(round);
    for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
      auto g = gnep_testing::make_game(paper_scenario(c, 100, 100));
      REQUIRE(g.ok());
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        for (SolverKind k : kinds) require_identical(g->model, g->data, k, seed);
        require_identical(g->model, g->data, SolverKind::kPso, seed, collect);
      }
    }
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      auto g = gnep_testing::make_game(fixtures::random_scenario(seed, 2 + static_cast<int>(seed % 3), seed % 2 == 0));
      REQUIRE(g.ok());
      for (SolverKind k : kinds) require_identical(g->model, g->data, k, seed + 7);
    }
    for (std::uint64_t seed = 0; seed < 8; ++seed) {
      RandomGameSpec spec;
      spec.agents = 2 + static_cast<int>(seed % 3);
      spec.potential = seed % 2 == 1;
      for (int i = 0; i < spec.agents; ++i) spec.sizes[i] = 5 + static_cast<int>((seed * (i + 5)) % 15);
      const TableGame t = TableGame::random(spec, 7100 + seed);
      for (SolverKind k : kinds) require_identical(t, TableData{}, k, seed + 3);
    }
  }
  CHECK(g_sleeps.load() >= 3);  // the worker did stall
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

#if defined(__linux__)
namespace {
struct CpuLog {  // per chunk: who ran it, on which CPU, and whether its mask allowed CPU `watched`
  std::vector<int> thread, cpu;
  std::vector<char> allows_watched;
  int watched = -1;
  explicit CpuLog(int n, int w) : thread(static_cast<std::size_t>(n), -1), cpu(static_cast<std::size_t>(n), -1),
                                  allows_watched(static_cast<std::size_t>(n), 0), watched(w) {}
};
void cpu_task(void* ctx, int c, int thread) noexcept {
  auto* log = static_cast<CpuLog*>(ctx);
  const auto i = static_cast<std::size_t>(c);
  log->thread[i] = thread;
  log->cpu[i] = sched_getcpu();
  cpu_set_t m;
  log->allows_watched[i] = sched_getaffinity(0, sizeof m, &m) == 0 && CPU_ISSET(log->watched, &m);
  volatile double x = c;
  for (int k = 0; k < 3000; ++k) x = x * 1.0000001 + 0.5;
}
struct MaskGuard {  // the test thread's mask, restored even when a REQUIRE throws
  cpu_set_t own;
  MaskGuard() { sched_getaffinity(0, sizeof own, &own); }
  ~MaskGuard() { sched_setaffinity(0, sizeof own, &own); }
};
bool pin_self(int cpu) {
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  return sched_setaffinity(0, sizeof one, &one) == 0;
}
}  // namespace

TEST_CASE("the worker keeps off the caller's CPU, and a caller whose mask has one CPU runs alone", "[solver][threads]") {
  MaskGuard guard;
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &guard.own)) cpus.push_back(c);
  if (cpus.size() < 2) {
    WARN("one CPU in this process's mask: the keep-off half not run");
  } else {
    // Created with both CPUs; back after any stall at once (no solves alone): on a loaded machine
    // (TSan beside another test) the worker stalls often, and the stall back-off would keep it
    // out of this test, which is about where it runs.
    detail::Worker w(true, 0);
    for (int caller : {cpus[0], cpus[1]}) {  // the caller pinned; then moved to the other CPU
      CAPTURE(caller);
      REQUIRE(pin_self(caller));
      int by_worker = 0;
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      for (int task = 0; by_worker < 20 && std::chrono::steady_clock::now() < give_up; ++task) {
        CpuLog log(64, caller);
        w.run(&cpu_task, &log, 64);
        for (int c = 0; c < 64; ++c) {
          if (log.thread[static_cast<std::size_t>(c)] != 1) continue;
          ++by_worker;
          REQUIRE(log.cpu[static_cast<std::size_t>(c)] != caller);
          REQUIRE(log.allows_watched[static_cast<std::size_t>(c)] == 0);
        }
        if (task % 32 == 31) w.park();
      }
      CHECK(by_worker >= 20);
      w.park();
    }
  }
  // A solver made on one CPU (its worker inherits that mask): two threads there cannot be faster.
  REQUIRE(pin_self(cpus[0]));
  detail::Worker one(true);
  for (int task = 0; task < 100; ++task) {
    CpuLog log(64, cpus[0]);
    one.run(&cpu_task, &log, 64);
    for (int c = 0; c < 64; ++c) REQUIRE(log.thread[static_cast<std::size_t>(c)] == 0);
  }
  REQUIRE(one.worker_chunks() == 0);
}

namespace {
void policy_task(void* ctx, int c, int thread) noexcept {
  if (thread == 1) static_cast<std::atomic<int>*>(ctx)->store(sched_getscheduler(0));
  volatile double x = c;
  for (int k = 0; k < 3000; ++k) x = x * 1.0000001 + 0.5;
}
}  // namespace

TEST_CASE("options.worker_priority: the worker at SCHED_FIFO where permitted, a clear error where not, the same answers", "[solver][threads]") {
  auto g = gnep_testing::make_game(paper_scenario(PaperCase::kEarlyCrossing, 60, 60));
  REQUIRE(g.ok());
  SolverOptions o;
  for (int bad : {-1, 100}) {
    o.worker_priority = bad;
    auto s = Solver::create(g->model, o);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().code == Errc::kOutOfRange);
    CHECK(s.error().message.find("options.worker_priority") != std::string::npos);
  }
  o.worker_priority = 5;
  o.threads = 1;
  auto one = Solver::create(g->model, o);
  REQUIRE_FALSE(one.ok());
  CHECK(one.error().code == Errc::kInvalidArgument);
  CHECK(one.error().message.find("options.worker_priority") != std::string::npos);
  o.threads = 2;
  auto rt = Solver::create(g->model, o);
  if (!rt.ok()) {  // unprivileged: refused, and said so
    CHECK(rt.error().code == Errc::kNotPermitted);
    CHECK(rt.error().message.find("options.worker_priority") != std::string::npos);
    WARN("SCHED_FIFO not permitted here: " << rt.error().message);
    return;
  }
  SolverOptions plain;
  plain.threads = 1;
  auto ref = Solver::create(g->model, plain);
  REQUIRE(ref.ok());
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SolveRequest req;
    req.seed = seed;
    const SolveResult a = ref->solve(g->model, g->data, req), b = rt->solve(g->model, g->data, req);
    CAPTURE(seed);
    REQUIRE(a.status == b.status);
    REQUIRE(a.profile == b.profile);
    REQUIRE(std::memcmp(&a.j_exact, &b.j_exact, sizeof(double)) == 0);
    REQUIRE(a.evaluations == b.evaluations);
  }
  // The worker thread itself runs at SCHED_FIFO.
  detail::Worker w(true);
  REQUIRE(w.set_fifo(5) == 0);
  std::atomic<int> policy{-1};
  for (int task = 0; task < 400 && policy.load() < 0; ++task) w.run(&policy_task, &policy, 64);
  REQUIRE(policy.load() == SCHED_FIFO);
  w.park();
}
#endif

namespace {
void busy_2ms(int) {  // the worker runs, but slowly: no stall (its CPU clock advances)
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
  while (std::chrono::steady_clock::now() < until) {
  }
}
}  // namespace

TEST_CASE("adaptive: each solve goes the way (alone or with the worker) of the smaller time per chunk, the other way every kProbeEvery-th", "[solver][threads]") {
  HookGuard guard(&busy_2ms);
  detail::Worker w(true, detail::Worker::kSolvesAloneAfterStall, true);
  // Each way measured first (a stall on a loaded machine counts with-worker solves as alone).
  for (int s = 0; s < 400 && (w.measured(false) < detail::Worker::kWarmSolves || w.measured(true) < detail::Worker::kWarmSolves); ++s) {
    ChunkLog log(32);
    w.run(&slow_chunk_task, &log, 32);
    w.park();
  }
  REQUIRE(w.measured(false) >= detail::Worker::kWarmSolves);
  REQUIRE(w.measured(true) >= detail::Worker::kWarmSolves);
  // From then on each solve goes the way of the smaller average, but the probes: exactly one in
  // kProbeEvery. (Which way is faster depends on the machine: on a loaded one the worker may be
  // absent, then costs nothing; the rule may not change.)
  int against = 0;
  for (int s = 0; s < 2 * detail::Worker::kProbeEvery; ++s) {
    ChunkLog log(32);
    w.run(&slow_chunk_task, &log, 32);
    for (int c = 0; c < 32; ++c) REQUIRE(log.runs[static_cast<std::size_t>(c)].load() == 1);
    w.park();
    REQUIRE(w.ns_per_chunk(false) > 0.0);
    REQUIRE(w.ns_per_chunk(true) > 0.0);
    against += w.alone_by_choice() != (w.ns_per_chunk(false) <= w.ns_per_chunk(true));
  }
  CHECK(against == 2);
  // A worker that ran its 2 ms chunks in a measured solve is the slower way: alone chosen.
  if (w.ns_per_chunk(true) > 2.0 * w.ns_per_chunk(false)) CHECK(w.solves_by_choice() > detail::Worker::kProbeEvery);
  // Not adaptive: the worker in every solve.
  detail::Worker always(true);
  for (int s = 0; s < 20; ++s) {
    REQUIRE_FALSE(always.alone_by_choice());
    ChunkLog log(8);
    always.run(&slow_chunk_task, &log, 8);
    always.park();
  }
}

namespace {
// A runner that always runs the last chunk on a thread of its own (thread index 1) while the
// caller runs the others: set_states' agents really side by side, whatever the machine's load.
void run_split(void*, ChunkRunner::Task task, void* ctx, int chunks) noexcept {
  std::thread other([&] { task(ctx, chunks - 1, 1); });
  for (int c = 0; c + 1 < chunks; ++c) task(ctx, c, 0);
  other.join();
}
}  // namespace

TEST_CASE("set_states on two threads (a solver's chunk runner, or a forced split): one thread's values, bit for bit",
          "[solver][threads][lazy]") {
  // 40 seeded cycles; each agent's unary values and rows (and the pair costs of random pairs)
  // against a workspace set on one thread. The played game of the planner is set this way.
  const GameModel model = GameModel::create(paper_scenario(PaperCase::kEarlyCrossing, 40, 36)).value();
  SolverOptions so;
  so.threads = 2;
  Solver solver = Solver::create(model, so).value();
  const ChunkRunner from_solver = solver.chunk_runner();
  REQUIRE(from_solver.run != nullptr);
  SolverOptions one;
  one.threads = 1;
  CHECK(Solver::create(model, one).value().chunk_runner().run == nullptr);  // one thread: no runner
  const ChunkRunner split{&run_split, nullptr};
  GameData two = model.create_data(), ref = model.create_data();
  std::mt19937_64 rng(1419);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int cycle = 0; cycle < 40; ++cycle) {
    AgentState st[2] = {model.agent(0).initial, model.agent(1).initial};
    for (AgentState& x : st) {
      x.s += 25.0 * U(rng) - 5.0;
      x.v = 9.0 * U(rng);
      x.a = -2.5 + 4.0 * U(rng);
      x.d = 0.4 * (U(rng) - 0.5);
    }
    const ChunkRunner& runner = cycle % 2 == 0 ? split : from_solver;
    REQUIRE(set_states(model, two, st, 2, nullptr, &runner) == Errc::kOk);
    REQUIRE(set_states(model, ref, st, 2) == Errc::kOk);
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < model.num_strategies(i); ++k) {
        const UnaryTerms &x = two.unary_terms(i, k), &y = ref.unary_terms(i, k);
        const UnaryConstraints &p = two.unary_constraints(i, k), &q = ref.unary_constraints(i, k);
        const double u = two.unary_cost(i, k), v = ref.unary_cost(i, k);
        REQUIRE((std::memcmp(&x, &y, sizeof x) == 0 && std::memcmp(&p, &q, sizeof p) == 0 &&
                 std::memcmp(&u, &v, sizeof u) == 0 && two.unary_feasible(i, k) == ref.unary_feasible(i, k)));
        const TrajectoryView a = two.trajectory(i, k), b = ref.trajectory(i, k);
        REQUIRE(std::memcmp(a.x, b.x, sizeof(double) * static_cast<std::size_t>(a.steps)) == 0);
        REQUIRE(std::memcmp(a.v, b.v, sizeof(double) * static_cast<std::size_t>(a.steps)) == 0);
      }
    for (int n = 0; n < 20; ++n) {
      const int k0 = static_cast<int>(rng() % model.num_strategies(0)), k1 = static_cast<int>(rng() % model.num_strategies(1));
      double c0, c1, r0, r1;
      const bool ok = pair_costs(model, two, 0, 1, k0, k1, &c0, &c1);
      REQUIRE(ok == pair_costs(model, ref, 0, 1, k0, k1, &r0, &r1));
      if (ok) REQUIRE((std::memcmp(&c0, &r0, sizeof c0) == 0 && std::memcmp(&c1, &r1, sizeof c1) == 0));
    }
    // A bad state is refused before any agent is touched, as on one thread.
    AgentState bad[2] = {st[0], st[1]};
    bad[1].v = std::nan("");
    CHECK(set_states(model, two, bad, 2, nullptr, &runner) == Errc::kNonFinite);
    CHECK(two.state(1).s == st[1].s);
  }
}
