#include "under_load.hpp"

#include "bench_support.hpp"
#include "counting_allocator.hpp"

#include <gnep/gnep.hpp>

#include <sched.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace bench {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return sched_setaffinity(0, sizeof set, &set) == 0;
}

// The stress process: a forked child spinning on `cpu` until killed. Returns its pid, -1 on failure.
pid_t start_stress(int cpu) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // Async-signal-safe system calls only in the child; it dies with the bench, even a killed one.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(0);
  pin_to(cpu);
  volatile unsigned long x = 0;
  for (;;) x = x + 1;
}

void stop_stress(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

bool same_answer(const gnep::SolveResult& a, const gnep::SolveResult& b) {
  if (a.status != b.status || a.iterations != b.iterations || a.evaluations != b.evaluations) return false;
  if (std::memcmp(&a.j_exact, &b.j_exact, sizeof a.j_exact) != 0) return false;
  for (int i = 0; i < a.num_agents; ++i)
    if (a.profile[i] != b.profile[i]) return false;
  return true;
}

json summary_json(const Summary& s) { return {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}, {"mean", s.mean}}; }

}  // namespace

std::string run_under_load_bench(const UnderLoadOptions& o, std::FILE* text, json* rows, bool* failed) {
  *failed = false;
  // The solvers' workers are created with the process's own mask (a thread inherits its
  // creator's), then only the solving thread is pinned.
  cpu_set_t own;
  CPU_ZERO(&own);
  if (sched_getaffinity(0, sizeof own, &own) != 0) return std::string("sched_getaffinity: ") + std::strerror(errno);
  std::fprintf(text, "gnep-bench --under-load: %d solves per row; solving thread on CPU %d, stress loop (forked busy loop) on CPU %d; %s, %d cores\n\n",
               o.runs, o.solver_cpu, o.stress_cpu, cpu_model().c_str(), cores());
  std::fprintf(text, "%-4s %-9s %-7s %7s %8s %8s %8s %7s %9s\n", "case", "grid", "stress", "threads", "p50 ms", "p99 ms", "max ms",
               "allocs", "identical");
  for (int c : o.cases) {
    const auto which = c == 1 ? gnep::PaperCase::kSimultaneousCrossing : gnep::PaperCase::kEarlyCrossing;
    for (int g : o.grids) {
      gnep::GameCapacity cap;
      cap.max_strategies = std::max(cap.max_strategies, g);  // grids above the default capacity (640)
      auto game = gnep::GameModel::create(gnep::paper_scenario(which, g, g), cap);
      if (!game) return game.error().message;
      const gnep::GameData data = game->create_data();
      if (sched_setaffinity(0, sizeof own, &own) != 0) return std::string("sched_setaffinity: ") + std::strerror(errno);
      std::vector<gnep::Solver> solvers;  // [0]: 1 thread, [1]: 2 threads
      for (int t : {1, 2}) {
        gnep::SolverOptions opt = gnep::SolverOptions::of(gnep::SolverKind::kPso);
        opt.threads = t;
        auto s = gnep::Solver::create(*game, opt);
        if (!s) return s.error().message;
        solvers.push_back(std::move(s.value()));
      }
      if (!pin_to(o.solver_cpu)) return "--solver-cpu " + std::to_string(o.solver_cpu) + ": sched_setaffinity: " + std::strerror(errno);
      for (bool stress : {false, true}) {
        const pid_t child = stress ? start_stress(o.stress_cpu) : 0;
        if (child < 0) return std::string("stress process: fork: ") + std::strerror(errno);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the loop running
        for (auto& s : solvers) s.solve(*game, data, gnep::SolveRequest{});  // warm-up
        std::vector<double> times[2];
        long allocs[2] = {0, 0};
        int identical = 0;
        for (int r = 0; r < o.runs; ++r) {
          gnep::SolveRequest req;
          req.seed = 1 + static_cast<std::uint64_t>(r);
          gnep::SolveResult res[2];
          for (int q = 0; q < 2; ++q) {
            const int k = (q + r) % 2;  // alternate which thread count goes first
            gnep_testing::arm_allocation_counter();
            const auto t0 = Clock::now();
            res[k] = solvers[k].solve(*game, data, req);
            const auto t1 = Clock::now();
            allocs[k] += gnep_testing::disarm_allocation_counter();
            times[k].push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          }
          identical += same_answer(res[0], res[1]);
        }
        stop_stress(child);
        for (int k = 0; k < 2; ++k) {
          const Summary s = summarize(times[k]);
          std::fprintf(text, "%-4d %-9s %-7s %7d %8.3f %8.3f %8.3f %7ld %5d/%d\n", c, (std::to_string(g) + "x" + std::to_string(g)).c_str(),
                       stress ? "yes" : "no", k + 1, s.p50, s.p99, s.max, allocs[k], identical, o.runs);
          rows->push_back({{"kind", "under-load"}, {"case", c}, {"grid", {g, g}}, {"agents", 2}, {"solver", "pso"},
                           {"stress", stress}, {"threads", k + 1}, {"runs", o.runs}, {"time_ms", summary_json(s)},
                           {"allocations", allocs[k]}, {"identical_answers", identical},
                           {"solver_cpu", o.solver_cpu}, {"stress_cpu", stress ? json(o.stress_cpu) : json(nullptr)}});
          if (allocs[k] != 0) *failed = true;
        }
        if (identical != o.runs) *failed = true;
      }
    }
  }
  return {};
}

}  // namespace bench
