#include "gnep_sim/scenario_json.hpp"

#include "cli.hpp"
#include "json_reader.hpp"

#include <gnep/model/game.hpp>
#include <gnep/model/scenarios.hpp>

#include <cmath>
#include <filesystem>

#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

namespace gnep_sim {

namespace {

using nlohmann::json;

using gnep::io::JsonReader;  // apps/common/json_reader.hpp: the apps' one strict reader

// Each reads the object under `key` of `f` (when present) into its struct.
void read_state(JsonReader& f, const char* key, gnep::AgentState* st, gnep::Error* err) {
  const json* j = f.object(key);
  if (j == nullptr) return;
  JsonReader s(*j, f.at(key), err);
  s.number("s", &st->s);
  s.number("d", &st->d);
  s.number("v", &st->v);
  s.number("a", &st->a);
  s.finish();
}
void read_weights(JsonReader& f, const char* key, gnep::CostWeights* c, gnep::Error* err) {
  const json* j = f.object(key);
  if (j == nullptr) return;
  JsonReader w(*j, f.at(key), err);
  w.number("proximity", &c->proximity);
  w.number("overlap", &c->overlap);
  w.number("jerk_lon", &c->jerk_lon);
  w.number("jerk_lat", &c->jerk_lat);
  w.number("time", &c->time);
  w.number("jerk_limit", &c->jerk_limit);
  w.number("offset", &c->offset);
  w.finish();
}
void read_human(JsonReader& f, HumanParams* h, gnep::Error* err) {
  const json* j = f.object("human");
  if (j == nullptr) return;
  JsonReader r(*j, f.at("human"), err);
  for (const auto& [key, field] : {std::pair{"desired_speed", &h->desired_speed}, {"lat_accel_comfort", &h->lat_accel_comfort},
                                   {"accel", &h->accel}, {"decel", &h->decel}, {"max_decel", &h->max_decel},
                                   {"speed_gain", &h->speed_gain}, {"reaction_time", &h->reaction_time},
                                   {"accel_noise", &h->accel_noise}, {"lateral_sigma", &h->lateral_sigma},
                                   {"lateral_tau", &h->lateral_tau}, {"critical_gap", &h->critical_gap},
                                   {"assertiveness", &h->assertiveness}})
    r.number(key, field);
  r.boolean("attentive", &h->attentive);
  r.finish();
}
// "cars": agents 2.. (entry k: agent k + 2), each {"initial": {s, d, v, a}, "human": {...}}.
void read_cars(JsonReader& f, SimScenario* sc, gnep::Error* err) {
  const json* list = f.get("cars");
  if (list == nullptr) return;
  const int extra = sc->cars() - 2;
  if (!list->is_array()) return f.fail(f.at("cars"), std::string("expected an array, got ") + list->type_name());
  if (static_cast<int>(list->size()) > extra)
    return f.fail(f.at("cars"), "has " + std::to_string(list->size()) + " entries; base " + sc->base + " has " +
                              std::to_string(extra) + " cars besides Ego and Opp");
  for (std::size_t k = 0; k < list->size() && f.ok(); ++k) {
    const std::string where = f.at("cars") + "[" + std::to_string(k) + "]";
    if (!(*list)[k].is_object()) return f.fail(where, "expected an object");
    JsonReader c((*list)[k], where, err);
    read_state(c, "initial", &sc->game.agents[k + 2].initial, err);
    read_human(c, &sc->human(static_cast<int>(k) + 2), err);
    c.finish();
  }
}
void read_sim(JsonReader& f, SimSettings* s, gnep::Error* err) {
  const json* j = f.object("sim");
  if (j == nullptr) return;
  JsonReader r(*j, "sim", err);
  for (const auto& [key, field] : {std::pair{"plan_period", &s->plan_period}, {"sim_dt", &s->sim_dt},
                                   {"duration", &s->duration}, {"completion_margin", &s->completion_margin},
                                   {"stop_speed", &s->stop_speed}, {"deadline_ms", &s->deadline_ms}})
    r.number(key, field);
  r.finish();
}
void read_ranges(JsonReader& f, ScenarioRanges* q, gnep::Error* err) {
  const json* j = f.object("ranges");
  if (j == nullptr) return;
  JsonReader r(*j, "ranges", err);
  for (const auto& [key, field] : {std::pair{"ego_s", &q->ego_s}, {"ego_v", &q->ego_v}, {"opp_s", &q->opp_s},
                                   {"opp_v", &q->opp_v}, {"desired_speed", &q->desired_speed},
                                   {"lat_accel_comfort", &q->lat_accel_comfort}, {"accel", &q->accel},
                                   {"decel", &q->decel}, {"reaction_time", &q->reaction_time},
                                   {"lateral_sigma", &q->lateral_sigma}, {"critical_gap", &q->critical_gap},
                                   {"assertiveness", &q->assertiveness}})
    r.number(key, field);
  r.finish();
}
void read_horizon(JsonReader& f, gnep::HorizonSpec* h, gnep::Error* err) {
  const json* j = f.object("horizon");
  if (j == nullptr) return;
  JsonReader r(*j, "horizon", err);
  r.number("dt", &h->dt);
  r.number("duration", &h->duration);
  r.finish();
}

// Ranges of the simulation's own numbers (the game's are checked by GameModel::create).
void check_range(double x, double lo, double hi, const std::string& field) {
  if (!(x >= lo && x <= hi)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": must be in [%g, %g], got %g", lo, hi, x);
    throw std::runtime_error(field + buf);
  }
}

void validate_human(const HumanParams& h, const std::string& at) {
  check_range(h.desired_speed, 0.1, 30.0, at + ".desired_speed");
  check_range(h.lat_accel_comfort, 0.1, 10.0, at + ".lat_accel_comfort");
  check_range(h.accel, 0.01, 10.0, at + ".accel");
  check_range(h.decel, 0.01, 10.0, at + ".decel");
  check_range(h.max_decel, h.decel, 15.0, at + ".max_decel");
  check_range(h.speed_gain, 0.01, 100.0, at + ".speed_gain");
  check_range(h.reaction_time, 0.0, 5.0, at + ".reaction_time");
  check_range(h.accel_noise, 0.0, 5.0, at + ".accel_noise");
  check_range(h.lateral_sigma, 0.0, 2.0, at + ".lateral_sigma");
  check_range(h.lateral_tau, 0.01, 100.0, at + ".lateral_tau");
  check_range(h.critical_gap, 0.0, 20.0, at + ".critical_gap");
  check_range(h.assertiveness, 0.0, 1.0, at + ".assertiveness");
}

void validate(const SimScenario& sc) {
  validate_human(sc.human(1), "human");
  for (int i = 2; i < sc.cars(); ++i) validate_human(sc.human(i), "cars[" + std::to_string(i - 2) + "].human");
  const SimSettings& m = sc.sim;
  check_range(m.sim_dt, 0.001, 1.0, "sim.sim_dt");
  check_range(m.plan_period, m.sim_dt, 10.0, "sim.plan_period");
  check_range(m.duration, 0.1, 3600.0, "sim.duration");
  check_range(m.completion_margin, 0.0, 100.0, "sim.completion_margin");
  check_range(m.stop_speed, 0.0, 10.0, "sim.stop_speed");
  check_range(m.deadline_ms, 0.0, 1e6, "sim.deadline_ms");
  const ScenarioRanges& r = sc.ranges;
  for (const auto& [x, name] : {std::pair{r.ego_s, "ego_s"}, {r.ego_v, "ego_v"}, {r.opp_s, "opp_s"}, {r.opp_v, "opp_v"},
                                {r.desired_speed, "desired_speed"}, {r.lat_accel_comfort, "lat_accel_comfort"},
                                {r.accel, "accel"}, {r.decel, "decel"}, {r.reaction_time, "reaction_time"},
                                {r.lateral_sigma, "lateral_sigma"}, {r.critical_gap, "critical_gap"},
                                {r.assertiveness, "assertiveness"}})
    check_range(x, 0.0, 100.0, std::string("ranges.") + name);
  // Starts, horizon, vehicles and weights, as every planner (the baselines too) needs them: the
  // game built on a one-strategy grid (cheap), so that its messages name the field.
  gnep::ScenarioSpec game = sc.game;
  for (gnep::AgentSpec& a : game.agents) a.grid = gnep::paper_grid(1);
  auto g = gnep::GameModel::create(game);
  if (!g) {
    std::string msg = g.error().message;
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"agents[0].initial", "ego"}, {"agents[1].initial", "opp"},
                                   {"agents[0].weights", "ego_weights"}, {"agents[1].weights", "opp_weights"}})
      if (msg.rfind(from, 0) == 0) msg = to + msg.substr(from.size());
    for (int i = 2; i < sc.cars(); ++i) {  // agents 2..: the "cars" entries
      const std::string from = "agents[" + std::to_string(i) + "].initial";
      if (msg.rfind(from, 0) == 0) msg = "cars[" + std::to_string(i - 2) + "].initial" + msg.substr(from.size());
    }
    throw std::runtime_error(msg);
  }
}

