// gnep-sim: closed-loop receding-horizon simulation of the paper's intersection experiments with
// a human driver model, the gnep planner and rule-based baselines; single runs (traces, summaries)
// and seeded Monte Carlo (table). docs/sim.md documents every option.
#include "cli.hpp"
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/monte_carlo.hpp"
#include "gnep_sim/scenario_json.hpp"
#include "gnep_sim/trace.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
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

std::string counts_text(const std::map<std::string, int>& counts) {
  std::string out;
  for (const auto& [status, n] : counts) out += (out.empty() ? "" : ", ") + status + ": " + std::to_string(n);
  return out.empty() ? "-" : out;
}

// With more than two cars: every car's completion, colliding pairs, deadlocks, order flips.
std::string crowd_text(const RunSummary& s) {
  if (s.cars <= 2) return "";
  std::string out = " completion_by_car=[";
  for (std::size_t i = 0; i < s.completion_s.size(); ++i)
    out += (i ? ", " : "") + (std::isnan(s.completion_s[i]) ? std::string("-") : std::to_string(s.completion_s[i]).substr(0, 5));
  out += "]s collision_pairs=[";
  for (std::size_t i = 0; i < s.collision_pairs.size(); ++i) out += (i ? ", " : "") + s.collision_pairs[i];
  return out + "] deadlocks=" + std::to_string(s.deadlocks) + " order_flips=" + std::to_string(s.order_flips);
}

void print_text(const RunSummary& s) {
  auto f = [](double x) { return std::isnan(x) ? std::string("-") : std::to_string(x).substr(0, 6); };
  std::printf("%s / %s: collision=%s min_clearance=%sm order=%s ego_conflict=[%s, %s]s opp_conflict=[%s, %s]s "
              "completion=%ss min_speed=%sm/s jerk_long=%s jerk_lat=%s solver_ms p50=%s p99=%s statuses={%s}%s\n",
              s.scenario.c_str(), s.planner.c_str(), s.collision ? "yes" : "no", f(s.min_clearance_m).c_str(),
              s.order.c_str(), f(s.ego_enter_conflict_s).c_str(), f(s.ego_exit_conflict_s).c_str(),
              f(s.opp_enter_conflict_s).c_str(), f(s.opp_exit_conflict_s).c_str(), f(s.ego_completion_s).c_str(),
              f(s.ego_min_speed).c_str(), f(s.ego_max_jerk_long).c_str(), f(s.ego_max_jerk_lat).c_str(),
              f(s.solver_ms.p50).c_str(), f(s.solver_ms.p99).c_str(), counts_text(s.status_counts).c_str(),
              crowd_text(s).c_str());
}

void write_json_file(const std::string& path, const nlohmann::json& j) {
  std::string error;
  if (!gnep::cli::write_text_file(path, j.dump(2) + "\n", &error)) throw std::runtime_error(error);
}

struct Args {
  std::string scenarios = "paper-case1", planners = "gnep", out_dir, solver_name = "pso", grid_name, record_path;
  std::string continuity = "default", seeding = "car";
  bool keep_order = false;
  int runs = 1, workers = 2, max_traces = 0;
  std::uint64_t seed = 1;
  gnep::cli::JsonTarget json_out;
};

