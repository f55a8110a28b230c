// gnep-solve: build a scenario's game, solve it, and print the equilibrium (or export the game).
#include <gnep/gnep.hpp>

#include "cli.hpp"
#include "nfg.hpp"
#include "scenario_json.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <iostream>
#include <string>

namespace {

using nlohmann::json;
using namespace gnep::cli;
constexpr int kMaxGrid = 1024;  // strategies per agent (docs/cli.md, docs/scenario-schema.md)

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// "N" or "NxM", each 1..kMaxGrid.
bool parse_grid(const std::string& text, int* n, int* m) {
  auto number = [](const std::string& t, int* out) {
    if (t.empty() || t.size() > 4 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    *out = std::stoi(t);
    return *out >= 1 && *out <= kMaxGrid;
  };
  const std::size_t x = text.find('x');
  if (x == std::string::npos) return number(text, n) && (*m = *n, true);
  return number(text.substr(0, x), n) && number(text.substr(x + 1), m);
}

// "50x50x12" and the number of profiles (their product).
std::string grid_text_of(const gnep::GameModel& g, long long* profiles) {
  std::string text;
  *profiles = 1;
  for (int i = 0; i < g.num_agents(); ++i) {
    text += (i ? "x" : "") + std::to_string(g.num_strategies(i));
    *profiles *= g.num_strategies(i);
  }
  return text;
}

void describe(const gnep::GameModel& g, const gnep::GameData& data) {
  for (int i = 0; i < g.num_agents(); ++i) {
    const gnep::AgentSpec& a = g.agent(i);
    int feasible = 0;
    for (int k = 0; k < g.num_strategies(i); ++k) feasible += data.unary_feasible(i, k);
    std::printf("agent %d '%s': from arm %d, %s turn, s=%.1f m v=%.2f m/s; %d strategies (%d feasible alone)\n", i,
                a.name.c_str(), a.route.from_arm, gnep::to_string(a.route.manoeuvre), data.state(i).s, data.state(i).v,
                g.num_strategies(i), feasible);
    for (int k = 0; k < g.num_strategies(i); ++k) {
      const gnep::UnaryTerms& u = data.unary_terms(i, k);
      std::printf("  %3d %-40s U=%8.3f %s  jerk_lon=%.2f jerk_lat=%.2f time=%.2fs limit=%.2f offset=%.3f\n", k,
                  g.grid(i).label(k).c_str(), data.unary_cost(i, k), data.unary_feasible(i, k) ? "ok " : "inf", u.jerk_lon,
                  u.jerk_lat, u.time, u.jerk_limit, u.offset);
    }
  }
}

struct Args {
  std::string scenario = "paper-case1", grid_text = "50", solver_name = "pso", nfg_path, history_path, paths_path;
  std::uint64_t seed = 1;
  int threads = 2;
  double deadline_ms = 0.0;
  bool all_eq = false, show = false, dump = false;
  JsonTarget json_out;
  CLI::Option* grid_opt = nullptr;
};

void add_options(CLI::App& app, Args* a) {
  app.add_option("--scenario", a->scenario, "a built-in scenario (paper-case1, paper-case2, three-cars, four-cars, three-cars-case2, four-cars-case2) or a "
                 "scenario JSON file (docs/scenario-schema.md)")
      ->capture_default_str();
  a->grid_opt =
      app.add_option("--grid", a->grid_text, "strategies per agent of a built-in scenario: N (N x N) or NxM, 1..1024")
          ->capture_default_str();
  app.add_option("--solver", a->solver_name, "pso (gnep's), pso-paper (the paper's plain PSO), ibr or exhaustive")
      ->capture_default_str()
      ->check(CLI::IsMember({"pso", "pso-paper", "ibr", "exhaustive"}));
  app.add_option("--seed", a->seed, "random seed")->capture_default_str()->check(seed_value());
  app.add_option("--threads", a->threads, "solver threads")->capture_default_str()->check(integer_in(1, 2));
  app.add_option("--deadline-ms", a->deadline_ms, "time budget of the solve [ms]; 0: none")
      ->capture_default_str()
      ->check(real_in(0.0, 1e7));
  app.add_flag("--all-equilibria", a->all_eq,
               "list every pure GNE (exhaustive) or every certified one found (pso; the returned profile is the "
               "one without this flag), the returned one marked *");
  app.add_option("--export-nfg", a->nfg_path, "write the game in Gambit's .nfg format to this file");
  app.add_option("--history-csv", a->history_path,
                 "write the convergence profile (iteration, best J_hat, mean J_hat); pso and pso-paper only");
  add_json(app, &a->json_out, "the result as one JSON object");
  app.add_flag("--describe", a->show, "print every strategy with its cost terms");
  app.add_option("--export-paths", a->paths_path,
                 "write every manoeuvre's reference path of the scenario's map as CSV (arm, manoeuvre, s [m], x, y "
                 "[m], yaw [rad], kappa [1/m], dkappa [1/m^2], every 0.1 m) to this file and exit");
  app.add_flag("--dump-scenario", a->dump, "print the scenario as JSON (the format of --scenario FILE) and exit");
}

bool is_builtin(const std::string& scenario) { return gnep::io::is_builtin_scenario(scenario); }

// The scenario of --scenario (and --grid for a built-in one); *usage_error set on failure.
gnep::Expected<gnep::ScenarioSpec> load_scenario(const Args& a, std::string* usage_error) {
  const auto failed = [usage_error](std::string message) {
    *usage_error = std::move(message);
    return gnep::Expected<gnep::ScenarioSpec>(gnep::make_error(gnep::Errc::kInvalidArgument, *usage_error));
  };
  if (is_builtin(a.scenario)) {
    int n_ego = 0, n_opp = 0;
    if (!parse_grid(a.grid_text, &n_ego, &n_opp))
      return failed("--grid: expected N or NxM with 1 <= N, M <= 1024, got '" + a.grid_text + "'");
    auto spec = gnep::io::builtin_scenario(a.scenario, n_ego, n_opp);
    if (!spec) return failed(spec.error().message);
    return spec;
  }
  if (a.grid_opt->count() > 0)
    return failed("--grid applies to the built-in scenarios; set agents[i].grid in " + a.scenario + " instead");
  json doc;
  std::string error;
  if (!read_json_file(a.scenario, &doc, &error)) {
    const bool missing = error.find("no such file") != std::string::npos && a.scenario.find('.') == std::string::npos;
    return failed(missing ? "--scenario: '" + a.scenario + "' is neither a built-in scenario (" + gnep::io::builtin_scenario_list() + ") nor a file" : error);
  }
  auto spec = gnep::io::scenario_from_json(doc);
  if (!spec) return failed(a.scenario + ": " + spec.error().message);
  return spec;
}

// --export-nfg: writes the game; false with *error on an I/O failure.
bool export_nfg(const gnep::GameModel& game, const gnep::GameData& data, const Args& a, std::string* error) {
  std::ofstream out(a.nfg_path);
  gnep::io::NfgSummary sum;
  std::string err;
  if (!out || !gnep::io::write_nfg(game, data, out, &sum, &err)) {
    *error = err.empty() ? a.nfg_path + ": cannot write" : a.nfg_path + ": " + err;
    return false;
  }
  if (!a.json_out.to_stdout()) {
    int left_out = 0;
    for (int i = 0; i < game.num_agents(); ++i) left_out += sum.left_out[i];
    std::printf("wrote %s: %lld profiles, %lld infeasible (penalty payoff P = %.0f), %d strategies outside "
                "their own limits left out\nhow to read it: %s\n",
                a.nfg_path.c_str(), sum.profiles, sum.infeasible, sum.penalty, left_out, gnep::io::kNfgRule);
  }
  return true;
}

bool write_history(const gnep::Solver& solver, const std::string& path, std::string* error) {
  std::ostringstream h;
  h << "iteration,best_j_hat,mean_j_hat\n";
  for (int it = 0; it < solver.history_size(); ++it)
    h << it << ',' << solver.history_best()[it] << ',' << solver.history_mean()[it] << '\n';
  return write_text_file(path, h.str(), error);
}

json result_json(const gnep::GameModel& game, const gnep::Solver& solver, const gnep::SolveResult& r,
                 gnep::SolverKind kind, const std::string& name, long long profiles, const Args& a) {
  const int n = r.num_agents;
  json out;
  out["status"] = gnep::to_string(r.status);
  out["solver"] = gnep::to_string(kind);
  out["scenario"] = name;
  for (int i = 0; i < n; ++i) {
    out["grid"].push_back(game.num_strategies(i));
    out["profile"].push_back(r.profile[i]);
    out["costs"].push_back(number_or_null(r.cost[i]));
    out["strategies"].push_back(game.grid(i).label(r.profile[i]));
  }
  out["profiles"] = profiles;
  out["j_hat"] = number_or_null(r.j_hat);
  out["j_exact"] = number_or_null(r.j_exact);
  out["evaluations"] = r.evaluations;
  out["iterations"] = r.iterations;
  out["time_ms"] = r.time_ms;
  out["seed"] = a.seed;
  out["threads"] = a.threads;
  out["equilibria"] = json::array();
  for (int e = 0; e < solver.num_equilibria(); ++e) {
    json tuple = json::array();
    for (int i = 0; i < n; ++i) tuple.push_back(solver.equilibrium(e)[i]);
    out["equilibria"].push_back(tuple);
  }
  out["equilibria_found"] = r.num_equilibria;
  return out;
}

// Every equilibrium kept, with its costs and total (* marks the returned one).
void print_equilibria(const gnep::GameModel& game, const gnep::GameData& data, const gnep::Solver& solver, const gnep::SolveResult& r) {
  const int n = r.num_agents;
  for (int e = 0; e < solver.num_equilibria(); ++e) {
    const gnep::Profile& p = solver.equilibrium(e);
    const gnep::ProfileReport rep = gnep::evaluate(game, data, p);
    double total = 0.0;
    std::string costs, strategies;
    bool same = true;
    for (int i = 0; i < n; ++i) {
      total += rep.cost[i];
      char buf[48];
      std::snprintf(buf, sizeof buf, "%sQ%d=%.4f", i ? " " : "", i, rep.cost[i]);
      costs += buf;
      strategies += (i ? ", " : "") + std::to_string(p[i]);
      same = same && p[i] == r.profile[i];
    }
    std::printf("  %s [%s]  %s  total %.4f\n", same ? "*" : " ", strategies.c_str(), costs.c_str(), total);
  }
}

void print_result(const gnep::GameModel& game, const gnep::GameData& data, const gnep::Solver& solver, const gnep::SolveResult& r,
                  gnep::SolverKind kind, const std::string& name, const std::string& grid_label, long long profiles,
                  const Args& a) {
  std::printf("%s on %s (%s), seed %llu, %d thread(s)\n", gnep::to_string(kind), name.c_str(), grid_label.c_str(),
              static_cast<unsigned long long>(a.seed), a.threads);
  std::printf("status      %s\n", gnep::to_string(r.status));
  for (int i = 0; i < r.num_agents; ++i)
    std::printf("agent %d     %-6s strategy %3d  %s  Q=%.4f\n", i, game.agent(i).name.c_str(), r.profile[i],
                game.grid(i).label(r.profile[i]).c_str(), r.cost[i]);
  std::printf("J exact     %.6g   J_hat %.6g\n", r.j_exact, r.j_hat);
  std::printf("evaluations %lld of %lld profiles, %d iterations, %.3f ms\n", static_cast<long long>(r.evaluations),
              profiles, r.iterations, r.time_ms);
  std::printf("equilibria  %d found\n", r.num_equilibria);
  if (a.all_eq) print_equilibria(game, data, solver, r);
}

gnep::SolverOptions solver_options(gnep::SolverKind kind, long long profiles, const Args& a) {
  gnep::SolverOptions opt = gnep::SolverOptions::of(kind);
  opt.threads = a.threads;
  if (a.all_eq) {
    opt.max_equilibria = static_cast<int>(std::min<long long>(profiles, 1000000));
    opt.collect_equilibria = true;
  }
  return opt;
}

int exit_code_of(gnep::SolveStatus status) {
  if (status == gnep::SolveStatus::kInvalidInput) return kExitUsage;
  if (status == gnep::SolveStatus::kInfeasible) return kExitNoPlan;
  if (status == gnep::SolveStatus::kDeadline) return kExitDeadline;
  return kExitOk;
}

// Every manoeuvre's reference path of the map, sampled every 0.1 m, as CSV.
bool export_paths(const gnep::IntersectionSpec& map, const std::string& path, std::string* error) {
  auto x = gnep::Intersection::create(map);
  if (!x) {
    *error = x.error().message;
    return false;
  }
  std::ostringstream o;
  o << "arm,manoeuvre,s,x,y,yaw,kappa,dkappa\n";
  char line[256];
  for (int arm = 0; arm < 4; ++arm)
    for (gnep::Manoeuvre m : {gnep::Manoeuvre::kLeft, gnep::Manoeuvre::kStraight, gnep::Manoeuvre::kRight}) {
      auto p = x->reference_path({arm, m});
      if (!p) {
        *error = p.error().message;
        return false;
      }
      for (int i = 0; i * 0.1 <= p->length(); ++i) {
        const gnep::PathPoint q = p->at(i * 0.1);
        std::snprintf(line, sizeof line, "%d,%s,%.2f,%.4f,%.4f,%.6f,%.6f,%.6f\n", arm, gnep::to_string(m), i * 0.1, q.x,
                      q.y, q.yaw, q.kappa, q.dkappa);
        o << line;
      }
    }
  return write_text_file(path, o.str(), error);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gnep-solve: a generalized Nash equilibrium of the intersection game", "gnep-solve"};
  Args a;
  add_options(app, &a);
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;

  std::string error;
  const gnep::Expected<gnep::ScenarioSpec> spec = load_scenario(a, &error);
  if (!spec) return fail(app, kExitUsage, error);
  const std::string where = is_builtin(a.scenario) ? "" : a.scenario + ": ";
  if (a.dump) {
    std::cout << gnep::io::scenario_to_json(spec.value()).dump(2) << "\n";
    return kExitOk;
  }
  if (!a.paths_path.empty()) {
    if (!export_paths(spec->intersection, a.paths_path, &error)) return fail(app, kExitIo, error);
    return kExitOk;
  }
  gnep::SolverKind kind = gnep::SolverKind::kPso;
  gnep::parse_solver_kind(a.solver_name.c_str(), &kind);
  if (!a.history_path.empty() && kind != gnep::SolverKind::kPso && kind != gnep::SolverKind::kPsoPaper)
    return fail(app, kExitUsage, "--history-csv: only pso and pso-paper iterate (got --solver " + a.solver_name + ")");
  for (const std::string* out : {&a.nfg_path, &a.history_path, &a.json_out.path})
    if (!out->empty() && !check_output_file(*out, &error)) return fail(app, kExitIo, error);

  gnep::GameCapacity cap;
  cap.max_strategies = kMaxGrid;
  auto game = gnep::GameModel::create(spec.value(), cap);
  if (!game) return fail(app, kExitUsage, where + game.error().message);
  if (game->num_agents() < 2)
    return fail(app, kExitUsage, where + "agents: the solvers need 2..8 agents, got " +
                                     std::to_string(game->num_agents()));
  const gnep::GameData data = game->create_data();
  if (a.show) describe(*game, data);
  if (!a.nfg_path.empty() && !export_nfg(*game, data, a, &error)) return fail(app, kExitIo, error);

  long long profiles = 1;
  const std::string grid_label = grid_text_of(*game, &profiles);
  auto solver = gnep::Solver::create(*game, solver_options(kind, profiles, a));
  if (!solver) return fail(app, kExitUsage, solver.error().message);
  gnep::SolveRequest req;
  req.seed = a.seed;
  if (a.deadline_ms > 0.0)
    req.deadline = gnep::Clock::now() + std::chrono::duration_cast<gnep::Clock::duration>(
                                            std::chrono::duration<double, std::milli>(a.deadline_ms));
  const gnep::SolveResult r = solver->solve(*game, data, req);

  if (!a.history_path.empty() && !write_history(solver.value(), a.history_path, &error)) return fail(app, kExitIo, error);
  if (a.json_out.enabled) {
    const json out = result_json(*game, solver.value(), r, kind, spec->name, profiles, a);
    if (a.json_out.to_file()) {
      if (!write_text_file(a.json_out.path, out.dump() + "\n", &error)) return fail(app, kExitIo, error);
    } else {
      std::cout << out.dump() << "\n";
    }
  }
  if (!a.json_out.to_stdout()) print_result(*game, data, solver.value(), r, kind, spec->name, grid_label, profiles, a);
  return exit_code_of(r.status);
}
