#include "scenario_json.hpp"

#include "cli.hpp"
#include "json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace gnep::io {

namespace {

using nlohmann::json;
constexpr double kDeg = 3.141592653589793 / 180.0;
constexpr int kMaxGridSize = 1024;  // strategies per agent, as gnep-solve's --grid

using Fields = JsonReader;  // json_reader.hpp: the apps' one strict reader

void parse_limits(const json& j, const std::string& path, VehicleLimits* l, Error* err) {
  Fields f(j, path, err);
  f.number("v_max", &l->v_max);
  f.number("a_max", &l->a_max);
  f.number("d_max", &l->d_max);
  f.number("a_lat_max", &l->a_lat_max);
  f.number("j_lon_max", &l->j_lon_max);
  f.number("j_lat_max", &l->j_lat_max);
  f.number("steer_max", &l->steer_max);
  f.number("steer_rate_max", &l->steer_rate_max);
  f.finish();
}

void parse_vehicle(const json& j, const std::string& path, Vehicle* v, Error* err) {
  Fields f(j, path, err);
  f.number("length", &v->length);
  f.number("width", &v->width);
  f.number("wheelbase", &v->wheelbase);
  if (const json* l = f.get("limits"); l != nullptr && f.ok()) parse_limits(*l, f.at("limits"), &v->limits, err);
  f.finish();
}

void parse_zone(const json& j, const std::string& path, SafetyZone* z, Error* err) {
  Fields f(j, path, err);
  f.number("long_margin", &z->long_margin);
  f.number("lat_margin", &z->lat_margin);
  f.number("long_headway", &z->long_headway);
  f.number("lat_headway", &z->lat_headway);
  f.number("mu_cut", &z->mu_cut);
  f.finish();
}

void parse_weights(const json& j, const std::string& path, CostWeights* w, Error* err) {
  Fields f(j, path, err);
  f.number("proximity", &w->proximity);
  f.number("overlap", &w->overlap);
  f.number("jerk_lon", &w->jerk_lon);
  f.number("jerk_lat", &w->jerk_lat);
  f.number("time", &w->time);
  f.number("jerk_limit", &w->jerk_limit);
  f.number("offset", &w->offset);
  f.finish();
}

// "speed_shape": "quartic" | "quintic" (SpeedShape).
void parse_shape(Fields& f, SpeedShape* shape) {
  std::string name;
  f.text("speed_shape", &name);
  if (!f.ok() || f.get("speed_shape") == nullptr) return;
  if (name == "quartic") *shape = SpeedShape::kQuartic;
  else if (name == "quintic") *shape = SpeedShape::kQuintic;
  else f.fail(f.at("speed_shape"), "expected \"quartic\" or \"quintic\"");
}

void parse_grid(const json& j, const std::string& path, GridSpec* g, Error* err) {
  Fields f(j, path, err);
  int size = 0;
  f.integer("size", &size);
  if (f.ok() && f.get("size") != nullptr) {
    if (size < 1 || size > kMaxGridSize) return f.fail(f.at("size"), "must be 1..1024");
    // "size" builds the whole paper grid: axes or a list next to it would silently change its size.
    for (const char* other : {"path_amplitudes", "path_shape", "target_speeds", "reach_times", "strategies"})
      if (j.contains(other)) return f.fail(f.at("size"), std::string("cannot be combined with \"") + other + "\"");
    *g = paper_grid(size);
  }
  f.numbers("path_amplitudes", &g->path_amplitudes);
  std::vector<double> shape;
  f.numbers("path_shape", &shape);
  if (f.ok() && f.get("path_shape") != nullptr) {
    if (shape.size() != kPathKnots) return f.fail(f.at("path_shape"), "expected " + std::to_string(kPathKnots) + " numbers");
    for (int q = 0; q < kPathKnots; ++q) g->path_shape[q] = shape[q];
  }
  f.numbers("target_speeds", &g->target_speeds);
  f.numbers("reach_times", &g->reach_times);
  parse_shape(f, &g->speed_shape);
  if (const json* list = f.get("strategies"); list != nullptr && f.ok()) {
    if (!list->is_array()) return f.fail(f.at("strategies"), "expected an array");
    if (list->size() > static_cast<std::size_t>(kMaxGridSize)) return f.fail(f.at("strategies"), "at most 1024");
    g->explicit_strategies.clear();
    for (std::size_t i = 0; i < list->size() && f.ok(); ++i) {
      Fields s((*list)[i], f.at("strategies") + "[" + std::to_string(i) + "]", err);
      Strategy st;
      std::vector<double> off;
      s.numbers("offsets", &off);
      if (s.ok() && off.size() != kPathKnots) return s.fail(s.at("offsets"), "expected 3 numbers");
      for (int q = 0; q < kPathKnots && s.ok(); ++q) st.path.offsets[q] = off[q];
      s.number("v_target", &st.speed.v_target);
      s.number("t_reach", &st.speed.t_reach);
      st.speed.shape = g->speed_shape;
      parse_shape(s, &st.speed.shape);
      s.finish();
      g->explicit_strategies.push_back(st);
    }
  }
  f.finish();
}

void parse_agent(const json& j, const std::string& path, AgentSpec* a, Error* err) {
  Fields f(j, path, err);
  f.text("name", &a->name);
  if (const json* r = f.get("route"); r != nullptr && f.ok()) {
    Fields rf(*r, f.at("route"), err);
    rf.integer("from_arm", &a->route.from_arm);
    std::string m;
    rf.text("manoeuvre", &m);
    if (rf.ok() && !m.empty()) {
      if (m == "left") a->route.manoeuvre = Manoeuvre::kLeft;
      else if (m == "straight") a->route.manoeuvre = Manoeuvre::kStraight;
      else if (m == "right") a->route.manoeuvre = Manoeuvre::kRight;
      else rf.fail(rf.at("manoeuvre"), "expected left, straight or right");
    }
    rf.finish();
  }
  if (const json* v = f.get("vehicle"); v != nullptr && f.ok()) parse_vehicle(*v, f.at("vehicle"), &a->vehicle, err);
  if (const json* z = f.get("zone"); z != nullptr && f.ok()) parse_zone(*z, f.at("zone"), &a->zone, err);
  if (const json* w = f.get("weights"); w != nullptr && f.ok()) parse_weights(*w, f.at("weights"), &a->weights, err);
  if (const json* g = f.get("grid"); g != nullptr && f.ok()) parse_grid(*g, f.at("grid"), &a->grid, err);
  if (const json* s = f.get("initial"); s != nullptr && f.ok()) {
    Fields sf(*s, f.at("initial"), err);
    sf.number("s", &a->initial.s);
    sf.number("d", &a->initial.d);
    sf.number("v", &a->initial.v);
    sf.number("a", &a->initial.a);
    sf.finish();
  }
  f.number("completion_margin", &a->completion_margin);
  std::vector<double> knots;
  f.numbers("knot_s", &knots);
  if (f.ok() && f.get("knot_s") != nullptr) {
    if (knots.size() != kPathKnots) return f.fail(f.at("knot_s"), "expected 3 numbers");
    for (int q = 0; q < kPathKnots; ++q) a->knot_s[q] = knots[q];
  }
  f.number("knot_relax", &a->knot_relax);
  f.boolean("drivable_only", &a->drivable_only);
  f.finish();
}

}  // namespace

