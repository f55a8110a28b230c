// Solver: every library solver (pso, pso-paper, ibr, exhaustive) on a Game or a TableGame, with its
// options as keyword arguments and a deadline; the GIL is released while it solves.
#include "convert.hpp"
#include "model.hpp"

#include <gnep/solver/solver.hpp>

#include <nanobind/stl/string.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

#include <chrono>
#include <limits>
#include <memory>
#include <optional>

namespace gnep_py {

gnep::Profile profile_of(const std::vector<int>& p, int n, const char* what);

namespace {

struct Result {
  std::string solver, status;
  std::vector<int> profile;
  double j_hat = 0.0, j_exact = 0.0, time_ms = 0.0;
  std::vector<double> cost;
  std::int64_t evaluations = 0, work = 0;
  bool cut_short = false;
  int iterations = 0, num_equilibria = 0;
  std::vector<std::vector<int>> equilibria;
};

const char* selection_names = "min-total-cost, min-ego-cost, first-found";

gnep::SolverOptions options_from(const std::string& name, const nb::kwargs& kw) {
  gnep::SolverKind kind;
  if (!gnep::parse_solver_kind(name.c_str(), &kind))
    raise_value_error("solver: unknown solver '" + name + "' (pso, pso-paper, ibr, exhaustive)");
  gnep::SolverOptions o = gnep::SolverOptions::of(kind);
  for (auto [key_h, value] : kw) {
    const std::string key = nb::cast<std::string>(key_h);
    try {
      if (key == "threads") o.threads = nb::cast<int>(value);
      else if (key == "particles") o.particles = nb::cast<int>(value);
      else if (key == "max_iterations") o.max_iterations = nb::cast<int>(value);
      else if (key == "sample_size") o.sample_size = nb::cast<int>(value);
      else if (key == "elite_size") o.elite_size = nb::cast<int>(value);
      else if (key == "omega") o.omega = nb::cast<double>(value);
      else if (key == "c1") o.c1 = nb::cast<double>(value);
      else if (key == "c2") o.c2 = nb::cast<double>(value);
      else if (key == "c_dev") o.c_dev = nb::cast<double>(value);
      else if (key == "tolerance") o.tolerance = nb::cast<double>(value);
      else if (key == "max_equilibria") o.max_equilibria = nb::cast<int>(value);
      else if (key == "collect_equilibria") o.collect_equilibria = nb::cast<bool>(value);
      else if (key == "ego") o.ego = nb::cast<int>(value);
      else if (key == "max_ibr_rounds") o.max_ibr_rounds = nb::cast<int>(value);
      else if (key == "selection") {
        const std::string s = nb::cast<std::string>(value);
        if (s == "min-total-cost") o.selection = gnep::SelectionRule::kMinTotalCost;
        else if (s == "min-ego-cost") o.selection = gnep::SelectionRule::kMinEgoCost;
        else if (s == "first-found") o.selection = gnep::SelectionRule::kFirstFound;
        else raise_value_error("selection: unknown rule '" + s + "' (" + selection_names + ")");
      } else {
        raise_value_error("solver option '" + key + "': unknown (threads, particles, max_iterations, sample_size, "
                          "elite_size, omega, c1, c2, c_dev, tolerance, max_equilibria, collect_equilibria, "
                          "selection, ego, max_ibr_rounds)");
      }
    } catch (const nb::cast_error&) {
      raise_value_error("solver option '" + key + "': wrong type");
    }
  }
  return o;
}

gnep::SolveRequest request_of(std::uint64_t seed, std::optional<double> deadline_ms, const gnep::Profile* warm,
                              std::int64_t work_budget) {
  gnep::SolveRequest req;
  req.seed = seed;
  if (deadline_ms) {
    if (!(*deadline_ms >= 0.0) || *deadline_ms > 1e7) raise_value_error("deadline_ms: expected 0..1e7 ms");
    req.deadline = gnep::Clock::now() + std::chrono::duration_cast<gnep::Clock::duration>(
                                            std::chrono::duration<double, std::milli>(*deadline_ms));
  }
  req.warm_start = warm;
  if (work_budget < 0) raise_value_error("work_budget: expected >= 0");
  req.work_budget = work_budget;
  return req;
}

template <class Model>
Result result_of(const gnep::BasicSolver<Model>& s, const gnep::SolveResult& r) {
  Result out;
  out.solver = gnep::to_string(s.options().kind);
  out.status = gnep::to_string(r.status);
  out.profile.assign(r.profile.begin(), r.profile.begin() + r.num_agents);
  out.j_hat = r.j_hat;
  out.j_exact = r.j_exact;
  out.cost.assign(r.cost.begin(), r.cost.begin() + r.num_agents);
  out.evaluations = r.evaluations;
  out.work = r.work;
  out.cut_short = r.cut_short;
  out.iterations = r.iterations;
  out.time_ms = r.time_ms;
  out.num_equilibria = r.num_equilibria;
  for (int e = 0; e < s.num_equilibria(); ++e) {
    const gnep::Profile& p = s.equilibrium(e);
    out.equilibria.emplace_back(p.begin(), p.begin() + r.num_agents);
  }
  return out;
}

// One solver for either model kind; it keeps its game alive (nb::keep_alive).
struct Solver {
  Game* game = nullptr;
  Table* table = nullptr;
  std::optional<gnep::BasicSolver<gnep::GameModel>> on_game;
  std::optional<gnep::BasicSolver<gnep::TableGame>> on_table;
  int num_agents() const { return game ? game->model.num_agents() : table->game.num_agents(); }