void add_options(CLI::App& app, Args* a) {
  using namespace gnep::cli;
  app.add_option("--scenario", a->scenarios,
                 "paper-case1|paper-case2|three-cars|four-cars|three-cars-case2|four-cars-case2|FILE.json "
                 "(comma-separated list allowed)")
      ->capture_default_str();
  app.add_option("--planner", a->planners, "gnep|constant-speed|always-yield|gap-acceptance|right-before-left, a comma list, or all")
      ->capture_default_str();
  app.add_option("--runs", a->runs, "1: the nominal scenario; N > 1: N seeded Monte Carlo draws")
      ->capture_default_str()
      ->check(integer_in(1, 1000000));
  app.add_option("--seed", a->seed, "seed of the human model (and of run 0 of a Monte Carlo)")
      ->capture_default_str()
      ->check(seed_value());
  app.add_option("--out", a->out_dir,
                 "directory for traces, summaries and tables (created if only its last component is missing)");
  add_json(app, &a->json_out, "JSON (one object per scenario x planner, one per line) instead of text");
  app.add_option("--workers", a->workers, "Monte Carlo worker threads (runs in parallel; each solve is single-threaded)")
      ->capture_default_str()
      ->check(integer_in(1, 16));
  app.add_option("--solver", a->solver_name, "gnep's game solver: pso (the library's) or exhaustive")
      ->capture_default_str()
      ->check(CLI::IsMember({"pso", "exhaustive"}));
  app.add_option("--continuity", a->continuity,
                 "what each gnep plan carries over from the last (docs/planner.md): default (the library's), "
                 "va (speed and acceleration), jerk (+ jerk), heading (+ offset slope and curvature), full (all)")
      ->capture_default_str()
      ->check(CLI::IsMember({"default", "va", "jerk", "heading", "full"}));
  app.add_option("--keep-order", a->keep_order,
                 "gnep: where the solver's equilibrium changes the last order of passage, look for one that keeps it "
                 "(docs/planner.md, SelectionOptions::keep_order; off: the library's default)")
      ->capture_default_str();
  app.add_option("--planner-seeding", a->seeding,
                 "how the gnep planner is seeded (gnep::DriveSeeding): car (as gnep-lcmd on the car, every run and "
                 "draw) or run (the run's seed: a different sample of the solver's choices per draw, for studies)")
      ->capture_default_str()
      ->check(CLI::IsMember({"car", "run"}));
  app.add_option("--grid-preset", a->grid_name,
                 "strategy grid of a built-in scenario: paper (default for one run) or monte-carlo (default for "
                 "N runs); a file sets \"grid\" itself")
      ->check(CLI::IsMember({"paper", "monte-carlo"}));
  app.add_option("--max-traces", a->max_traces, "Monte Carlo (--runs > 1, with --out): also write traces of the first K runs")
      ->capture_default_str()
      ->check(integer_in(0, 1000));
  app.add_option("--record-snapshots", a->record_path,
                 "write every planning cycle's world snapshot (time, Ego's pose, objects) as JSON lines "
                 "(bench/data/README.md): the nominal run, or with --runs N each of the N draws");
}

// --planner's list; false with *error naming the unknown one.
bool parse_planners(const std::string& list, std::vector<PlannerKind>* kinds, std::string* error) {
  for (const std::string& p : split(list)) {
    if (p == "all") {
      kinds->assign(std::begin(kAllPlanners), std::end(kAllPlanners));
      continue;
    }
    PlannerKind k;
    if (!parse_planner(p, &k)) {
      *error = "--planner: unknown planner '" + p +
               "' (gnep, constant-speed, always-yield, gap-acceptance, right-before-left, all)";
      return false;
    }
    kinds->push_back(k);
  }
  return true;
}

// Where JSON results go: stdout at once, or collected for --json FILE.
struct JsonSink {
  const gnep::cli::JsonTarget& target;
  std::ostringstream lines;
  void emit(const nlohmann::json& j) {
    if (target.to_file()) lines << j.dump() << "\n";
    else std::cout << j.dump() << "\n";
  }
};

// A run's snapshots, as recorded lines (header first).
std::string recorded(const RunRecord& rec, const SimScenario& sc, PlannerKind kind, const Args& a, const RunOptions& ro,
                     const std::string& run, std::uint64_t seed) {
  SnapshotRun r;
  r.run = run;
  r.seed = seed;
  r.planner_seed = gnep::drive_seed(ro.seeding, seed);  // as run_closed_loop seeds the planner
  r.planner = to_string(kind);
  r.solver = a.solver_name;
  // Loadable by scenario_from_json: the built-in base (the map and routes) and every override.
  r.scenario = scenario_to_json(sc);
  r.scenario.erase("grid_sizes");
  r.scenario["base"] = sc.base;
  r.scenario["grid"] = sc.game.agents[0].grid.size() == gnep::kPaperExperimentGrid ? "paper" : "monte-carlo";
  r.cycles = rec.snapshots;
  return snapshot_lines(r);
}

