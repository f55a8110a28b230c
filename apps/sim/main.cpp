// gnep-sim: closed-loop receding-horizon simulation of the paper's intersection experiments with
// a human driver model, the gnep planner and rule-based baselines; single runs (traces, summaries)
// and seeded Monte Carlo (table). docs/sim.md documents every option.
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/monte_carlo.hpp"
#include "gnep_sim/scenario_json.hpp"
#include "gnep_sim/trace.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace gnep_sim;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

void print_text(const RunSummary& s) {
  auto f = [](double x) { return std::isnan(x) ? std::string("-") : std::to_string(x).substr(0, 6); };
  std::printf("%s / %s: collision=%s min_clearance=%sm order=%s ego_conflict=[%s, %s]s opp_conflict=[%s, %s]s "
              "completion=%ss min_speed=%sm/s jerk_long=%s jerk_lat=%s solver_ms p50=%s p99=%s\n",
              s.scenario.c_str(), s.planner.c_str(), s.collision ? "yes" : "no", f(s.min_clearance_m).c_str(),
              s.order.c_str(), f(s.ego_enter_conflict_s).c_str(), f(s.ego_exit_conflict_s).c_str(),
              f(s.opp_enter_conflict_s).c_str(), f(s.opp_exit_conflict_s).c_str(), f(s.ego_completion_s).c_str(),
              f(s.ego_min_speed).c_str(), f(s.ego_max_jerk_long).c_str(), f(s.ego_max_jerk_lat).c_str(),
              f(s.solver_ms.p50).c_str(), f(s.solver_ms.p99).c_str());
}

bool write_json_file(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnep-sim: closed-loop intersection simulation (gnep planner vs rule-based baselines)"};
  std::string scenarios = "paper-case1", planners = "gnep", out_dir, solver_name, grid_name;
  int runs = 1, threads = 2, max_traces = 0;
  std::uint64_t seed = 1;
  bool json_out = false;
  app.add_option("--scenario", scenarios, "paper-case1|paper-case2|FILE.json (comma-separated list allowed)");
  app.add_option("--planner", planners, "gnep|constant-speed|always-yield|gap-acceptance, a comma list, or all");
  app.add_option("--runs", runs, "1: the nominal scenario; N > 1: N seeded Monte Carlo draws")->check(CLI::Range(1, 1000000));
  app.add_option("--seed", seed, "seed of the human model (and of run 0 of a Monte Carlo)");
  app.add_option("--out", out_dir, "directory for traces, summaries and tables");
  app.add_flag("--json", json_out, "print JSON (one object per scenario x planner) instead of text");
  app.add_option("--threads", threads, "Monte Carlo worker threads")->check(CLI::Range(1, 16));
  app.add_option("--solver", solver_name, "gnep's game solver: pso (the library's) or exhaustive")
      ->check(CLI::IsMember({"pso", "exhaustive"}));
  app.add_option("--grid", grid_name, "strategy grid: paper (default for one run) or monte-carlo (default for N runs)")
      ->check(CLI::IsMember({"paper", "monte-carlo"}));
  app.add_option("--max-traces", max_traces, "Monte Carlo: also write traces of the first K runs");
  CLI11_PARSE(app, argc, argv);

  std::vector<PlannerKind> kinds;
  for (const std::string& p : split(planners)) {
    if (p == "all") {
      kinds.assign(std::begin(kAllPlanners), std::end(kAllPlanners));
      continue;
    }
    PlannerKind k;
    if (!parse_planner(p, &k)) {
      std::fprintf(stderr, "gnep-sim: unknown planner '%s'\n", p.c_str());
      return 2;
    }
    kinds.push_back(k);
  }
  RunOptions ro;
  if (solver_name == "pso") {
    ro.solver = GameSolverKind::kPso;
  } else if (solver_name == "exhaustive") {
    ro.solver = GameSolverKind::kExhaustive;
  }
  const GridSize grid = grid_name.empty() ? (runs > 1 ? GridSize::kMonteCarlo : GridSize::kPaper)
                                          : (grid_name == "paper" ? GridSize::kPaper : GridSize::kMonteCarlo);
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  try {
    std::vector<McTable> tables;
    nlohmann::json mc_all = nlohmann::json::array();
    for (const std::string& name : split(scenarios)) {
      const SimScenario sc = resolve_scenario(name, grid);
      if (!out_dir.empty()) write_json_file(out_dir + "/" + sc.name + "_scenario.json", scenario_to_json(sc));
      for (PlannerKind kind : kinds) {
        const std::string stem = out_dir + "/" + sc.name + "_" + to_string(kind);
        if (runs == 1) {
          RunOptions one = ro;
          one.keep_trace = !out_dir.empty();
          const RunRecord rec = run_closed_loop(sc, kind, seed, one);
          const nlohmann::json j = to_json(rec.summary);
          if (!out_dir.empty()) {
            if (!write_trace(rec, stem) || !write_json_file(stem + "_summary.json", j))
              throw std::runtime_error("cannot write into " + out_dir);
          }
          if (json_out) std::cout << j.dump() << "\n";
          else print_text(rec.summary);
          continue;
        }
        McOptions mo;
        mo.runs = runs;
        mo.seed = seed;
        mo.threads = threads;
        mo.run = ro;
        const McRuns mc = run_monte_carlo(sc, kind, mo);
        const McTable table = tabulate(mc);
        tables.push_back(table);
        nlohmann::json agg = {{"scenario", sc.name}, {"planner", to_string(kind)}, {"runs", runs}, {"seed", seed},
                              {"table", to_json(table)}, {"summaries", nlohmann::json::array()}};
        for (const RunSummary& s : mc.summaries) agg["summaries"].push_back(to_json(s));
        for (int i = 0; i < max_traces && i < runs && !out_dir.empty(); ++i) {
          RunOptions tr = ro;
          tr.keep_trace = true;
          const std::uint64_t si = seed + static_cast<std::uint64_t>(i);
          write_trace(run_closed_loop(perturbed(sc, si), kind, si, tr), stem + "_run" + std::to_string(i));
        }
        if (json_out) std::cout << agg.dump() << "\n";
        if (!out_dir.empty()) write_json_file(stem + "_mc.json", agg);
        mc_all.push_back(agg["table"]);
      }
    }
    if (!tables.empty()) {
      const std::string md = markdown_table(tables);
      if (!json_out) std::fputs(md.c_str(), stdout);
      if (!out_dir.empty()) {
        std::ofstream(out_dir + "/mc_table.md") << md;
        write_json_file(out_dir + "/mc_table.json", mc_all);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnep-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
