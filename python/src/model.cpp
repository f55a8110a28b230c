// Scenario, Game and TableGame. Scenarios are read by the apps' strict JSON reader
// (apps/common/scenario_json.hpp): one parser, its messages name the field.
#include "model.hpp"

#include "convert.hpp"
#include "scenario_json.hpp"

#include <gnep/solver/solver.hpp>

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

namespace gnep_py {

namespace {

constexpr int kMaxGrid = 1024;  // strategies per agent (gnep-solve's --grid limit)

Scenario scenario_from_doc(const nlohmann::json& doc) {
  auto spec = gnep::io::scenario_from_json(doc);
  if (!spec) raise_value_error(spec.error().message);
  return Scenario{std::move(spec.value())};
}

void check_agent(const gnep::GameModel& m, int i) {
  if (i < 0 || i >= m.num_agents())
    raise_value_error("agent: " + std::to_string(i) + " is not in 0.." + std::to_string(m.num_agents() - 1));
}
void check_strategy(const gnep::GameModel& m, int i, int k) {
  check_agent(m, i);
  if (k < 0 || k >= m.num_strategies(i))
    raise_value_error("strategy: " + std::to_string(k) + " is not in 0.." + std::to_string(m.num_strategies(i) - 1) +
                      " (agent " + std::to_string(i) + ")");
}

// Every strategy of agent i: one 2-D array (strategies x steps) per sampled quantity.
nb::dict trajectories(const Game& g, int i) {
  check_agent(g.model, i);
  const std::size_t K = static_cast<std::size_t>(g.model.num_strategies(i)), T = static_cast<std::size_t>(g.model.num_steps());
  const char* names[] = {"x", "y", "yaw", "v", "a", "j_lon", "kappa", "a_lat", "j_lat", "progress", "offset"};
  std::vector<std::vector<double>> cols(std::size(names), std::vector<double>(K * T));
  for (std::size_t k = 0; k < K; ++k) {
    const gnep::TrajectoryView v = g.data.trajectory(i, static_cast<int>(k));
    const double* src[] = {v.x, v.y, v.yaw, v.v, v.a, v.j_lon, v.kappa, v.a_lat, v.j_lat, v.progress, v.offset};
    for (std::size_t c = 0; c < std::size(names); ++c) std::copy(src[c], src[c] + T, cols[c].begin() + static_cast<std::ptrdiff_t>(k * T));
  }
  nb::dict out;
  out["t"] = to_numpy(std::vector<double>(g.model.times(), g.model.times() + T));
  for (std::size_t c = 0; c < std::size(names); ++c) out[names[c]] = to_numpy(std::move(cols[c]), K, T);
  return out;
}

nb::dict unary(const Game& g, int i) {
  check_agent(g.model, i);
  const int K = g.model.num_strategies(i);
  std::vector<double> cost(K), jl(K), jt(K), time(K), lim(K), off(K);
  std::vector<double> c_speed(K), c_accel(K), c_decel(K), c_lat(K), c_road(K);
  std::vector<bool> feas(K);
  for (int k = 0; k < K; ++k) {
    cost[k] = g.data.unary_cost(i, k);
    feas[k] = g.data.unary_feasible(i, k);
    const gnep::UnaryTerms& u = g.data.unary_terms(i, k);
    jl[k] = u.jerk_lon, jt[k] = u.jerk_lat, time[k] = u.time, lim[k] = u.jerk_limit, off[k] = u.offset;
    const gnep::UnaryConstraints& c = g.data.unary_constraints(i, k);
    c_speed[k] = c.speed, c_accel[k] = c.accel, c_decel[k] = c.decel, c_lat[k] = c.lat_accel, c_road[k] = c.road;
  }
  std::vector<std::uint8_t> f(feas.begin(), feas.end());
  nb::dict out;
  out["cost"] = to_numpy(std::move(cost));
  out["feasible"] = to_numpy(std::move(f)).attr("astype")("bool");
  out["jerk_lon"] = to_numpy(std::move(jl));
  out["jerk_lat"] = to_numpy(std::move(jt));
  out["time"] = to_numpy(std::move(time));
  out["jerk_limit"] = to_numpy(std::move(lim));
  out["offset"] = to_numpy(std::move(off));
  out["excess_speed"] = to_numpy(std::move(c_speed));
  out["excess_accel"] = to_numpy(std::move(c_accel));
  out["excess_decel"] = to_numpy(std::move(c_decel));
  out["excess_lat_accel"] = to_numpy(std::move(c_lat));
  out["excess_road"] = to_numpy(std::move(c_road));
  return out;
}

gnep::Profile to_profile(const std::vector<int>& p, int n, const char* what) {
  if (static_cast<int>(p.size()) != n)
    raise_value_error(std::string(what) + ": expected " + std::to_string(n) + " strategy indices, got " + std::to_string(p.size()));
  gnep::Profile out{};
  for (int i = 0; i < n; ++i) out[i] = p[i];
  return out;
}

}  // namespace

gnep::Profile profile_of(const std::vector<int>& p, int n, const char* what) { return to_profile(p, n, what); }

void bind_model(nb::module_& m) {
  nb::class_<Scenario>(m, "Scenario", "An intersection game's scenario (docs/scenario-schema.md)")
      .def_static("from_dict", [](nb::dict d) { return scenario_from_doc(to_json(d)); }, nb::arg("doc"),
                  "A scenario from a dict of the scenario JSON schema (strict: unknown keys are errors).")
      .def_static("from_json", [](const std::string& text) {
            nlohmann::json doc;
            try { doc = nlohmann::json::parse(text); } catch (const nlohmann::json::exception& e) { raise_value_error(std::string("scenario JSON: ") + e.what()); }
            return scenario_from_doc(doc);
          }, nb::arg("text"), "A scenario from JSON text.")
      .def_static("from_file", [](const std::string& path) {
            auto spec = gnep::io::load_scenario_file(path);
            if (!spec) raise_value_error(spec.error().message);
            return Scenario{std::move(spec.value())};
          }, nb::arg("path"), "A scenario JSON file (the format of gnep-solve --scenario FILE).")
      .def_static("paper_case", [](int which, int n_ego, int n_opp) {
            if (which != 1 && which != 2) raise_value_error("paper case: " + std::to_string(which) + " is not 1 or 2");
            auto spec = gnep::io::builtin_scenario("paper-case" + std::to_string(which), n_ego, n_opp);
            if (!spec) raise_value_error(spec.error().message);
            return Scenario{std::move(spec.value())};
          }, nb::arg("which"), nb::arg("n_ego") = 50, nb::arg("n_opp") = 50,
          "The paper's case 1 or 2 with n_ego x n_opp strategies (gnep-solve --scenario paper-caseN --grid n_egoxn_opp).")
      .def("to_dict", [](const Scenario& s) { return from_json(gnep::io::scenario_to_json(s.spec)); },
           "Every key of the scenario (the format from_dict reads).")
      .def_prop_ro("name", [](const Scenario& s) { return s.spec.name; })
      .def_prop_ro("num_agents", [](const Scenario& s) { return static_cast<int>(s.spec.agents.size()); })
      .def("__repr__", [](const Scenario& s) {
        return "Scenario(name='" + s.spec.name + "', agents=" + std::to_string(s.spec.agents.size()) + ")";
      });

  nb::class_<Game>(m, "Game", "The game of a scenario: its model (built once) and data sampled at the agents' states")
      .def("__init__", [](Game* self, const Scenario& sc, int max_strategies) {
            gnep::GameCapacity cap;
            cap.max_strategies = max_strategies;
            auto model = gnep::GameModel::create(sc.spec, cap);
            if (!model) raise_value_error(model.error().message);
            gnep::GameData data = model->create_data();
            new (self) Game{std::move(model.value()), std::move(data)};
          }, nb::arg("scenario"), nb::arg("max_strategies") = kMaxGrid)
      .def_prop_ro("num_agents", [](const Game& g) { return g.model.num_agents(); })
      .def_prop_ro("num_steps", [](const Game& g) { return g.model.num_steps(); })
      .def_prop_ro("dt", [](const Game& g) { return g.model.dt(); })
      .def_prop_ro("times", [](const Game& g) {
        return to_numpy(std::vector<double>(g.model.times(), g.model.times() + g.model.num_steps()));
      }, "Sample times [s].")
      .def("num_strategies", [](const Game& g, int i) { check_agent(g.model, i); return g.model.num_strategies(i); }, nb::arg("agent"))
      .def_prop_ro("strategy_counts", [](const Game& g) {
        std::vector<int> n;
        for (int i = 0; i < g.model.num_agents(); ++i) n.push_back(g.model.num_strategies(i));
        return n;
      })
      .def("agent_name", [](const Game& g, int i) { check_agent(g.model, i); return g.model.agent(i).name; }, nb::arg("agent"))
      .def("strategy_label", [](const Game& g, int i, int k) { check_strategy(g.model, i, k); return g.model.grid(i).label(k); },
           nb::arg("agent"), nb::arg("strategy"))
      .def("states", [](const Game& g) {
        std::vector<double> s;
        for (int i = 0; i < g.data.num_agents(); ++i) {
          const gnep::AgentState& st = g.data.state(i);
          s.insert(s.end(), {st.s, st.d, st.v, st.a});
        }
        return to_numpy(std::move(s), static_cast<std::size_t>(g.data.num_agents()), 4);
      }, "The agents' states (one row per agent: s [m], d [m], v [m/s], a [m/s^2]).")
      .def("set_states", [](Game& g, nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu> states) {
            const int n = g.model.num_agents();
            if (states.shape(0) != static_cast<std::size_t>(n) || states.shape(1) != 4)
              raise_value_error("states: expected " + std::to_string(n) + " rows of (s, d, v, a)");
            std::vector<gnep::AgentState> st(n);
            for (int i = 0; i < n; ++i) st[i] = {states(i, 0), states(i, 1), states(i, 2), states(i, 3)};
            const gnep::Errc e = gnep::set_states(g.model, g.data, st.data(), n);
            if (e != gnep::Errc::kOk) {
              std::string which;
              for (int i = 0; i < n; ++i)
                if (g.model.check_state(i, st[i]) != gnep::Errc::kOk) { which = "states[" + std::to_string(i) + "]: "; break; }
              raise_value_error(which + "refused (" + gnep::to_string(e) + ")");
            }
          }, nb::arg("states"), "Re-samples every strategy from new states (rows of s, d, v, a).")
      .def("trajectories", &trajectories, nb::arg("agent"),
           "Every strategy of the agent sampled: t (steps) and x, y, yaw, v, a, j_lon, kappa, a_lat, j_lat, progress, "
           "offset (strategies x steps).")
      .def("unary_terms", &unary, nb::arg("agent"),
           "Per strategy: the unary cost, feasibility, its terms and the constraint excesses (> 0: violated).")
      .def("pair_costs", [](const Game& g, int i, int j, int ki, int kj) {
            check_strategy(g.model, i, ki);
            check_strategy(g.model, j, kj);
            if (i >= j) raise_value_error("pair_costs: needs agent i < agent j");
            double ci = 0.0, cj = 0.0;
            const bool ok = gnep::pair_costs(g.model, g.data, i, j, ki, kj, &ci, &cj);
            return nb::make_tuple(ok, ci, cj);
          }, nb::arg("i"), nb::arg("j"), nb::arg("ki"), nb::arg("kj"),
          "(feasible, P_i, P_j): the weighted interaction costs of a strategy pair.")
      .def("evaluate", [](const Game& g, const std::vector<int>& profile) {
            const int n = g.model.num_agents();
            const gnep::ProfileReport r = gnep::evaluate(g.model, g.data, to_profile(profile, n, "profile"));
            nb::dict out;
            out["feasible"] = r.feasible;
            out["cost"] = to_numpy(std::vector<double>(r.cost.begin(), r.cost.begin() + n));
            out["unary_cost"] = to_numpy(std::vector<double>(r.unary_cost.begin(), r.unary_cost.begin() + n));
            out["interaction_cost"] = to_numpy(std::vector<double>(r.interaction_cost.begin(), r.interaction_cost.begin() + n));
            out["worst_collision"] = r.worst_collision;
            out["exact_j"] = gnep::exact_criterion(g.model, g.data, to_profile(profile, n, "profile"));
            return out;
          }, nb::arg("profile"), "Q_i of a profile and its exact criterion J (0: a pure GNE of the grids).");

  nb::class_<Table>(m, "TableGame", "A game given by explicit cost tables (costs >= 0 for interactions)")
      .def("__init__", [](Table* self, const std::vector<int>& sizes) {
            if (sizes.size() < 2 || sizes.size() > static_cast<std::size_t>(gnep::kMaxAgents))
              raise_value_error("sizes: 2.." + std::to_string(gnep::kMaxAgents) + " agents");
            auto t = gnep::TableGame::create(static_cast<int>(sizes.size()), sizes.data());
            if (!t) raise_value_error(t.error().message);
            new (self) Table{std::move(t.value())};
          }, nb::arg("sizes"), "A table game with sizes[i] strategies per agent, every cost 0 and feasible.")
      .def_static("random", [](int agents, const std::vector<int>& sizes, std::uint64_t seed, bool potential) {
            gnep::RandomGameSpec spec;
            if (agents < 2 || agents > gnep::kMaxAgents || static_cast<int>(sizes.size()) != agents)
              raise_value_error("random: agents in 2..8 and one size per agent");
            spec.agents = agents;
            for (int i = 0; i < agents; ++i) spec.sizes[i] = sizes[i];
            spec.potential = potential;
            return Table{gnep::TableGame::random(spec, seed)};
          }, nb::arg("agents"), nb::arg("sizes"), nb::arg("seed"), nb::arg("potential") = true)
      .def_static("from_game", [](const Game& g) {
            auto t = gnep::TableGame::from_game(g.model, g.data);
            if (!t) raise_value_error(t.error().message);
            return Table{std::move(t.value())};
          }, nb::arg("game"), "Every term of an intersection game at its current states, tabulated.")
      .def("set_unary", [](Table& t, int i, int k, double cost, bool feasible) { check(t.game.set_unary(i, k, cost, feasible)); },
           nb::arg("i"), nb::arg("k"), nb::arg("cost"), nb::arg("feasible") = true)
      .def("set_pair", [](Table& t, int i, int j, int ki, int kj, double ci, double cj, bool feasible) {
            check(t.game.set_pair(i, j, ki, kj, ci, cj, feasible));
          }, nb::arg("i"), nb::arg("j"), nb::arg("ki"), nb::arg("kj"), nb::arg("cost_i"), nb::arg("cost_j"), nb::arg("feasible") = true)
      .def_prop_ro("num_agents", [](const Table& t) { return t.game.num_agents(); })
      .def_prop_ro("strategy_counts", [](const Table& t) {
        std::vector<int> n;
        for (int i = 0; i < t.game.num_agents(); ++i) n.push_back(t.game.num_strategies(i));
        return n;
      })
      .def("unary", [](const Table& t, int i, int k) {
        if (i < 0 || i >= t.game.num_agents() || k < 0 || k >= t.game.num_strategies(i)) raise_value_error("unary: index out of range");
        return nb::make_tuple(t.game.unary_feasible(i, k), t.game.unary_cost(i, k));
      }, nb::arg("i"), nb::arg("k"), "(feasible, U_i(k))")
      .def("pair", [](const Table& t, int i, int j, int ki, int kj) {
        const int n = t.game.num_agents();
        if (i < 0 || j <= i || j >= n || ki < 0 || ki >= t.game.num_strategies(i) || kj < 0 || kj >= t.game.num_strategies(j))
          raise_value_error("pair: index out of range (needs i < j)");
        double ci = 0, cj = 0;
        const bool ok = t.game.pair_costs(i, j, ki, kj, &ci, &cj);
        return nb::make_tuple(ok, ci, cj);
      }, nb::arg("i"), nb::arg("j"), nb::arg("ki"), nb::arg("kj"), "(feasible, P_i, P_j)")
      .def("exact_j", [](const Table& t, const std::vector<int>& profile) {
        return gnep::exact_criterion(t.game, to_profile(profile, t.game.num_agents(), "profile"));
      }, nb::arg("profile"));
}

}  // namespace gnep_py