json weights_json(const gnep::CostWeights& c) {
  return {{"proximity", c.proximity}, {"overlap", c.overlap}, {"jerk_lon", c.jerk_lon}, {"jerk_lat", c.jerk_lat},
          {"time", c.time}, {"jerk_limit", c.jerk_limit}, {"offset", c.offset}};
}
json state_json(const gnep::AgentState& s) { return {{"s", s.s}, {"d", s.d}, {"v", s.v}, {"a", s.a}}; }
json human_json(const HumanParams& h) {
  return {{"desired_speed", h.desired_speed}, {"lat_accel_comfort", h.lat_accel_comfort}, {"accel", h.accel},
          {"decel", h.decel}, {"max_decel", h.max_decel}, {"speed_gain", h.speed_gain},
          {"reaction_time", h.reaction_time}, {"accel_noise", h.accel_noise}, {"lateral_sigma", h.lateral_sigma},
          {"lateral_tau", h.lateral_tau}, {"critical_gap", h.critical_gap}, {"assertiveness", h.assertiveness},
          {"attentive", h.attentive}};
}

}  // namespace

SimScenario scenario_from_json(const json& j) {
  gnep::Error err;
  JsonReader f(j, "", &err);
  std::string base = "paper-case1", grid = "paper", name;
  f.text("base", &base);
  f.text("grid", &grid);
  f.text("name", &name);
  if (!f.ok()) throw std::runtime_error(err.message);
  if (grid != "paper" && grid != "monte-carlo") throw std::runtime_error("grid: 'paper' or 'monte-carlo', got '" + grid + "'");
  SimScenario sc;
  if (!builtin_scenario(base, grid == "paper" ? GridSize::kPaper : GridSize::kMonteCarlo, &sc))
    throw std::runtime_error("base: 'paper-case1', 'paper-case2', 'three-cars', 'four-cars', 'three-cars-case2' or "
                             "'four-cars-case2', got '" + base + "'");
  if (!name.empty()) sc.name = sc.game.name = name;
  read_state(f, "ego", &sc.game.agents[0].initial, &err);
  read_state(f, "opp", &sc.game.agents[1].initial, &err);
  read_weights(f, "ego_weights", &sc.game.agents[0].weights, &err);
  read_weights(f, "opp_weights", &sc.game.agents[1].weights, &err);
  read_human(f, &sc.human(1), &err);
  read_cars(f, &sc, &err);
  read_sim(f, &sc.sim, &err);
  read_ranges(f, &sc.ranges, &err);
  read_horizon(f, &sc.game.horizon, &err);
  f.finish();
  if (!f.ok()) throw std::runtime_error(err.message);
  validate(sc);
  return sc;
}