void parse_intersection(const json& j, const std::string& path, IntersectionSpec* spec, Error* err) {
  Fields fi(j, path, err);
  fi.number("lane_width", &spec->lane_width);
  fi.number("path_ds", &spec->path_ds);
  fi.number("turn_curvature_rate", &spec->turn_curvature_rate);
  fi.number("left_turn_past_centre", &spec->left_turn_past_centre);
  fi.boolean("right_before_left", &spec->right_before_left);
  if (const json* arms = fi.get("arms"); arms != nullptr && fi.ok()) {
    if (!arms->is_array() || arms->size() != 4) {
      fi.fail(fi.at("arms"), "expected an array of 4 arms");
    } else {
      for (int k = 0; k < 4 && fi.ok(); ++k) {
        Fields fa((*arms)[k], fi.at("arms") + "[" + std::to_string(k) + "]", err);
        double deg = spec->arms[k].heading / kDeg;
        fa.number("heading_deg", &deg);
        spec->arms[k].heading = deg * kDeg;
        fa.number("length", &spec->arms[k].length);
        fa.number("turn_start", &spec->arms[k].turn_start);
        fa.boolean("stop", &spec->arms[k].stop);
        fa.boolean("give_way", &spec->arms[k].give_way);
        fa.number("stop_line", &spec->arms[k].stop_line);
        fa.finish();
      }
    }
  }
  fi.finish();
}

