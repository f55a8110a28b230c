#include "gnep_sim/scenario_json.hpp"

#include <fstream>
#include <initializer_list>
#include <stdexcept>
#include <utility>

namespace gnep_sim {

namespace {

using nlohmann::json;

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
      try {
        *field = j_.at(key).get<T>();
      } catch (const json::exception& e) {
        throw std::runtime_error(where_ + "." + key + ": " + e.what());
      }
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
  return sc;
}

SimScenario load_scenario_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open scenario file " + path);
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return scenario_from_json(j);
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