SimScenario load_scenario_file(const std::string& path) {
  json j;
  std::string error;
  if (!gnep::cli::read_json_file(path, &j, &error)) throw std::runtime_error(error);
  if (j.is_object() && j.contains("agents"))
    throw std::runtime_error(path + ": a gnep-solve scenario (\"agents\"); gnep-sim reads its own format "
                             "(docs/sim.md: base, ego, opp, human, sim, ...)");
  try {
    return scenario_from_json(j);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

json scenario_to_json(const SimScenario& sc) {
  const SimSettings& s = sc.sim;
  const ScenarioRanges& r = sc.ranges;
  json grids = json::array();
  for (const gnep::AgentSpec& a : sc.game.agents) grids.push_back(a.grid.size());
  json out = {{"name", sc.name},
          {"ego", state_json(sc.game.agents[0].initial)},
          {"opp", state_json(sc.game.agents[1].initial)},
          {"ego_weights", weights_json(sc.game.agents[0].weights)},
          {"opp_weights", weights_json(sc.game.agents[1].weights)},
          {"grid_sizes", grids},
          {"horizon", {{"dt", sc.game.horizon.dt}, {"duration", sc.game.horizon.duration}}},
          {"human", human_json(sc.human(1))},
          {"sim",
           {{"plan_period", s.plan_period}, {"sim_dt", s.sim_dt}, {"duration", s.duration},
            {"completion_margin", s.completion_margin}, {"stop_speed", s.stop_speed}, {"deadline_ms", s.deadline_ms}}},
          {"ranges",
           {{"ego_s", r.ego_s}, {"ego_v", r.ego_v}, {"opp_s", r.opp_s}, {"opp_v", r.opp_v},
            {"desired_speed", r.desired_speed}, {"lat_accel_comfort", r.lat_accel_comfort}, {"accel", r.accel},
            {"decel", r.decel}, {"reaction_time", r.reaction_time}, {"lateral_sigma", r.lateral_sigma},
            {"critical_gap", r.critical_gap}, {"assertiveness", r.assertiveness}}}};
  if (sc.cars() > 2) {  // agents 2..; two-car scenarios write what they wrote before N cars
    json cars = json::array();
    for (int i = 2; i < sc.cars(); ++i)
      cars.push_back({{"initial", state_json(sc.game.agents[static_cast<std::size_t>(i)].initial)},
                      {"human", human_json(sc.human(i))}});
    out["cars"] = cars;
  }
  return out;
}

SimScenario resolve_scenario(const std::string& name, GridSize grid) {
  SimScenario sc;
  if (builtin_scenario(name, grid, &sc)) return sc;
  std::error_code ec;
  if (!std::filesystem::exists(name, ec)) {
    std::string list;
    for (const char* b : kBuiltinSimScenarios) list += (list.empty() ? "" : ", ") + std::string(b);
    throw std::runtime_error("--scenario: '" + name + "' is neither a built-in scenario (" + list + ") nor a file");
  }
  return load_scenario_file(name);
}

}  // namespace gnep_sim