// One nominal run: its summary (text or JSON) and, with --out, its trace and summary files.
void single_run(const SimScenario& sc, PlannerKind kind, const Args& a, const RunOptions& ro, const std::string& stem,
                JsonSink* sink, std::string* record) {
  RunOptions one = ro;
  one.keep_trace = !a.out_dir.empty();
  one.keep_snapshots = !a.record_path.empty();
  const RunRecord rec = run_closed_loop(sc, kind, a.seed, one);
  if (one.keep_snapshots) *record += recorded(rec, sc, kind, a, ro, "nominal", a.seed);
  const nlohmann::json j = to_json(rec.summary);
  if (!a.out_dir.empty()) {
    if (!write_trace(rec, stem)) throw std::runtime_error(stem + "_trace.csv: cannot write");
    write_json_file(stem + "_summary.json", j);
  }
  if (a.json_out.enabled) sink->emit(j);
  else print_text(rec.summary);
}

// A Monte Carlo of --runs draws: its table, the JSON of every run, the first --max-traces traces.
McTable monte_carlo(const SimScenario& sc, PlannerKind kind, const Args& a, const RunOptions& ro, const std::string& stem,
                    JsonSink* sink, nlohmann::json* mc_all, std::string* record) {
  McOptions mo;
  mo.runs = a.runs;
  mo.seed = a.seed;
  mo.threads = a.workers;
  mo.run = ro;
  const McRuns mc = run_monte_carlo(sc, kind, mo);
  const McTable table = tabulate(mc);
  nlohmann::json agg = {{"scenario", sc.name}, {"planner", to_string(kind)}, {"runs", a.runs}, {"seed", a.seed},
                        {"planner_seeding", gnep::to_string(ro.seeding)},
                        {"table", to_json(table)}, {"summaries", nlohmann::json::array()}};
  for (const RunSummary& s : mc.summaries) agg["summaries"].push_back(to_json(s));
  for (int i = 0; i < a.max_traces && i < a.runs && !a.out_dir.empty(); ++i) {
    RunOptions tr = ro;
    tr.keep_trace = true;
    const std::uint64_t si = a.seed + static_cast<std::uint64_t>(i);
    if (!write_trace(run_closed_loop(perturbed(sc, si), kind, si, tr), stem + "_run" + std::to_string(i)))
      throw std::runtime_error(stem + "_run" + std::to_string(i) + "_trace.csv: cannot write");
  }
  for (int i = 0; i < a.runs && !a.record_path.empty(); ++i) {  // run i again, as the Monte Carlo ran it
    RunOptions rs = ro;
    rs.keep_snapshots = true;
    const std::uint64_t si = a.seed + static_cast<std::uint64_t>(i);
    const SimScenario draw = perturbed(sc, si);
    *record += recorded(run_closed_loop(draw, kind, si, rs), draw, kind, a, ro, "draw " + std::to_string(i), si);
  }
  if (a.json_out.enabled) sink->emit(agg);
  if (!a.out_dir.empty()) write_json_file(stem + "_mc.json", agg);
  mc_all->push_back(agg["table"]);
  return table;
}

