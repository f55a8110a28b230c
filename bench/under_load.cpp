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

// The stress process: a forked child spinning on `cpu` until killed. Returns its pid, -1 on failure.
pid_t start_stress(int cpu) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // Async-signal-safe system calls only in the child; it dies with the bench, even a killed one.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(0);
  sched_param normal{};
  sched_setscheduler(0, SCHED_OTHER, &normal);  // never the bench's --rt policy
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

// One (case, grid, stress) row over the rounds: how many rounds had the two-thread p99 at most
// the one-thread p99, and the median ratio.
struct RowTally {
  int c = 0, g = 0;
  bool stress = false;
  std::vector<double> ratios;
};

}  // namespace

std::string run_under_load_bench(const UnderLoadOptions& o, std::FILE* text, json* rows, bool* failed) {
  *failed = false;
  // The solvers' workers are created with the process's own mask (a thread inherits its
  // creator's), then only the solving thread is pinned.
  const CpuMask own = current_mask();
  if (!own.ok) return std::string("sched_getaffinity: ") + std::strerror(errno);
  const std::string sched = (o.rt_priority > 0 ? "SCHED_FIFO " + std::to_string(o.rt_priority) : std::string("SCHED_OTHER")) +
                            (o.worker_adaptive ? ", worker adaptive" : ", worker in every solve");
  std::fprintf(text, "gnep-bench --under-load: %d solves per row, %d round(s); solving thread on CPU %d, stress loop (forked busy "
               "loop, SCHED_OTHER) on CPU %d; solving thread and worker %s; %s, %d cores\n\n",
               o.runs, o.rounds, o.solver_cpu, o.stress_cpu, sched.c_str(), cpu_model().c_str(), cores());
  std::fprintf(text, "%-4s %-9s %-6s %5s %7s %8s %8s %8s %6s %9s %7s %12s %6s %6s %6s\n", "case", "grid", "stress", "round", "threads",
               "p50 ms", "p99 ms", "max ms", "allocs", "identical", "p99 2/1", "worker chunk", "stalls", "alone", "chosen");
  std::vector<RowTally> tallies;
  for (int c : o.cases) {
    const auto which = c == 1 ? gnep::PaperCase::kSimultaneousCrossing : gnep::PaperCase::kEarlyCrossing;
    for (int g : o.grids) {
      gnep::GameCapacity cap;
      cap.max_strategies = std::max(cap.max_strategies, g);  // grids above the default capacity (640)
      auto game = gnep::GameModel::create(gnep::paper_scenario(which, g, g), cap);
      if (!game) return game.error().message;
      const gnep::GameData data = game->create_data();
      if (!set_fifo_self(0)) return std::string("sched_setscheduler(SCHED_OTHER): ") + std::strerror(errno);
      if (!restore_mask(own)) return std::string("sched_setaffinity: ") + std::strerror(errno);
      std::vector<gnep::Solver> solvers;  // [0]: 1 thread, [1]: 2 threads
      for (int t : {1, 2}) {
        gnep::SolverOptions opt = gnep::SolverOptions::of(gnep::SolverKind::kPso);
        opt.threads = t;
        if (t == 2) {
          opt.worker_priority = o.rt_priority;
          opt.worker_adaptive = o.worker_adaptive;
        }
        auto s = gnep::Solver::create(*game, opt);
        if (!s) return "--rt " + std::to_string(o.rt_priority) + ": " + s.error().message;
        solvers.push_back(std::move(s.value()));
      }
      if (!pin_to(o.solver_cpu)) return "--solver-cpu " + std::to_string(o.solver_cpu) + ": sched_setaffinity: " + std::strerror(errno);
      if (o.rt_priority > 0 && !set_fifo_self(o.rt_priority))
        return "--rt " + std::to_string(o.rt_priority) + ": sched_setscheduler(SCHED_FIFO): " + std::strerror(errno);
      for (int round = 1; round <= o.rounds; ++round)
        for (bool stress : {false, true}) {
          const pid_t child = stress ? start_stress(o.stress_cpu) : 0;
          if (child < 0) return std::string("stress process: fork: ") + std::strerror(errno);
          std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the loop running
          for (auto& s : solvers) s.solve(*game, data, gnep::SolveRequest{});  // warm-up
          const gnep::Solver::WorkerStats w0 = solvers[1].worker_stats();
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
          const gnep::Solver::WorkerStats w1 = solvers[1].worker_stats();
          const double chunks = static_cast<double>(w1.worker_chunks - w0.worker_chunks) / o.runs;
          const long stalls = static_cast<long>(w1.stalls - w0.stalls), alone = static_cast<long>(w1.solves_alone - w0.solves_alone);
          const long chosen = static_cast<long>(w1.solves_alone_by_choice - w0.solves_alone_by_choice);
          const Summary s1 = summarize(times[0]), s2 = summarize(times[1]);
          const double ratio = s2.p99 / s1.p99;
          auto tally = std::find_if(tallies.begin(), tallies.end(), [&](const RowTally& t) { return t.c == c && t.g == g && t.stress == stress; });
          if (tally == tallies.end()) tally = tallies.insert(tallies.end(), RowTally{c, g, stress, {}});
          tally->ratios.push_back(ratio);
          for (int k = 0; k < 2; ++k) {
            const Summary& s = k == 0 ? s1 : s2;
            const std::string grid = std::to_string(g) + "x" + std::to_string(g);
            if (k == 0)
              std::fprintf(text, "%-4d %-9s %-6s %5d %7d %8.3f %8.3f %8.3f %6ld %5d/%-4d\n", c, grid.c_str(), stress ? "yes" : "no", round, 1,
                           s.p50, s.p99, s.max, allocs[k], identical, o.runs);
            else
              std::fprintf(text, "%-4d %-9s %-6s %5d %7d %8.3f %8.3f %8.3f %6ld %5d/%-4d %7.3f %12.3f %6ld %6ld %6ld\n", c, grid.c_str(),
                           stress ? "yes" : "no", round, 2, s.p50, s.p99, s.max, allocs[k], identical, o.runs, ratio, chunks, stalls,
                           alone, chosen);
            json row = {{"kind", "under-load"}, {"case", c}, {"grid", {g, g}}, {"agents", 2}, {"solver", "pso"},
                        {"stress", stress}, {"threads", k + 1}, {"round", round}, {"runs", o.runs}, {"time_ms", summary_json(s)},
                        {"allocations", allocs[k]}, {"identical_answers", identical}, {"scheduling", sched},
                        {"solver_cpu", o.solver_cpu}, {"stress_cpu", stress ? json(o.stress_cpu) : json(nullptr)}};
            if (k == 1) {
              row["p99_ratio_to_one_thread"] = ratio;
              row["worker_chunks_per_solve"] = chunks;
              row["stalls"] = stalls;
              row["solves_alone"] = alone;
              row["solves_alone_by_choice"] = chosen;
              row["worker_adaptive"] = o.worker_adaptive;
            }
            rows->push_back(row);
            if (allocs[k] != 0) *failed = true;
          }
          if (identical != o.runs) *failed = true;
        }
      if (!set_fifo_self(0)) return std::string("sched_setscheduler(SCHED_OTHER): ") + std::strerror(errno);
    }
  }
  std::fprintf(text, "\nrounds with two-thread p99 <= one-thread p99, and the median ratio (%s):\n", sched.c_str());
  for (auto& t : tallies) {
    std::sort(t.ratios.begin(), t.ratios.end());
    int held = 0;
    for (double r : t.ratios) held += r <= 1.0;
    const double median = t.ratios[t.ratios.size() / 2];
    std::fprintf(text, "  case %d %4dx%-4d stress %-3s: %d/%zu, median p99 ratio %.3f\n", t.c, t.g, t.g, t.stress ? "yes" : "no", held,
                 t.ratios.size(), median);
  }
  return {};
}

}  // namespace bench
