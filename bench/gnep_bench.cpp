// gnep-bench: the paper's Table I (50x50 .. 160x160 strategy grids, both paper cases), with
// gnep's PSO, the paper's plain PSO, iterated best response and exhaustive enumeration solving
// the same problems in the same run, interleaved. Every answer is checked with the exact J over
// the whole grid. Exit status 5 (docs/cli.md) if gnep's PSO misses a certificate that exhaustive
// enumeration proves exists, or (unless --no-timing-gate) if its p99 reaches 50 ms.
#include "bench_support.hpp"
#include "cycle.hpp"
#include "under_load.hpp"
#include "scaling.hpp"
#include "cli.hpp"
#include "counting_allocator.hpp"

#include <gnep/gnep.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#ifndef GNEP_BENCH_DATA
#define GNEP_BENCH_DATA "bench/data"
#endif
#ifndef GNEP_BUILD_TYPE
#define GNEP_BUILD_TYPE "unknown"
#endif

namespace {

using gnep::SolverKind;
using nlohmann::json;

constexpr SolverKind kSolvers[] = {SolverKind::kPso, SolverKind::kPsoPaper, SolverKind::kIbr, SolverKind::kExhaustive};
constexpr double kGateMs = 50.0;

struct Config {
  gnep::PaperCase which;
  int n, m;          // Ego's strategies, every other agent's
  int agents = 2;    // > 2: the case extended by cars on the other arms (gnep::crowded_scenario)
};

// Above this many profiles, exhaustive enumeration (deterministic: the same answer every seed)
// runs once per configuration, not every run (four cars at 80: 41 M profiles, ~0.5-1 s).
constexpr double kEnumerateOnceAbove = 1e7;

struct Row {
  std::string solver;
  int scenario = 0, n = 0, m = 0, agents = 2, runs = 0, certified = 0;
  long long profiles = 0;  // n * m^(agents - 1): Table I's grid size
  double evaluations_mean = 0, j_exact_max = 0;
  long allocations = 0;
  std::size_t workspace_bytes = 0, game_bytes = 0;
  std::vector<double> times;
  bench::Summary time;
};

gnep::SolverOptions options_for(SolverKind kind, int threads) {
  gnep::SolverOptions o = gnep::SolverOptions::of(kind);
  o.threads = threads;
  return o;
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

bool write_convergence(const gnep::GameModel& game, const gnep::GameData& data, int threads, std::uint64_t seed, const std::string& path,
                       std::string* error) {
  struct Trace {
    std::vector<double> best, mean, exact, evals;
  };
  std::vector<Trace> traces;
  int longest = 0;
  for (SolverKind kind : {SolverKind::kPso, SolverKind::kPsoPaper}) {
    auto s = gnep::Solver::create(game, options_for(kind, threads));
    gnep::SolveRequest req;
    req.seed = seed;
    s->solve(game, data, req);
    const int n = s->history_size();
    Trace t;
    t.best.assign(s->history_best(), s->history_best() + n);
    t.mean.assign(s->history_mean(), s->history_mean() + n);
    t.exact.assign(s->history_exact(), s->history_exact() + n);
    for (int i = 0; i < n; ++i) t.evals.push_back(static_cast<double>(s->history_evaluations()[i]));
    traces.push_back(t);
    longest = std::max(longest, n);
  }
  std::ostringstream out;
  out << "iteration";
  for (const char* who : {"pso", "pso_paper"})
    out << ',' << who << "_best_j_hat," << who << "_mean_j_hat," << who << "_best_exact_j," << who << "_evaluations";
  out << '\n';
  for (int it = 0; it < longest; ++it) {
    out << it;
    for (const Trace& t : traces)
      for (const auto* col : {&t.best, &t.mean, &t.exact, &t.evals}) {
        out << ',';
        if (it < static_cast<int>(col->size()) && std::isfinite((*col)[it])) out << (*col)[it];
      }
    out << '\n';
  }
  return gnep::cli::write_text_file(path, out.str(), error);
}

struct Args {
  int runs = 100, threads = 2;
  std::uint64_t seed = 1;
  bool quick = false, no_gate = false, convergence_only = false;
  std::string convergence_path;
  gnep::cli::JsonTarget json_out;
  std::vector<std::string> scenarios{"paper-case1", "paper-case2", "three-cars", "three-cars-case2", "four-cars", "four-cars-case2"};
  bool cycle = false;
  bench::CycleOptions cyc;
  bool under_load = false;
  bench::UnderLoadOptions load;
  bool scaling = false;
  bench::ScalingOptions scale;
};

void add_options(CLI::App& app, Args* a) {
  using namespace gnep::cli;
  CLI::Option* runs_opt = app.add_option("--runs", a->runs, "runs per configuration (distinct seeds)")
                              ->capture_default_str()
                              ->check(integer_in(1, 100000));
  app.add_flag("--quick", a->quick, "5 runs per configuration (CI smoke)")->excludes(runs_opt);
  app.add_option("--seed", a->seed, "first seed")->capture_default_str()->check(seed_value());
  app.add_option("--threads", a->threads, "solver threads")->capture_default_str()->check(integer_in(1, 2));
  app.add_option("--scenario", a->scenarios, "scenarios to run (comma list): the paper cases at 50x50 .. 160x160, "
                 "the crowded ones (3 or 4 cars) at 80 strategies each")
      ->capture_default_str()
      ->delimiter(',')
      ->check(CLI::IsMember({"paper-case1", "paper-case2", "three-cars", "four-cars", "three-cars-case2", "four-cars-case2"}));
  add_json(app, &a->json_out, "the figures as JSON");
  app.add_option("--convergence", a->convergence_path, "write the convergence profile of use case 2 (160x160) as CSV");
  app.add_flag("--no-timing-gate", a->no_gate, "do not fail on p99 >= 50 ms (shared CI machines); certification still gates");
  app.add_flag("--convergence-only", a->convergence_only, "only write the --convergence CSV");
  // The planning cycle (bench/README.md, "cycle"): recorded closed-loop states through gnep::plan.
  app.add_flag("--cycle", a->cycle, "the whole planning cycle on recorded closed-loop states (instead of Table I)");
  app.add_option("--recordings", a->cyc.files, "--cycle: snapshot recordings (gnep-sim --record-snapshots); default: "
                 "every bench/data/*.jsonl")->delimiter(',')->check(CLI::ExistingFile);
  app.add_option("--grids", a->cyc.grids, "--cycle, --under-load, --scaling (its grid sweep): strategies per agent (comma list)")
      ->capture_default_str()->delimiter(',')->check(integer_in(1, 4096));
  app.add_option("--cycles", a->cyc.cycles, "--cycle: timed cycles per recording and grid, cycling through the "
                 "recording (0: one pass)")->capture_default_str()->check(CLI::Range(0L, 100000000L));
  app.add_option("--warmup", a->cyc.warmup, "--cycle: untimed cycles first")->capture_default_str()
      ->check(CLI::Range(0L, 100000000L));
  app.add_option("--pin", a->cyc.pin_cpu, "--cycle: pin the planning thread to this CPU (sched_setaffinity)")
      ->check(integer_in(0, 1023));
  app.add_option("--worst-cycles", a->cyc.worst_cycles, "--cycle: the slowest cycles shown by step (plan()'s PlanResult::step_ms)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_flag("--check-recorded", a->cyc.check_recorded,
               "--cycle: at the recording's own grid, the first pass must give Ego's recorded strategies (exit 5 if not)");
  app.add_flag("--compare-threads", a->cyc.compare_threads,
               "--cycle: also solve each played game with 1 and with 2 threads (same seed): both figures; exit 5 "
               "if the answers differ (under load: run a spinner on the other core, bench/README.md)");
  // One against two solver threads, with and without a stress process on the other core (bench/README.md).
  app.add_flag("--under-load", a->under_load, "pso with 1 and 2 threads, without and with a forked busy loop on "
               "--stress-cpu, same run (instead of Table I); --runs solves per row, --grids, --scenario");
  // How the solve grows with the grid and the agents (bench/README.md, "scaling").
  app.add_flag("--scaling", a->scaling, "solve and set_states+solve vs strategies per agent (25..640, 2 agents) and vs agents "
               "(2..8 at 40 and 80), pso/ibr/exhaustive, into --out DIR (instead of Table I); --runs per point (default 30); "
               "--quick: a seconds-long subset");
  app.add_option("--out", a->scale.out_dir, "--scaling: output directory (scaling.json, scaling.csv)");
  app.add_option("--sweep", a->scale.sweeps, "--scaling: which sweeps (comma list)")
      ->capture_default_str()->delimiter(',')->check(CLI::IsMember({"grid", "agents"}));
  app.add_option("--limit-ms", a->scale.limit_ms, "--scaling: a solver stops growing along a sweep past one solve this long")
      ->capture_default_str()->check(CLI::Range(1.0, 600000.0));
  app.add_option("--solver-cpu", a->load.solver_cpu, "--under-load: pin the solving thread to this CPU")
      ->capture_default_str()->check(integer_in(0, 1023));
  app.add_option("--stress-cpu", a->load.stress_cpu, "--under-load: pin the stress loop to this CPU")
      ->capture_default_str()->check(integer_in(0, 1023));
  app.add_option("--rounds", a->load.rounds, "--under-load: rounds of every row (the rows' p99 ratio per round)")
      ->capture_default_str()->check(integer_in(1, 1000));
  app.add_flag("!--worker-always", a->load.worker_adaptive, "--under-load: the two-thread solver uses its worker in every "
               "solve (SolverOptions::worker_adaptive = false)");
  app.add_option("--rt", a->load.rt_priority, "--under-load, --cycle: the solving / planning thread and the two-thread "
                 "solver's worker at SCHED_FIFO this priority (SolverOptions::worker_priority); --cycle also locks memory "
                 "(mlockall); the stress loop stays SCHED_OTHER; 0: normal")
      ->capture_default_str()->check(integer_in(0, 99));
  app.add_option("--rest-us", a->cyc.rest_us, "--cycle: untimed sleep after each cycle [us] (a planner's idle time; keeps "
                 "an --rt loop under the kernel's RT throttling, sched_rt_runtime_us)")
      ->capture_default_str()->check(CLI::Range(0L, 1000000L));
  app.add_flag("--plan-only", a->cyc.plan_only, "--cycle: time plan() only (no set_states / solve / full sampling of the "
               "played game alone between cycles): the worst-case replay");
}

// Every *.jsonl of bench/data, sorted.
std::vector<std::string> default_recordings() {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(GNEP_BENCH_DATA, ec))
    if (e.path().extension() == ".jsonl") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// --json: {"machine": {...}, <extra keys>, "rows": rows}, to the file or stdout.
int write_rows(CLI::App& app, const Args& a, const json& extra, const json& rows) {
  using namespace gnep::cli;
  if (!a.json_out.enabled) return kExitOk;
  json out = {{"machine", {{"cores", bench::cores()}, {"cpu", bench::cpu_model()}, {"compiler", std::string("gcc ") + __VERSION__},
                           {"build_type", GNEP_BUILD_TYPE}}}};
  for (const auto& [key, value] : extra.items()) out[key] = value;
  out["rows"] = rows;
  std::string error;
  if (a.json_out.to_file()) {
    if (!write_text_file(a.json_out.path, out.dump(2) + "\n", &error)) return fail(app, kExitIo, error);
  } else {
    std::cout << out.dump() << "\n";
  }
  return kExitOk;
}

int cycle_main(CLI::App& app, Args& a) {
  using namespace gnep::cli;
  std::FILE* text = a.json_out.to_stdout() ? stderr : stdout;
  a.cyc.threads = app.count("--threads") > 0 ? a.threads : 1;  // the daemon's default: one solver thread
  a.cyc.rt_priority = a.load.rt_priority;
  if (a.cyc.files.empty()) a.cyc.files = default_recordings();
  if (a.cyc.files.empty()) return fail(app, kExitUsage, std::string("--cycle: no recording in ") + GNEP_BENCH_DATA);
  json rows = json::array();
  bool failed = false;
  const std::string e = bench::run_cycle_bench(a.cyc, text, &rows, &failed);
  if (!e.empty()) return fail(app, kExitUsage, e);
  if (const int rc = write_rows(app, a, json::object(), rows); rc != kExitOk) return rc;
  if (failed) std::fprintf(text, "FAIL: allocations in the timed loop, an ESTOP, or a plan unlike the recording's\n");
  return failed ? kExitCheckFailed : kExitOk;
}

int under_load_main(CLI::App& app, Args& a) {
  using namespace gnep::cli;
  std::FILE* text = a.json_out.to_stdout() ? stderr : stdout;
  a.load.runs = app.count("--runs") > 0 || a.quick ? a.runs : 1000;
  if (app.count("--grids") > 0) a.load.grids = a.cyc.grids;
  a.load.cases.clear();
  for (const std::string& sc : a.scenarios)
    if (sc == "paper-case1" || sc == "paper-case2") a.load.cases.push_back(sc == "paper-case1" ? 1 : 2);
  if (a.load.cases.empty()) return fail(app, kExitUsage, "--under-load: --scenario must include paper-case1 or paper-case2");
  json rows = json::array();
  bool failed = false;
  const std::string e = bench::run_under_load_bench(a.load, text, &rows, &failed);
  if (!e.empty()) return fail(app, kExitUsage, e);
  const json stress = {{"stress_process", "a fork()ed child: for (;;) ++x, pinned to stress_cpu, SIGKILLed after its phase"}};
  if (const int rc = write_rows(app, a, stress, rows); rc != kExitOk) return rc;
  if (failed) std::fprintf(text, "FAIL: 1- and 2-thread answers differ, or a solve allocated\n");
  return failed ? kExitCheckFailed : kExitOk;
}

int scaling_main(CLI::App& app, Args& a) {
  using namespace gnep::cli;
  if (a.scale.out_dir.empty()) return fail(app, kExitUsage, "--scaling needs --out DIR");
  a.scale.threads = a.threads;
  a.scale.runs = app.count("--runs") > 0 ? a.runs : 30;
  if (a.quick) {  // CI: a few small points, every code path (a solver stopped by the limit included)
    a.scale.runs = 3;
    a.scale.grid_sizes = {25, 50};
    a.scale.agent_counts = {2, 3, 4};
    a.scale.agent_grids = {12};
    if (app.count("--limit-ms") == 0) a.scale.limit_ms = 0.5;
  }
  if (app.count("--grids") > 0) a.scale.grid_sizes = a.cyc.grids;
  bool failed = false;
  const std::string e = bench::run_scaling_bench(a.scale, stdout, &failed);
  if (!e.empty()) return fail(app, kExitIo, e);
  if (failed) std::printf("FAIL: a solve allocated or certified a profile whose exact J is not 0\n");
  return failed ? kExitCheckFailed : kExitOk;
}

std::vector<Config> configurations(const std::vector<std::string>& scenarios) {
  std::vector<Config> configs;
  for (const std::string& sc : scenarios) {
    const bool case2 = sc.find("case2") != std::string::npos;
    const auto which = case2 ? gnep::PaperCase::kEarlyCrossing : gnep::PaperCase::kSimultaneousCrossing;
    if (sc.rfind("paper-", 0) == 0) {
      for (auto [n, m] : {std::pair{50, 50}, {100, 100}, {100, 160}, {160, 160}}) configs.push_back({which, n, m, 2});
    } else {
      configs.push_back({which, 80, 80, sc.rfind("three", 0) == 0 ? 3 : 4});
    }
  }
  return configs;
}

// What the runs of every configuration found, over all of them.
struct Outcome {
  std::vector<Row> rows;  // 4 per configuration, in kSolvers order
  bool missed_certificate = false;
  int failures_listed = 0;
};

// One configuration: every solver, warmed up, then `runs` seeds with the solvers interleaved.
// Returns an error message on a setup failure.
std::string run_configuration(const Config& cfg, std::size_t index, std::size_t count, const Args& a, Outcome* out) {
  auto game = gnep::GameModel::create(cfg.agents > 2 ? gnep::crowded_scenario(cfg.which, cfg.agents, cfg.n, cfg.m)
                                                      : gnep::paper_scenario(cfg.which, cfg.n, cfg.m));
  if (!game) return game.error().message;
  double profiles = 1;
  for (int i = 0; i < game->num_agents(); ++i) profiles *= game->num_strategies(i);
  const bool enumerate_once = profiles > kEnumerateOnceAbove;
  const gnep::GameData data = game->create_data();
  std::vector<gnep::Solver> solvers;
  std::vector<Row> cfg_rows;
  for (SolverKind kind : kSolvers) {
    auto s = gnep::Solver::create(*game, options_for(kind, a.threads));
    if (!s) return s.error().message;
    s->solve(*game, data, gnep::SolveRequest{});  // warm-up: caches, worker thread awake
    Row r;
    r.solver = gnep::to_string(kind);
    r.scenario = static_cast<int>(cfg.which);
    r.n = cfg.n;
    r.m = cfg.m;
    r.agents = cfg.agents;
    r.profiles = static_cast<long long>(profiles);
    r.workspace_bytes = s->workspace_bytes();
    r.game_bytes = data.memory_bytes();
    solvers.push_back(std::move(s.value()));
    cfg_rows.push_back(r);
  }
  bool exhaustive_has_eq = false;
  for (int run = 0; run < a.runs; ++run) {
    std::fprintf(stderr, "\r[%zu/%zu] case %d %dx%d (%d agents)  run %d/%d   ", index + 1, count, static_cast<int>(cfg.which),
                 cfg.n, cfg.m, cfg.agents, run + 1, a.runs);
    gnep::SolveRequest req;
    req.seed = a.seed + static_cast<std::uint64_t>(run);
    if (!enumerate_once) exhaustive_has_eq = false;  // else run 0's answer holds for every seed
    bool pso_certified = false;
    // Rotate the order so that no solver always runs first after another's cache footprint.
    for (std::size_t q = 0; q < solvers.size(); ++q) {
      const std::size_t k = (q + static_cast<std::size_t>(run)) % solvers.size();
      if (kSolvers[k] == SolverKind::kExhaustive && enumerate_once && run > 0) continue;
      gnep_testing::arm_allocation_counter();
      const auto t0 = std::chrono::steady_clock::now();
      const gnep::SolveResult res = solvers[k].solve(*game, data, req);
      const auto t1 = std::chrono::steady_clock::now();
      const long allocs = gnep_testing::disarm_allocation_counter();
      const double J = gnep::exact_criterion(*game, data, res.profile);  // the check, over the whole grid
      Row& r = cfg_rows[k];
      r.times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      r.allocations += allocs;
      r.evaluations_mean += static_cast<double>(res.evaluations);
      r.j_exact_max = std::max(r.j_exact_max, J);
      const bool certified = res.status == gnep::SolveStatus::kCertified && J <= 1e-9;
      r.certified += certified;
      ++r.runs;
      if (kSolvers[k] == SolverKind::kExhaustive) exhaustive_has_eq = certified;
      if (kSolvers[k] == SolverKind::kPso) pso_certified = certified;
    }
    if (exhaustive_has_eq && !pso_certified) {
      out->missed_certificate = true;
      if (out->failures_listed++ < 10)
        std::fprintf(stderr, "\ngnep-bench: pso missed a certificate: case %d %dx%d (%d agents) seed %llu\n",
                     static_cast<int>(cfg.which), cfg.n, cfg.m, cfg.agents, static_cast<unsigned long long>(req.seed));
    }
  }
  for (Row& r : cfg_rows) {
    r.evaluations_mean /= r.runs;
    r.time = bench::summarize(r.times);
    out->rows.push_back(r);
  }
  return {};
}

json grid_json(const Row& r) {
  json g = json::array({r.n});
  for (int i = 1; i < r.agents; ++i) g.push_back(r.m);
  return g;
}

// The table, in the paper's columns and more.
void print_table(std::FILE* text, const std::vector<Row>& rows, const Args& a) {
  std::fprintf(text, "gnep-bench: %d runs per configuration, %d solver thread(s); %s, %d cores; %s build\n\n", a.runs, a.threads,
              bench::cpu_model().c_str(), bench::cores(), GNEP_BUILD_TYPE);
  std::fprintf(text, "%-4s %-11s %-10s %16s %9s %9s %17s %8s %8s %8s %7s %9s\n", "case", "grid", "solver", "evals/grid",
              "J max", "certified", "time ms mean±95%", "p50", "p99", "max", "allocs", "memory kB");
  for (const Row& r : rows) {
    char evals[48], cert[32], mean[48];
    std::string grid = std::to_string(r.n);
    for (int i = 1; i < r.agents; ++i) grid += "x" + std::to_string(r.m);
    std::snprintf(evals, sizeof evals, "%.0f/%lld", r.evaluations_mean, r.profiles);
    std::snprintf(cert, sizeof cert, "%d/%d", r.certified, r.runs);
    std::snprintf(mean, sizeof mean, "%.3f±%.3f", r.time.mean, r.time.ci95);
    std::fprintf(text, "%-4d %-11s %-10s %16s %9.3g %9s %17s %8.3f %8.3f %8.3f %7ld %9.0f\n", r.scenario, grid.c_str(),
                r.solver.c_str(), evals, r.j_exact_max, cert, mean, r.time.p50, r.time.p99, r.time.max, r.allocations,
                static_cast<double>(r.workspace_bytes + r.game_bytes) / 1024.0);
  }
}

// Prints the speed-ups of gnep's PSO over each baseline (ratio of medians) and returns them as
// JSON; *gate_failed when some configuration's PSO p99 reached kGateMs.
json print_speedups(std::FILE* text, const std::vector<Row>& rows, bool* gate_failed) {
  std::fprintf(text, "\nspeed-up of gnep's PSO (ratio of medians, this run):\n");
  json speedups = json::array();
  *gate_failed = false;
  for (std::size_t i = 0; i < rows.size(); i += 4) {
    const Row& p = rows[i];
    if (p.time.p99 >= kGateMs) *gate_failed = true;
    std::fprintf(text, "  case %d %dx%d%s:", p.scenario, p.n, p.m, p.agents > 2 ? (" " + std::to_string(p.agents) + " agents").c_str() : "");
    for (std::size_t k = 1; k < 4; ++k) {
      const double ratio = rows[i + k].time.p50 / p.time.p50;
      std::fprintf(text, "  %s %.1fx", rows[i + k].solver.c_str(), ratio);
      speedups.push_back({{"scenario", p.scenario}, {"grid", grid_json(p)}, {"agents", p.agents}, {"baseline", rows[i + k].solver}, {"ratio_of_medians", ratio}});
    }
    std::fprintf(text, "\n");
  }
  return speedups;
}

json to_json(const Outcome& o, const json& speedups, bool gate_failed, const Args& a) {
  json out;
  out["machine"] = {{"cores", bench::cores()}, {"cpu", bench::cpu_model()}, {"compiler", std::string("gcc ") + __VERSION__},
                    {"build_type", GNEP_BUILD_TYPE}, {"threads", a.threads}};
  out["runs_per_configuration"] = a.runs;
  for (const Row& r : o.rows)
    out["rows"].push_back({{"solver", r.solver}, {"scenario", r.scenario}, {"grid", grid_json(r)}, {"agents", r.agents},
                           {"runs", r.runs}, {"certified", r.certified}, {"evaluations_mean", r.evaluations_mean}, {"grid_size", r.profiles},
                           {"j_exact_max", number_or_null(r.j_exact_max)}, {"allocations", r.allocations},
                           {"workspace_bytes", r.workspace_bytes}, {"game_bytes", r.game_bytes},
                           {"time_ms", {{"mean", r.time.mean}, {"ci95", r.time.ci95}, {"p50", r.time.p50},
                                        {"p99", r.time.p99}, {"max", r.time.max}}}});
  out["speedups"] = speedups;
  out["gates"] = {{"pso_certified_wherever_exhaustive_did", !o.missed_certificate},
                  {"pso_p99_below_50ms", !gate_failed}, {"timing_gate_enforced", !a.no_gate}};
  return out;
}

bool write_convergence_of_case2(const Args& a, std::string* error) {
  auto game = gnep::GameModel::create(gnep::paper_scenario(gnep::PaperCase::kEarlyCrossing, 160, 160));
  return write_convergence(*game, game->create_data(), a.threads, a.seed, a.convergence_path, error);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::cli;
  CLI::App app{"gnep-bench: the paper's Table I, side by side with the baselines", "gnep-bench"};
  Args a;
  add_options(app, &a);
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  std::FILE* text = a.json_out.to_stdout() ? stderr : stdout;  // stdout: the JSON document only
  if (a.quick) a.runs = 5;
  std::string error;
  if (a.convergence_only && a.convergence_path.empty())
    return fail(app, kExitUsage, "--convergence-only needs --convergence FILE");
  for (const std::string* out : {&a.convergence_path, &a.json_out.path})
    if (!out->empty() && !check_output_file(*out, &error)) return fail(app, kExitIo, error);
  if (a.convergence_only) return write_convergence_of_case2(a, &error) ? kExitOk : fail(app, kExitIo, error);
  if (a.cycle) return cycle_main(app, a);
  if (a.under_load) return under_load_main(app, a);
  if (a.scaling) return scaling_main(app, a);

  const std::vector<Config> configs = configurations(a.scenarios);
  Outcome outcome;
  for (std::size_t ci = 0; ci < configs.size(); ++ci)
    if (const std::string e = run_configuration(configs[ci], ci, configs.size(), a, &outcome); !e.empty())
      return fail(app, kExitUsage, e);
  std::fprintf(stderr, "\r%60s\r", "");

  print_table(text, outcome.rows, a);
  bool gate_failed = false;
  const json speedups = print_speedups(text, outcome.rows, &gate_failed);
  if (a.json_out.enabled) {
    const json out = to_json(outcome, speedups, gate_failed, a);
    if (a.json_out.to_file()) {
      if (!write_text_file(a.json_out.path, out.dump(2) + "\n", &error)) return fail(app, kExitIo, error);
    } else {
      std::cout << out.dump() << "\n";
    }
  }
  if (!a.convergence_path.empty()) {
    if (!write_convergence_of_case2(a, &error)) return fail(app, kExitIo, error);
    std::fprintf(text, "\nconvergence profile (use case 2, 160x160, seed %llu): %s\n", static_cast<unsigned long long>(a.seed),
                a.convergence_path.c_str());
  }
  const bool missed = outcome.missed_certificate;
  if (missed) std::fprintf(text, "\nFAIL: gnep's PSO missed a certificate that exhaustive enumeration found\n");
  if (gate_failed)
    std::fprintf(text, "\n%s: gnep's PSO p99 reached %.0f ms in some configuration\n", a.no_gate ? "note" : "FAIL", kGateMs);
  if (!missed && !gate_failed) std::fprintf(text, "\ngates: every run certified where exhaustive found an equilibrium; p99 < %.0f ms\n", kGateMs);
  return (missed || (a.no_gate ? false : gate_failed)) ? kExitCheckFailed : kExitOk;
}