json intersection_to_json(const IntersectionSpec& spec) {
  json j;
  j["lane_width"] = spec.lane_width;
  j["path_ds"] = spec.path_ds;
  j["turn_curvature_rate"] = spec.turn_curvature_rate;
  j["left_turn_past_centre"] = spec.left_turn_past_centre;
  j["right_before_left"] = spec.right_before_left;
  for (const ArmSpec& a : spec.arms)
    j["arms"].push_back({{"heading_deg", a.heading / kDeg}, {"length", a.length}, {"turn_start", a.turn_start},
                         {"stop", a.stop}, {"give_way", a.give_way}, {"stop_line", a.stop_line}});
  return j;
}

Expected<ScenarioSpec> builtin_scenario(const std::string& name, int n_ego, int n_opp) {
  if (n_ego < 1 || n_opp < 1) return make_error(Errc::kOutOfRange, "grid: strategies per agent must be >= 1");
  if (name == "paper-case1") return paper_scenario(PaperCase::kSimultaneousCrossing, n_ego, n_opp);
  if (name == "paper-case2") return paper_scenario(PaperCase::kEarlyCrossing, n_ego, n_opp);
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing})
    for (int agents : {3, 4}) {
      ScenarioSpec sc = crowded_scenario(c, agents, n_ego, n_opp);
      if (sc.name == name) return sc;
    }
  return make_error(Errc::kInvalidArgument, "scenario: unknown built-in '" + name + "' (" + builtin_scenario_list() + ")");
}

bool is_builtin_scenario(const std::string& name) {
  for (const char* b : kBuiltinScenarios)
    if (name == b) return true;
  return false;
}

std::string builtin_scenario_list() {
  std::string list;
  for (const char* b : kBuiltinScenarios) list += (list.empty() ? "" : ", ") + std::string(b);
  return list;
}

Expected<ScenarioSpec> scenario_from_json(const json& doc) {
  Error err;
  ScenarioSpec sc;
  {
    Fields f(doc, "", &err);
    std::string base;
    f.text("base", &base);
    if (f.ok() && !base.empty()) {
      auto b = builtin_scenario(base, 50, 50);
      if (!b) return make_error(Errc::kInvalidArgument, "base: " + b.error().message);
      sc = b.value();
    }
    f.text("name", &sc.name);
    if (const json* in = f.get("intersection"); in != nullptr && f.ok())
      parse_intersection(*in, "intersection", &sc.intersection, &err);
    if (const json* h = f.get("horizon"); h != nullptr && f.ok()) {
      Fields fh(*h, "horizon", &err);
      fh.number("dt", &sc.horizon.dt);
      fh.number("duration", &sc.horizon.duration);
      fh.finish();
    }
    if (const json* agents = f.get("agents"); agents != nullptr && f.ok()) {
      if (!agents->is_array() || agents->empty()) {
        f.fail("agents", "expected a non-empty array");
      } else if (agents->size() > static_cast<std::size_t>(kMaxAgents)) {
        f.fail("agents", "at most " + std::to_string(kMaxAgents) + " agents");
      } else {
        // With a base, agents[i] overrides the base's agent i (the others stay); extra agents start
        // from defaults.
        sc.agents.resize(std::max(sc.agents.size(), agents->size()));
        for (std::size_t i = 0; i < agents->size() && f.ok(); ++i)
          parse_agent((*agents)[i], "agents[" + std::to_string(i) + "]", &sc.agents[i], &err);
      }
    }
    f.finish();
  }
  if (err.code != Errc::kOk) return err;
  if (sc.agents.empty()) return make_error(Errc::kInvalidArgument, "agents: missing (or give a base scenario)");
  if (sc.agents.size() < 2)
    return make_error(Errc::kInvalidArgument, "agents: the game needs 2..8 agents, got " + std::to_string(sc.agents.size()));
  return sc;
}

