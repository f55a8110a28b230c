#include "gnep_sim/scenario_json.hpp"

#include "cli.hpp"

#include <gnep/model/game.hpp>
#include <gnep/model/scenarios.hpp>

#include <cmath>

#include <cstdio>
#include <type_traits>
#include <initializer_list>
#include <stdexcept>
#include <utility>

namespace gnep_sim {

namespace {

using nlohmann::json;

template <class T>
const char* expected_kind() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_same_v<T, json>) return "an object";
  else return "a number";
}

// Binds JSON keys of one object to fields; refuses keys it does not know.
class Fields {
 public:
  Fields(const json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j_.is_object()) throw std::runtime_error(where_ + ": must be an object");
  }
  template <class T>
  Fields& bind(const char* key, T* field) {
    known_.push_back(key);
    if (j_.contains(key)) {
      const json& v = j_.at(key);
      const bool ok = std::is_same_v<T, bool>          ? v.is_boolean()
                      : std::is_same_v<T, std::string> ? v.is_string()
                      : std::is_same_v<T, json>        ? v.is_object()
                                                       : v.is_number();
      if (!ok) throw std::runtime_error(where_ + "." + key + ": expected " + expected_kind<T>() + ", got " + v.type_name());
      *field = v.get<T>();
    }
    return *this;
  }
  void done() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool ok = false;
      for (const std::string& k : known_) ok = ok || k == it.key();
      if (!ok) throw std::runtime_error(where_ + ": unknown key '" + it.key() + "'");
    }
  }

 private:
  const json& j_;
  std::string where_;
  std::vector<std::string> known_;
};

void read_state(const json& j, const std::string& w, gnep::AgentState* s) {
  Fields(j, w).bind("s", &s->s).bind("d", &s->d).bind("v", &s->v).bind("a", &s->a).done();
}
void read_weights(const json& j, const std::string& w, gnep::CostWeights* c) {
  Fields(j, w)
      .bind("proximity", &c->proximity).bind("overlap", &c->overlap).bind("jerk_lon", &c->jerk_lon)
      .bind("jerk_lat", &c->jerk_lat).bind("time", &c->time).bind("jerk_limit", &c->jerk_limit)
      .bind("offset", &c->offset).done();
}
void read_human(const json& j, HumanParams* h) {
  Fields(j, "human")
      .bind("desired_speed", &h->desired_speed).bind("lat_accel_comfort", &h->lat_accel_comfort)
      .bind("accel", &h->accel).bind("decel", &h->decel).bind("max_decel", &h->max_decel)
      .bind("speed_gain", &h->speed_gain).bind("reaction_time", &h->reaction_time)
      .bind("accel_noise", &h->accel_noise).bind("lateral_sigma", &h->lateral_sigma)
      .bind("lateral_tau", &h->lateral_tau).bind("critical_gap", &h->critical_gap)
      .bind("assertiveness", &h->assertiveness)
      .bind("attentive", &h->attentive).done();
}
void read_sim(const json& j, SimSettings* s) {
  Fields(j, "sim")
      .bind("plan_period", &s->plan_period).bind("sim_dt", &s->sim_dt).bind("duration", &s->duration)
      .bind("completion_margin", &s->completion_margin).bind("stop_speed", &s->stop_speed)
      .bind("deadline_ms", &s->deadline_ms).done();
}
void read_ranges(const json& j, ScenarioRanges* r) {
  Fields(j, "ranges")
      .bind("ego_s", &r->ego_s).bind("ego_v", &r->ego_v).bind("opp_s", &r->opp_s).bind("opp_v", &r->opp_v)
      .bind("desired_speed", &r->desired_speed).bind("lat_accel_comfort", &r->lat_accel_comfort)
      .bind("accel", &r->accel).bind("decel", &r->decel).bind("reaction_time", &r->reaction_time)
      .bind("lateral_sigma", &r->lateral_sigma).bind("critical_gap", &r->critical_gap)
      .bind("assertiveness", &r->assertiveness).done();
}

// Ranges of the simulation's own numbers (the game's are checked by GameModel::create).
void check_range(double x, double lo, double hi, const std::string& field) {
  if (!(x >= lo && x <= hi)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": must be in [%g, %g], got %g", lo, hi, x);
    throw std::runtime_error(field + buf);
  }
}

void validate(const SimScenario& sc) {
  const HumanParams& h = sc.human;
  check_range(h.desired_speed, 0.1, 30.0, "human.desired_speed");
  check_range(h.lat_accel_comfort, 0.1, 10.0, "human.lat_accel_comfort");
  check_range(h.accel, 0.01, 10.0, "human.accel");
  check_range(h.decel, 0.01, 10.0, "human.decel");
  check_range(h.max_decel, h.decel, 15.0, "human.max_decel");
  check_range(h.speed_gain, 0.01, 100.0, "human.speed_gain");
  check_range(h.reaction_time, 0.0, 5.0, "human.reaction_time");
  check_range(h.accel_noise, 0.0, 5.0, "human.accel_noise");
  check_range(h.lateral_sigma, 0.0, 2.0, "human.lateral_sigma");
  check_range(h.lateral_tau, 0.01, 100.0, "human.lateral_tau");
  check_range(h.critical_gap, 0.0, 20.0, "human.critical_gap");
  check_range(h.assertiveness, 0.0, 1.0, "human.assertiveness");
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
    throw std::runtime_error(msg);
  }
}

