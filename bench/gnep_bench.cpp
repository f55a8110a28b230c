// gnep-bench: the paper's Table I (50x50 .. 160x160 strategy grids, both paper cases), with
// gnep's PSO, the paper's plain PSO, iterated best response and exhaustive enumeration solving
// the same problems in the same run, interleaved. Every answer is checked with the exact J over
// the whole grid. Exit status 5 (docs/cli.md) if gnep's PSO misses a certificate that exhaustive
// enumeration proves exists, or (unless --no-timing-gate) if its p99 reaches 50 ms.
#include "bench_support.hpp"
#include "cli.hpp"
#include "counting_allocator.hpp"

#include <gnep/gnep.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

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
  int n, m;
};

struct Row {
  std::string solver;
  int scenario = 0, n = 0, m = 0, runs = 0, certified = 0;
  double evaluations_mean = 0, j_exact_max = 0;
  long allocations = 0;
  std::size_t workspace_bytes = 0, game_bytes = 0;
  std::vector<double> times;
  bench::Summary time;
};

gnep::SolverOptions options_for(SolverKind kind, int threads) {
  gnep::SolverOptions o = kind == SolverKind::kPsoPaper ? gnep::SolverOptions::paper() : gnep::SolverOptions{};
  o.kind = kind;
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

}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::cli;
  CLI::App app{"gnep-bench: the paper's Table I, side by side with the baselines", "gnep-bench"};
  int runs = 100, threads = 2;
  std::uint64_t seed = 1;
  bool quick = false, no_gate = false, convergence_only = false;
  std::string convergence_path;
  JsonTarget json_out;
  std::vector<std::string> scenarios{"paper-case1", "paper-case2"};
  CLI::Option* runs_opt = app.add_option("--runs", runs, "runs per configuration (distinct seeds)")
                              ->capture_default_str()
                              ->check(integer_in(1, 100000));
  app.add_flag("--quick", quick, "5 runs per configuration (CI smoke)")->excludes(runs_opt);
  app.add_option("--seed", seed, "first seed")->capture_default_str()->check(seed_value());
  app.add_option("--threads", threads, "solver threads")->capture_default_str()->check(integer_in(1, 2));
  app.add_option("--scenario", scenarios, "paper cases to run (comma list)")
      ->capture_default_str()
      ->delimiter(',')
      ->check(CLI::IsMember({"paper-case1", "paper-case2"}));
  add_json(app, &json_out, "the figures as JSON");
  app.add_option("--convergence", convergence_path, "write the convergence profile of use case 2 (160x160) as CSV");
  app.add_flag("--no-timing-gate", no_gate, "do not fail on p99 >= 50 ms (shared CI machines); certification still gates");
  app.add_flag("--convergence-only", convergence_only, "only write the --convergence CSV");
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  std::FILE* text = json_out.to_stdout() ? stderr : stdout;  // stdout: the JSON document only
  if (quick) runs = 5;
  std::string error;
  if (convergence_only && convergence_path.empty())
    return fail(app, kExitUsage, "--convergence-only needs --convergence FILE");
  for (const std::string* out : {&convergence_path, &json_out.path})
    if (!out->empty() && !check_output_file(*out, &error)) return fail(app, kExitIo, error);
  if (convergence_only) {
    auto game = gnep::GameModel::create(gnep::paper_scenario(gnep::PaperCase::kEarlyCrossing, 160, 160));
    if (!write_convergence(*game, game->create_data(), threads, seed, convergence_path, &error)) return fail(app, kExitIo, error);
    return kExitOk;
  }
  std::vector<int> cases;
  for (const std::string& sc : scenarios) cases.push_back(sc == "paper-case1" ? 1 : 2);

  std::vector<Config> configs;
  for (int c : cases)
    for (auto [n, m] : {std::pair{50, 50}, {100, 100}, {100, 160}, {160, 160}})
      configs.push_back({static_cast<gnep::PaperCase>(c), n, m});

  std::vector<Row> rows;
  bool missed_certificate = false;
  int failures_listed = 0;
  for (std::size_t ci = 0; ci < configs.size(); ++ci) {
    const Config& cfg = configs[ci];
    auto game = gnep::GameModel::create(gnep::paper_scenario(cfg.which, cfg.n, cfg.m));
    if (!game) {
      return fail(app, kExitUsage, game.error().message);
    }
    const gnep::GameData data = game->create_data();
    std::vector<gnep::Solver> solvers;
    std::vector<Row> cfg_rows;
    for (SolverKind kind : kSolvers) {
      auto s = gnep::Solver::create(*game, options_for(kind, threads));
      if (!s) {
        return fail(app, kExitUsage, s.error().message);
      }
      s->solve(*game, data, gnep::SolveRequest{});  // warm-up: caches, worker thread awake
      Row r;
      r.solver = gnep::to_string(kind);
      r.scenario = static_cast<int>(cfg.which);
      r.n = cfg.n;
      r.m = cfg.m;
      r.workspace_bytes = s->workspace_bytes();
      r.game_bytes = data.memory_bytes();
      solvers.push_back(std::move(s.value()));
      cfg_rows.push_back(r);
    }
    for (int run = 0; run < runs; ++run) {
      std::fprintf(stderr, "\r[%zu/%zu] case %d %dx%d  run %d/%d   ", ci + 1, configs.size(), static_cast<int>(cfg.which), cfg.n,
                   cfg.m, run + 1, runs);
      gnep::SolveRequest req;
      req.seed = seed + static_cast<std::uint64_t>(run);
      bool exhaustive_has_eq = false, pso_certified = false;
      // Rotate the order so that no solver always runs first after another's cache footprint.
      for (std::size_t q = 0; q < solvers.size(); ++q) {
        const std::size_t k = (q + static_cast<std::size_t>(run)) % solvers.size();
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
        missed_certificate = true;
        if (failures_listed++ < 10)
          std::fprintf(stderr, "\ngnep-bench: pso missed a certificate: case %d %dx%d seed %llu\n", static_cast<int>(cfg.which), cfg.n,
                       cfg.m, static_cast<unsigned long long>(req.seed));
      }
    }
    for (Row& r : cfg_rows) {
      r.evaluations_mean /= r.runs;
      r.time = bench::summarize(r.times);
      rows.push_back(r);
    }
  }
  std::fprintf(stderr, "\r%60s\r", "");

  // The table, in the paper's columns and more.
  std::fprintf(text, "gnep-bench: %d runs per configuration, %d solver thread(s); %s, %d cores; %s build\n\n", runs, threads,
              bench::cpu_model().c_str(), bench::cores(), GNEP_BUILD_TYPE);
  std::fprintf(text, "%-4s %-9s %-10s %16s %9s %9s %17s %8s %8s %8s %7s %9s\n", "case", "grid", "solver", "evals/grid",
              "J max", "certified", "time ms mean±95%", "p50", "p99", "max", "allocs", "memory kB");
  for (const Row& r : rows) {
    char grid[32], evals[48], cert[32], mean[48];
    std::snprintf(grid, sizeof grid, "%dx%d", r.n, r.m);
    std::snprintf(evals, sizeof evals, "%.0f/%d", r.evaluations_mean, r.n * r.m);
    std::snprintf(cert, sizeof cert, "%d/%d", r.certified, r.runs);
    std::snprintf(mean, sizeof mean, "%.3f±%.3f", r.time.mean, r.time.ci95);
    std::fprintf(text, "%-4d %-9s %-10s %16s %9.3g %9s %17s %8.3f %8.3f %8.3f %7ld %9.0f\n", r.scenario, grid,
                r.solver.c_str(), evals, r.j_exact_max, cert, mean, r.time.p50, r.time.p99, r.time.max, r.allocations,
                static_cast<double>(r.workspace_bytes + r.game_bytes) / 1024.0);
  }
  std::fprintf(text, "\nspeed-up of gnep's PSO (ratio of medians, this run):\n");
  json speedups = json::array();
  bool gate_failed = false;
  for (std::size_t i = 0; i < rows.size(); i += 4) {
    const Row& p = rows[i];
    if (p.time.p99 >= kGateMs) gate_failed = true;
    std::fprintf(text, "  case %d %dx%d:", p.scenario, p.n, p.m);
    for (std::size_t k = 1; k < 4; ++k) {
      const double ratio = rows[i + k].time.p50 / p.time.p50;
      std::fprintf(text, "  %s %.1fx", rows[i + k].solver.c_str(), ratio);
      speedups.push_back({{"scenario", p.scenario}, {"grid", {p.n, p.m}}, {"baseline", rows[i + k].solver}, {"ratio_of_medians", ratio}});
    }
    std::fprintf(text, "\n");
  }

  if (json_out.enabled) {
    json out;
    out["machine"] = {{"cores", bench::cores()}, {"cpu", bench::cpu_model()}, {"compiler", std::string("gcc ") + __VERSION__},
                      {"build_type", GNEP_BUILD_TYPE}, {"threads", threads}};
    out["runs_per_configuration"] = runs;
    for (const Row& r : rows)
      out["rows"].push_back({{"solver", r.solver}, {"scenario", r.scenario}, {"grid", {r.n, r.m}}, {"runs", r.runs},
                             {"certified", r.certified}, {"evaluations_mean", r.evaluations_mean}, {"grid_size", r.n * r.m},
                             {"j_exact_max", number_or_null(r.j_exact_max)}, {"allocations", r.allocations},
                             {"workspace_bytes", r.workspace_bytes}, {"game_bytes", r.game_bytes},
                             {"time_ms", {{"mean", r.time.mean}, {"ci95", r.time.ci95}, {"p50", r.time.p50},
                                          {"p99", r.time.p99}, {"max", r.time.max}}}});
    out["speedups"] = speedups;
    out["gates"] = {{"pso_certified_wherever_exhaustive_did", !missed_certificate},
                    {"pso_p99_below_50ms", !gate_failed}, {"timing_gate_enforced", !no_gate}};
    if (json_out.to_file()) {
      if (!write_text_file(json_out.path, out.dump(2) + "\n", &error)) return fail(app, kExitIo, error);
    } else {
      std::cout << out.dump() << "\n";
    }
  }
  if (!convergence_path.empty()) {
    auto game = gnep::GameModel::create(gnep::paper_scenario(gnep::PaperCase::kEarlyCrossing, 160, 160));
    if (!write_convergence(*game, game->create_data(), threads, seed, convergence_path, &error)) return fail(app, kExitIo, error);
    std::fprintf(text, "\nconvergence profile (use case 2, 160x160, seed %llu): %s\n", static_cast<unsigned long long>(seed),
                convergence_path.c_str());
  }
  if (missed_certificate) std::fprintf(text, "\nFAIL: gnep's PSO missed a certificate that exhaustive enumeration found\n");
  if (gate_failed)
    std::fprintf(text, "\n%s: gnep's PSO p99 reached %.0f ms in some configuration\n", no_gate ? "note" : "FAIL", kGateMs);
  if (!missed_certificate && !gate_failed) std::fprintf(text, "\ngates: every run certified where exhaustive found an equilibrium; p99 < %.0f ms\n", kGateMs);
  return (missed_certificate || (gate_failed && !no_gate)) ? kExitCheckFailed : kExitOk;
}