Expected<ScenarioSpec> load_scenario_file(const std::string& path) {
  json doc;
  std::string error;
  if (!cli::read_json_file(path, &doc, &error)) return make_error(Errc::kInvalidArgument, error);
  auto sc = scenario_from_json(doc);
  if (!sc) return make_error(sc.error().code, path + ": " + sc.error().message);
  return sc;
}

json scenario_to_json(const ScenarioSpec& sc) {
  json doc;
  doc["name"] = sc.name;
  doc["intersection"] = intersection_to_json(sc.intersection);
  doc["horizon"] = {{"dt", sc.horizon.dt}, {"duration", sc.horizon.duration}};
  for (const AgentSpec& a : sc.agents) {
    json j;
    j["name"] = a.name;
    j["route"] = {{"from_arm", a.route.from_arm}, {"manoeuvre", to_string(a.route.manoeuvre)}};
    const VehicleLimits& l = a.vehicle.limits;
    j["vehicle"] = {{"length", a.vehicle.length}, {"width", a.vehicle.width}, {"wheelbase", a.vehicle.wheelbase},
                    {"limits", {{"v_max", l.v_max}, {"a_max", l.a_max}, {"d_max", l.d_max}, {"a_lat_max", l.a_lat_max},
                                {"j_lon_max", l.j_lon_max}, {"j_lat_max", l.j_lat_max},
                                {"steer_max", l.steer_max}, {"steer_rate_max", l.steer_rate_max}}}};
    j["zone"] = {{"long_margin", a.zone.long_margin}, {"lat_margin", a.zone.lat_margin},
                 {"long_headway", a.zone.long_headway}, {"lat_headway", a.zone.lat_headway}, {"mu_cut", a.zone.mu_cut}};
    const CostWeights& w = a.weights;
    j["weights"] = {{"proximity", w.proximity}, {"overlap", w.overlap}, {"jerk_lon", w.jerk_lon}, {"jerk_lat", w.jerk_lat},
                    {"time", w.time}, {"jerk_limit", w.jerk_limit}, {"offset", w.offset}};
    if (!a.grid.explicit_strategies.empty()) {
      for (const Strategy& s : a.grid.explicit_strategies)
        j["grid"]["strategies"].push_back({{"offsets", s.path.offsets}, {"v_target", s.speed.v_target}, {"t_reach", s.speed.t_reach},
                                            {"speed_shape", to_string(s.speed.shape)}});
    } else {
      j["grid"] = {{"path_amplitudes", a.grid.path_amplitudes}, {"path_shape", a.grid.path_shape},
                   {"target_speeds", a.grid.target_speeds}, {"reach_times", a.grid.reach_times},
                   {"speed_shape", to_string(a.grid.speed_shape)}};
    }
    j["initial"] = {{"s", a.initial.s}, {"d", a.initial.d}, {"v", a.initial.v}, {"a", a.initial.a}};
    j["completion_margin"] = a.completion_margin;
    j["knot_s"] = a.knot_s;
    j["knot_relax"] = a.knot_relax;
    j["drivable_only"] = a.drivable_only;
    doc["agents"].push_back(j);
  }
  return doc;
}

}  // namespace gnep::io