json weights_json(const gnep::CostWeights& c) {
  return {{"proximity", c.proximity}, {"overlap", c.overlap}, {"jerk_lon", c.jerk_lon}, {"jerk_lat", c.jerk_lat},
          {"time", c.time}, {"jerk_limit", c.jerk_limit}, {"offset", c.offset}};
}
json state_json(const gnep::AgentState& s) { return {{"s", s.s}, {"d", s.d}, {"v", s.v}, {"a", s.a}}; }

}  // namespace

SimScenario scenario_from_json(const json& j) {
  std::string base = "paper-case1", grid = "paper", name;
  json ego = json::object(), opp = json::object(), ew = json::object(), ow = json::object(), human = json::object(),
       sim = json::object(), ranges = json::object(), horizon = json::object();
  Fields(j, "scenario")
      .bind("base", &base).bind("grid", &grid).bind("name", &name).bind("ego", &ego).bind("opp", &opp)
      .bind("ego_weights", &ew).bind("opp_weights", &ow).bind("human", &human).bind("sim", &sim)
      .bind("ranges", &ranges).bind("horizon", &horizon).done();
  if (grid != "paper" && grid != "monte-carlo") throw std::runtime_error("scenario.grid: 'paper' or 'monte-carlo'");
  const GridSize gs = grid == "paper" ? GridSize::kPaper : GridSize::kMonteCarlo;
  SimScenario sc;
  if (base == "paper-case1") sc = paper_case(1, gs);
  else if (base == "paper-case2") sc = paper_case(2, gs);
  else throw std::runtime_error("scenario.base: 'paper-case1' or 'paper-case2'");
  if (!name.empty()) sc.name = sc.game.name = name;
  read_state(ego, "ego", &sc.game.agents[0].initial);
  read_state(opp, "opp", &sc.game.agents[1].initial);
  read_weights(ew, "ego_weights", &sc.game.agents[0].weights);
  read_weights(ow, "opp_weights", &sc.game.agents[1].weights);
  read_human(human, &sc.human);
  read_sim(sim, &sc.sim);
  read_ranges(ranges, &sc.ranges);
  Fields(horizon, "horizon").bind("dt", &sc.game.horizon.dt).bind("duration", &sc.game.horizon.duration).done();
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
  const HumanParams& h = sc.human;
  const SimSettings& s = sc.sim;
  const ScenarioRanges& r = sc.ranges;
  return {{"name", sc.name},
          {"ego", state_json(sc.game.agents[0].initial)},
          {"opp", state_json(sc.game.agents[1].initial)},
          {"ego_weights", weights_json(sc.game.agents[0].weights)},
          {"opp_weights", weights_json(sc.game.agents[1].weights)},
          {"grid_sizes", {sc.game.agents[0].grid.size(), sc.game.agents[1].grid.size()}},
          {"horizon", {{"dt", sc.game.horizon.dt}, {"duration", sc.game.horizon.duration}}},
          {"human",
           {{"desired_speed", h.desired_speed}, {"lat_accel_comfort", h.lat_accel_comfort}, {"accel", h.accel},
            {"decel", h.decel}, {"max_decel", h.max_decel}, {"speed_gain", h.speed_gain},
            {"reaction_time", h.reaction_time}, {"accel_noise", h.accel_noise}, {"lateral_sigma", h.lateral_sigma},
            {"lateral_tau", h.lateral_tau}, {"critical_gap", h.critical_gap}, {"assertiveness", h.assertiveness},
            {"attentive", h.attentive}}},
          {"sim",
           {{"plan_period", s.plan_period}, {"sim_dt", s.sim_dt}, {"duration", s.duration},
            {"completion_margin", s.completion_margin}, {"stop_speed", s.stop_speed}, {"deadline_ms", s.deadline_ms}}},
          {"ranges",
           {{"ego_s", r.ego_s}, {"ego_v", r.ego_v}, {"opp_s", r.opp_s}, {"opp_v", r.opp_v},
            {"desired_speed", r.desired_speed}, {"lat_accel_comfort", r.lat_accel_comfort}, {"accel", r.accel},
            {"decel", r.decel}, {"reaction_time", r.reaction_time}, {"lateral_sigma", r.lateral_sigma},
            {"critical_gap", r.critical_gap}, {"assertiveness", r.assertiveness}}}};
}

SimScenario resolve_scenario(const std::string& name, GridSize grid) {
  if (name == "paper-case1") return paper_case(1, grid);
  if (name == "paper-case2") return paper_case(2, grid);
  return load_scenario_file(name);
}

}  // namespace gnep_sim