// Every scenario x planner; throws std::runtime_error on an output failure.
void run_all(const std::vector<SimScenario>& resolved, const std::vector<PlannerKind>& kinds, const Args& a,
             const RunOptions& ro) {
  JsonSink sink{a.json_out, {}};
  std::vector<McTable> tables;
  nlohmann::json mc_all = nlohmann::json::array();
  std::string record;
  for (const SimScenario& sc : resolved) {
    if (!a.out_dir.empty()) write_json_file(a.out_dir + "/" + sc.name + "_scenario.json", scenario_to_json(sc));
    for (PlannerKind kind : kinds) {
      const std::string stem = a.out_dir + "/" + sc.name + "_" + to_string(kind);
      if (a.runs == 1) single_run(sc, kind, a, ro, stem, &sink, &record);
      else tables.push_back(monte_carlo(sc, kind, a, ro, stem, &sink, &mc_all, &record));
    }
  }
  std::string error;
  if (!tables.empty()) {
    const std::string md = markdown_table(tables);
    if (!a.json_out.enabled) std::fputs(md.c_str(), stdout);
    if (!a.out_dir.empty()) {
      if (!gnep::cli::write_text_file(a.out_dir + "/mc_table.md", md, &error)) throw std::runtime_error(error);
      write_json_file(a.out_dir + "/mc_table.json", mc_all);
    }
  }
  if (a.json_out.to_file() && !gnep::cli::write_text_file(a.json_out.path, sink.lines.str(), &error))
    throw std::runtime_error(error);
  if (!a.record_path.empty() && !gnep::cli::write_text_file(a.record_path, record, &error))
    throw std::runtime_error("--record-snapshots " + error);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::cli;
  CLI::App app{"gnep-sim: closed-loop intersection simulation (gnep planner vs rule-based baselines)", "gnep-sim"};
  Args a;
  add_options(app, &a);
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  if (a.max_traces > 0 && (a.runs == 1 || a.out_dir.empty()))
    return fail(app, kExitUsage, "--max-traces needs --runs > 1 and --out DIR");
  std::string error;
  if (a.json_out.to_file() && !check_output_file(a.json_out.path, &error)) return fail(app, kExitIo, "--json " + error);
  if (!a.record_path.empty() && !check_output_file(a.record_path, &error))
    return fail(app, kExitIo, "--record-snapshots " + error);
  if (!a.grid_name.empty())
    for (const std::string& name : split(a.scenarios))
      if (std::find(std::begin(kBuiltinSimScenarios), std::end(kBuiltinSimScenarios), name) ==
          std::end(kBuiltinSimScenarios))
        return fail(app, kExitUsage, "--grid-preset applies to the built-in scenarios; set \"grid\" in " + name);
  std::vector<PlannerKind> kinds;
  if (!parse_planners(a.planners, &kinds, &error)) return fail(app, kExitUsage, error);
  RunOptions ro;
  ro.solver = a.solver_name == "exhaustive" ? GameSolverKind::kExhaustive : GameSolverKind::kPso;
  ro.keep_order = a.keep_order;
  gnep::parse_drive_seeding(a.seeding.c_str(), &ro.seeding);  // checked by CLI::IsMember
  gnep::ContinuityOptions continuity;
  if (a.continuity != "default") {
    continuity.jerk = a.continuity == "jerk" || a.continuity == "full";
    continuity.heading = a.continuity == "heading" || a.continuity == "full";
    ro.continuity = &continuity;
  }
  const GridSize grid = a.grid_name.empty() ? (a.runs > 1 ? GridSize::kMonteCarlo : GridSize::kPaper)
                                            : (a.grid_name == "paper" ? GridSize::kPaper : GridSize::kMonteCarlo);
  if (!a.out_dir.empty() && !prepare_output_dir(a.out_dir, &error)) return fail(app, kExitIo, "--out " + error);
  // Scenario files first: a bad file is a usage error (2), before any run.
  std::vector<SimScenario> resolved;
  try {
    for (const std::string& name : split(a.scenarios)) resolved.push_back(resolve_scenario(name, grid));
  } catch (const std::exception& e) {
    return fail(app, kExitUsage, e.what());
  }
  try {
    run_all(resolved, kinds, a, ro);
  } catch (const std::exception& e) {
    return fail(app, kExitIo, e.what());
  }
  return kExitOk;
}
