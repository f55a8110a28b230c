// gnep-bench --under-load: one-thread against two-thread solves of the paper cases, with and
// without a stress process on the other core, in the same run. The stress process is a child the
// bench fork()s itself: a busy loop (`for (;;) ++x`) pinned to --stress-cpu, killed (SIGKILL)
// after its phase (and with the bench, PR_SET_PDEATHSIG); the solving thread is pinned to
// --solver-cpu after the solvers are created, so the two-thread solver's worker keeps the
// process's mask (a thread inherits its creator's). Answers of the two solvers must be identical (same seed); allocations must be 0.
// One- and two-thread solves alternate (ABAB..., which goes first alternating), so drift within
// a phase reaches both alike; --rounds repeats every row; --rt runs the solving thread and the
// worker at SCHED_FIFO (the stress loop stays SCHED_OTHER).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace bench {

struct UnderLoadOptions {
  std::vector<int> grids{160};           // strategies per agent (both agents)
  std::vector<int> cases{1, 2};          // paper cases
  int runs = 1000;                       // solves per (case, grid, phase, thread count)
  int solver_cpu = 0, stress_cpu = 1;    // where the solving thread and the stress loop run
  int rounds = 1;                        // every (case, grid) measured this many times
  int rt_priority = 0;                   // > 0: solving thread and worker SCHED_FIFO at it
  bool worker_adaptive = true;           // SolverOptions::worker_adaptive of the two-thread solver
};

// Prints a table on text and appends one JSON row per (case, grid, phase, threads) to rows.
// Returns an error message (empty on success); *failed when answers differ or a solve allocated.
std::string run_under_load_bench(const UnderLoadOptions& o, std::FILE* text, nlohmann::json* rows, bool* failed);

}  // namespace bench