  Result solve(std::uint64_t seed, std::optional<double> deadline_ms, std::optional<std::vector<int>> warm,
               std::int64_t work_budget) {
    gnep::Profile w{};
    if (warm) w = profile_of(*warm, num_agents(), "warm_start");
    const gnep::SolveRequest req = request_of(seed, deadline_ms, warm ? &w : nullptr, work_budget);
    gnep::SolveResult r;
    {
      nb::gil_scoped_release unlocked;
      r = game ? on_game->solve(game->model, game->data, req) : on_table->solve(table->game, req);
    }
    return game ? result_of(*on_game, r) : result_of(*on_table, r);
  }
};

template <class Model>
gnep::BasicSolver<Model> make(const Model& m, const gnep::SolverOptions& o) {
  auto s = gnep::BasicSolver<Model>::create(m, o);
  if (!s) raise_value_error(s.error().message);
  return std::move(s.value());
}

}  // namespace

void bind_solver(nb::module_& m) {
  nb::class_<Result>(m, "SolveResult", "One solve's outcome (gnep/solver/solver.hpp, SolveResult)")
      .def_ro("solver", &Result::solver)
      .def_ro("status", &Result::status, "certified, approximate, deadline, infeasible or invalid-input")
      .def_ro("profile", &Result::profile, "the chosen strategy index per agent")
      .def_ro("j_hat", &Result::j_hat)
      .def_ro("j_exact", &Result::j_exact, "exact J of the profile (inf: not known)")
      .def_ro("cost", &Result::cost, "Q_i at the profile")
      .def_ro("evaluations", &Result::evaluations)
      .def_ro("work", &Result::work)
      .def_ro("cut_short", &Result::cut_short)
      .def_ro("iterations", &Result::iterations)
      .def_ro("time_ms", &Result::time_ms)
      .def_ro("num_equilibria", &Result::num_equilibria)
      .def_ro("equilibria", &Result::equilibria, "the distinct certified equilibria found (exhaustive: every pure GNE)")
      .def("__repr__", [](const Result& r) {
        std::string p;
        for (int k : r.profile) p += (p.empty() ? "" : ", ") + std::to_string(k);
        return "SolveResult(solver='" + r.solver + "', status='" + r.status + "', profile=[" + p +
               "], j_exact=" + std::to_string(r.j_exact) + ")";
      });

  nb::class_<Solver>(m, "Solver",
                     "A solver sized for a game: Solver(game, solver='pso', **options); options are the fields of "
                     "gnep::SolverOptions (threads, particles, max_iterations, ..., selection)")
      .def("__init__", [](Solver* self, Game& g, const std::string& name, nb::kwargs kw) {
            const gnep::SolverOptions o = options_from(name, kw);
            new (self) Solver{};
            self->game = &g;
            self->on_game.emplace(make(g.model, o));
          }, nb::arg("game"), nb::arg("solver") = "pso", nb::arg("options"), nb::keep_alive<1, 2>())
      .def("__init__", [](Solver* self, Table& t, const std::string& name, nb::kwargs kw) {
            const gnep::SolverOptions o = options_from(name, kw);
            new (self) Solver{};
            self->table = &t;
            self->on_table.emplace(make(t.game, o));
          }, nb::arg("game"), nb::arg("solver") = "pso", nb::arg("options"), nb::keep_alive<1, 2>())
      .def("solve", &Solver::solve, nb::arg("seed") = 1, nb::arg("deadline_ms") = nb::none(),
           nb::arg("warm_start") = nb::none(), nb::arg("work_budget") = 0,
           "Solves the game at its current states; the GIL is released meanwhile. deadline_ms: the budget "
           "from now [ms] (None: none).")
      .def_prop_ro("name", [](const Solver& s) {
        return std::string(gnep::to_string(s.game ? s.on_game->options().kind : s.on_table->options().kind));
      });
}

}  // namespace gnep_py
