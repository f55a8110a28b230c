// gnep-bench --scaling --out DIR: how the solve (and set_states + solve, the cycle without the
// planner's road logic) grows with the strategies per agent (2 agents, 25 .. 640) and with the
// number of agents (2 .. 8, at 40 and 80 strategies each; gnep::crowded_scenario), for pso, ibr
// and exhaustive. A solver stops growing along a sweep once one solve takes more than
// `limit_ms` (or, for enumeration, the game has more profiles than it accepts); the row says so.
// Writes DIR/scaling.json and DIR/scaling.csv; tools/plot_scaling.py draws the figure.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace bench {

struct ScalingOptions {
  std::string out_dir;
  std::vector<int> grid_sizes{25, 50, 80, 160, 320, 640};  // strategies per agent, 2 agents
  std::vector<int> agent_counts{2, 3, 4, 5, 6, 7, 8};
  std::vector<int> agent_grids{40, 80};                    // strategies per agent in the agent sweep
  std::vector<int> cases{1, 2};
  std::vector<std::string> sweeps{"grid", "agents"};
  int runs = 30;             // timed solves per point (distinct seeds)
  int threads = 2;
  double limit_ms = 2000.0;  // a solver stops growing past a solve this long
};

// Runs both sweeps, prints a table on text, writes the files. Returns an error message (empty on
// success); *failed when a solve allocated or a certified answer's exact J is not 0.
std::string run_scaling_bench(const ScalingOptions& o, std::FILE* text, bool* failed);

}  // namespace bench
