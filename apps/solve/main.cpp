// gnep-solve: build a scenario's game, solve it, and print the equilibrium (or export the game).
#include <gnep/gnep.hpp>

#include "nfg.hpp"
#include "scenario_json.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

namespace {

using nlohmann::json;
constexpr int kExitBadInput = 2, kExitInfeasible = 3;

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// "N" or "NxM", each 1..999999.
bool parse_grid(const std::string& text, int* n, int* m) {
  auto number = [](const std::string& t, int* out) {
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    *out = std::stoi(t);
    return *out >= 1;
  };
  const std::size_t x = text.find('x');
  if (x == std::string::npos) return number(text, n) && (*m = *n, true);
  return number(text.substr(0, x), n) && number(text.substr(x + 1), m);
}

void describe(const gnep::IntersectionGame& g) {
  for (int i = 0; i < g.num_agents(); ++i) {
    const gnep::AgentSpec& a = g.agent(i);
    int feasible = 0;
    for (int k = 0; k < g.num_strategies(i); ++k) feasible += g.unary_feasible(i, k);
    std::printf("agent %d '%s': from arm %d, %s turn, s=%.1f m v=%.2f m/s; %d strategies (%d feasible alone)\n", i,
                a.name.c_str(), a.route.from_arm, gnep::to_string(a.route.manoeuvre), g.state(i).s, g.state(i).v,
                g.num_strategies(i), feasible);
    for (int k = 0; k < g.num_strategies(i); ++k) {
      const gnep::UnaryTerms& u = g.unary_terms(i, k);
      std::printf("  %3d %-40s U=%8.3f %s  jerk_lon=%.2f jerk_lat=%.2f time=%.2fs limit=%.2f offset=%.3f\n", k,
                  g.grid(i).label(k).c_str(), g.unary_cost(i, k), g.unary_feasible(i, k) ? "ok " : "inf", u.jerk_lon,
                  u.jerk_lat, u.time, u.jerk_limit, u.offset);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnep-solve: a generalized Nash equilibrium of the intersection game"};
  std::string scenario = "paper-case1", grid_text = "50", solver_name = "pso", nfg_path, history_path;
  std::uint64_t seed = 1;
  int threads = 2;
  double deadline_ms = 0.0;
  bool all_eq = false, as_json = false, show = false, dump = false;
  app.add_option("--scenario", scenario, "paper-case1, paper-case2 or a scenario JSON file (docs/scenario-schema.md)");
  app.add_option("--grid", grid_text, "strategies per agent: N (N x N) or NxM (built-in scenarios)");
  app.add_option("--solver", solver_name, "pso (gnep's), pso-paper (the paper's plain PSO), ibr or exhaustive")
      ->check(CLI::IsMember({"pso", "pso-paper", "ibr", "exhaustive"}));
  app.add_option("--seed", seed, "random seed");
  app.add_option("--threads", threads, "solver threads")->check(CLI::Range(1, 2));
  app.add_option("--deadline-ms", deadline_ms, "time budget of the solve [ms]; 0: none")->check(CLI::NonNegativeNumber);
  app.add_flag("--all-equilibria", all_eq, "report every pure GNE (exhaustive) or every certified one found (pso)");
  app.add_option("--export-nfg", nfg_path, "write the game in Gambit's .nfg format to this file");
  app.add_option("--history-csv", history_path, "write the convergence profile (iteration, best J_hat, mean J_hat)");
  app.add_flag("--json", as_json, "one JSON object on stdout");
  app.add_flag("--describe", show, "print every strategy with its cost terms");
  app.add_flag("--dump-scenario", dump, "print the scenario as JSON and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  int n_ego = 0, n_opp = 0;
  gnep::Expected<gnep::ScenarioSpec> spec = gnep::make_error(gnep::Errc::kInvalidArgument, "");
  if (scenario == "paper-case1" || scenario == "paper-case2") {
    if (!parse_grid(grid_text, &n_ego, &n_opp)) {
      std::fprintf(stderr, "gnep-solve: --grid: expected N or NxM with N, M >= 1, got '%s'\n", grid_text.c_str());
      return kExitBadInput;
    }
    spec = gnep::io::builtin_scenario(scenario, n_ego, n_opp);
  } else {
    spec = gnep::io::load_scenario_file(scenario);
  }
  if (!spec) {
    std::fprintf(stderr, "gnep-solve: %s\n", spec.error().message.c_str());
    return kExitBadInput;
  }
  if (dump) {
    std::cout << gnep::io::scenario_to_json(spec.value()).dump(2) << "\n";
    return 0;
  }
  gnep::GameCapacity cap;
  cap.max_strategies = 4096;
  auto game = gnep::IntersectionGame::create(spec.value(), cap);
  if (!game) {
    std::fprintf(stderr, "gnep-solve: %s\n", game.error().message.c_str());
    return kExitBadInput;
  }
  if (show) describe(game.value());
  if (!nfg_path.empty()) {
    std::ofstream out(nfg_path);
    std::string err;
    gnep::io::NfgSummary sum;
    if (!out || !gnep::io::write_nfg(game.value(), out, &sum, &err)) {
      std::fprintf(stderr, "gnep-solve: %s\n", err.empty() ? ("cannot write " + nfg_path).c_str() : err.c_str());
      return kExitBadInput;
    }
    if (!as_json) {
      int left_out = 0;
      for (int i = 0; i < game->num_agents(); ++i) left_out += sum.left_out[i];
      std::printf("wrote %s: %lld profiles, %lld infeasible (penalty payoff P = %.0f), %d strategies outside "
                  "their own limits left out\nhow to read it: %s\n",
                  nfg_path.c_str(), sum.profiles, sum.infeasible, sum.penalty, left_out, gnep::io::kNfgRule);
    }
  }
  if (game->num_agents() < 2) {
    std::fprintf(stderr, "gnep-solve: the solvers need at least 2 agents\n");
    return kExitBadInput;
  }

  gnep::SolverKind kind = gnep::SolverKind::kPso;
  gnep::parse_solver_kind(solver_name.c_str(), &kind);
  gnep::SolverOptions opt = kind == gnep::SolverKind::kPsoPaper ? gnep::SolverOptions::paper() : gnep::SolverOptions{};
  opt.kind = kind;
  opt.threads = threads;
  if (all_eq) {
    long long total = 1;
    for (int i = 0; i < game->num_agents(); ++i) total *= game->num_strategies(i);
    opt.max_equilibria = static_cast<int>(std::min<long long>(total, 1000000));
    opt.collect_equilibria = true;
  }
  auto solver = gnep::Solver::create(game.value(), opt);
  if (!solver) {
    std::fprintf(stderr, "gnep-solve: %s\n", solver.error().message.c_str());
    return kExitBadInput;
  }
  gnep::SolveRequest req;
  req.seed = seed;
  if (deadline_ms > 0.0)
    req.deadline = gnep::Clock::now() + std::chrono::duration_cast<gnep::Clock::duration>(
                                            std::chrono::duration<double, std::milli>(deadline_ms));
  const gnep::SolveResult r = solver->solve(game.value(), req);

  if (!history_path.empty()) {
    std::ofstream h(history_path);
    h << "iteration,best_j_hat,mean_j_hat\n";
    for (int it = 0; it < solver->history_size(); ++it)
      h << it << ',' << solver->history_best()[it] << ',' << solver->history_mean()[it] << '\n';
  }
  const int n = r.num_agents;
  if (as_json) {
    json out;
    out["status"] = gnep::to_string(r.status);
    out["solver"] = gnep::to_string(kind);
    out["scenario"] = spec->name;
    for (int i = 0; i < n; ++i) {
      out["grid"].push_back(game->num_strategies(i));
      out["profile"].push_back(r.profile[i]);
      out["costs"].push_back(number_or_null(r.cost[i]));
      out["strategies"].push_back(game->grid(i).label(r.profile[i]));
    }
    out["j_hat"] = number_or_null(r.j_hat);
    out["j_exact"] = number_or_null(r.j_exact);
    out["evaluations"] = r.evaluations;
    out["iterations"] = r.iterations;
    out["time_ms"] = r.time_ms;
    out["seed"] = seed;
    out["threads"] = threads;
    out["equilibria"] = json::array();
    for (int e = 0; e < solver->num_equilibria(); ++e) {
      json tuple = json::array();
      for (int i = 0; i < n; ++i) tuple.push_back(solver->equilibrium(e)[i]);
      out["equilibria"].push_back(tuple);
    }
    out["equilibria_found"] = r.num_equilibria;
    std::cout << out.dump() << "\n";
  } else {
    std::printf("%s on %s (%dx%d), seed %llu, %d thread(s)\n", gnep::to_string(kind), spec->name.c_str(),
                game->num_strategies(0), game->num_strategies(1), static_cast<unsigned long long>(seed), threads);
    std::printf("status      %s\n", gnep::to_string(r.status));
    for (int i = 0; i < n; ++i)
      std::printf("agent %d     %-6s strategy %3d  %s  Q=%.4f\n", i, game->agent(i).name.c_str(), r.profile[i],
                  game->grid(i).label(r.profile[i]).c_str(), r.cost[i]);
    std::printf("J exact     %.6g   J_hat %.6g\n", r.j_exact, r.j_hat);
    std::printf("evaluations %lld of %lld pairs, %d iterations, %.3f ms\n", static_cast<long long>(r.evaluations),
                static_cast<long long>(game->num_strategies(0)) * game->num_strategies(1), r.iterations, r.time_ms);
    std::printf("equilibria  %d found\n", r.num_equilibria);
  }
  if (r.status == gnep::SolveStatus::kInvalidInput) return kExitBadInput;
  if (r.status == gnep::SolveStatus::kInfeasible) return kExitInfeasible;
  return 0;
}
