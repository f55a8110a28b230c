// One closed-loop run of gnep-sim (apps/sim/gnep_sim): scenario, planner, seed -> the summary (the
// dict of gnep-sim --json) and the trace as arrays.
#include "convert.hpp"

#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/monte_carlo.hpp"
#include "gnep_sim/scenario_json.hpp"

#include <nanobind/stl/string.h>

#include <cmath>
#include <limits>
#include <string>
#include <stdexcept>

namespace gnep_py {

namespace {

gnep_sim::SimScenario sim_scenario(nb::handle scenario, const std::string& grid_name) {
  gnep_sim::GridSize grid;
  if (grid_name == "paper") grid = gnep_sim::GridSize::kPaper;
  else if (grid_name == "monte-carlo") grid = gnep_sim::GridSize::kMonteCarlo;
  else raise_value_error("grid: unknown preset '" + grid_name + "' (paper, monte-carlo)");
  try {
    if (nb::isinstance<nb::dict>(scenario)) return gnep_sim::scenario_from_json(to_json(scenario));
    const std::string name = nb::cast<std::string>(nb::str(scenario));
    return gnep_sim::resolve_scenario(name, grid);
  } catch (const std::runtime_error& e) {
    raise_value_error(e.what());
  }
}

gnep_sim::PlannerKind planner_of(const std::string& name) {
  gnep_sim::PlannerKind k;
  if (!gnep_sim::parse_planner(name, &k))
    raise_value_error("planner: unknown planner '" + name + "' (gnep, constant-speed, always-yield, gap-acceptance, right-before-left)");
  return k;
}

gnep_sim::GameSolverKind game_solver_of(const std::string& name) {
  if (name == "pso") return gnep_sim::GameSolverKind::kPso;
  if (name == "exhaustive") return gnep_sim::GameSolverKind::kExhaustive;
  raise_value_error("solver: gnep-sim's game solver is pso or exhaustive, got '" + name + "'");
}

nb::dict trace_of(const gnep_sim::RunRecord& rec) {
  const std::size_t n = rec.rows.size();
  const char* names[] = {"t",     "ego_x", "ego_y", "ego_yaw", "ego_v", "ego_a", "ego_s", "ego_d",  "opp_x",
                         "opp_y", "opp_yaw", "opp_v", "opp_a", "opp_s", "opp_d", "clearance", "j_exact", "solver_ms"};
  const std::size_t cars = n > 0 ? rec.rows.front().cars.size() : 2;
  const char* car_fields[] = {"x", "y", "yaw", "v", "a", "s", "d"};  // car<i>_* for agents 2..
  std::vector<std::vector<double>> cols(std::size(names), std::vector<double>(n));
  std::vector<std::vector<double>> extra((cars > 2 ? cars - 2 : 0) * std::size(car_fields), std::vector<double>(n));
  std::vector<int> ego_k(n), opp_k(n);
  std::vector<std::uint8_t> yielding(n);
  nb::list status;
  for (std::size_t q = 0; q < n; ++q) {
    const gnep_sim::TraceRow& r = rec.rows[q];
    const gnep_sim::CarState &e = r.cars[0], &o = r.cars[1];
    const gnep_sim::Frenet &ef = r.frenet[0], &of = r.frenet[1];
    const double v[] = {r.t, e.x, e.y, e.yaw, e.v, e.a, ef.s, ef.d, o.x, o.y, o.yaw, o.v, o.a, of.s, of.d,
                        r.clearance, r.result.j_exact, r.result.solver_ms};
    for (std::size_t c = 0; c < std::size(names); ++c) cols[c][q] = v[c];
    for (std::size_t i = 2; i < cars && i < r.cars.size(); ++i) {
      const gnep_sim::CarState& c = r.cars[i];
      const double w[] = {c.x, c.y, c.yaw, c.v, c.a, r.frenet[i].s, r.frenet[i].d};
      for (std::size_t f = 0; f < std::size(car_fields); ++f) extra[(i - 2) * std::size(car_fields) + f][q] = w[f];
    }
    ego_k[q] = r.result.ego_strategy;
    opp_k[q] = r.result.opp_strategy;
    yielding[q] = r.human_yielding[1] ? 1 : 0;
    status.append(r.result.status);
  }
  nb::dict out;
  for (std::size_t c = 0; c < std::size(names); ++c) out[names[c]] = to_numpy(std::move(cols[c]));
  for (std::size_t i = 2; i < cars; ++i)
    for (std::size_t f = 0; f < std::size(car_fields); ++f) {
      const std::string key = "car" + std::to_string(i) + "_" + car_fields[f];
      out[key.c_str()] = to_numpy(std::move(extra[(i - 2) * std::size(car_fields) + f]));
    }
  out["ego_strategy"] = to_numpy(std::move(ego_k));
  out["opp_strategy"] = to_numpy(std::move(opp_k));
  out["human_yielding"] = to_numpy(std::move(yielding)).attr("astype")("bool");
  out["status"] = status;
  return out;
}

// A run summary back from its JSON (gnep_sim::summary_from_json), for the Monte Carlo table of
// summaries that ran elsewhere (python -m gnep.montecarlo).
gnep_sim::RunSummary summary_from_json(const nlohmann::json& j, std::size_t q) {
  try {
    return gnep_sim::summary_from_json(j);
  } catch (const std::invalid_argument& e) {
    raise_value_error("summaries[" + std::to_string(q) + "]." + e.what());
  }
}

}  // namespace

void bind_sim(nb::module_& m) {
  m.def("sim_scenario", [](nb::handle scenario, const std::string& grid) {
        return from_json(gnep_sim::scenario_to_json(sim_scenario(scenario, grid)));
      }, nb::arg("scenario"), nb::arg("grid") = "paper",
      "The resolved closed-loop scenario (every key, a record: gnep-sim's reader takes a base and overrides) of a "
      "name (paper-case1, paper-case2, three-cars, four-cars, three-cars-case2, four-cars-case2), a file path or a dict (docs/sim.md).");
  m.def("sim_run", [](nb::handle scenario, const std::string& planner, std::uint64_t seed, const std::string& solver,
                      const std::string& grid, bool draw, bool trace) {
        gnep_sim::SimScenario sc = sim_scenario(scenario, grid);
        if (draw) sc = gnep_sim::perturbed(sc, seed);
        const gnep_sim::PlannerKind kind = planner_of(planner);
        gnep_sim::RunOptions ro;
        ro.solver = game_solver_of(solver);
        ro.keep_trace = trace;
        gnep_sim::RunRecord rec;
        {
          nb::gil_scoped_release unlocked;
          try {
            rec = gnep_sim::run_closed_loop(sc, kind, seed, ro);
          } catch (const std::runtime_error& e) {
            nb::gil_scoped_acquire locked;
            raise_value_error(e.what());
          }
        }
        nb::dict out;
        out["summary"] = from_json(gnep_sim::to_json(rec.summary));
        out["cycle_ms"] = to_numpy(rec.cycle_ms);
        if (trace) out["trace"] = trace_of(rec);
        return out;
      }, nb::arg("scenario") = "paper-case1", nb::arg("planner") = "gnep", nb::arg("seed") = 1, nb::arg("solver") = "pso",
      nb::arg("grid") = "paper", nb::arg("draw") = false, nb::arg("trace") = true,
      "One closed-loop run (gnep-sim --runs 1). draw=True runs the Monte Carlo draw of the seed instead (run i of "
      "gnep-sim --runs N --seed S is the draw of seed S + i, grid 'monte-carlo'). Returns {'summary': the dict of "
      "gnep-sim --json, 'cycle_ms': planning time per cycle, 'trace': arrays per cycle}.");
  m.def("sim_table", [](nb::list summaries, nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu> cycle_ms) {
        gnep_sim::McRuns runs;
        const nlohmann::json all = to_json(summaries);
        for (std::size_t q = 0; q < all.size(); ++q) runs.summaries.push_back(summary_from_json(all[q], q));
        runs.cycle_ms.assign(cycle_ms.data(), cycle_ms.data() + cycle_ms.shape(0));
        const gnep_sim::McTable t = gnep_sim::tabulate(runs);
        return nb::make_tuple(from_json(gnep_sim::to_json(t)), gnep_sim::markdown_table({t}));
      }, nb::arg("summaries"), nb::arg("cycle_ms"),
      "gnep-sim's Monte Carlo table of run summaries (dicts, in run order) and every cycle's planning time: "
      "(the row of mc_table.json, mc_table.md's text).");
}

}  // namespace gnep_py
