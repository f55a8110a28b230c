#include "gnep_sim/setup_cache.hpp"

#include <map>
#include <mutex>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace gnep_sim {

namespace {
constexpr std::size_t kMaxEntries = 16;  // per thread; cleared when full

template <class T>
void put(std::ostringstream& o, const T& v) {
  o << v << ';';
}
template <class T>
void put_all(std::ostringstream& o, const T& xs) {
  o << '[';
  for (const auto& x : xs) put(o, x);
  o << ']';
}
}  // namespace

std::string intersection_key(const gnep::IntersectionSpec& s) {
  std::ostringstream o;
  o.precision(17);
  put(o, s.lane_width);
  put(o, s.path_ds);
  for (const gnep::ArmSpec& a : s.arms) {
    put(o, a.heading);
    put(o, a.length);
    put(o, a.turn_start);
  }
  return o.str();
}

std::string game_key(const gnep::ScenarioSpec& s) {
  std::ostringstream o;
  o.precision(17);
  o << intersection_key(s.intersection) << '|';
  put(o, s.horizon.dt);
  put(o, s.horizon.duration);
  for (const gnep::AgentSpec& a : s.agents) {
    o << '|';
    put(o, a.route.from_arm);
    put(o, static_cast<int>(a.route.manoeuvre));
    const gnep::Vehicle& v = a.vehicle;
    for (double x : {v.length, v.width, v.wheelbase, v.limits.v_max, v.limits.a_max, v.limits.d_max, v.limits.a_lat_max,
                     v.limits.j_lon_max, v.limits.j_lat_max})
      put(o, x);
    const gnep::SafetyZone& z = a.zone;
    for (double x : {z.long_margin, z.lat_margin, z.long_headway, z.lat_headway, z.mu_cut}) put(o, x);
    const gnep::CostWeights& w = a.weights;
    for (double x : {w.proximity, w.overlap, w.jerk_lon, w.jerk_lat, w.time, w.jerk_limit, w.offset}) put(o, x);
    put_all(o, a.grid.path_amplitudes);
    put_all(o, a.grid.path_shape);
    put_all(o, a.grid.target_speeds);
    put_all(o, a.grid.reach_times);
    put(o, static_cast<int>(a.grid.speed_shape));
    for (const gnep::Strategy& st : a.grid.explicit_strategies) {
      put_all(o, st.path.offsets);
      put(o, st.speed.v_target);
      put(o, st.speed.t_reach);
      put(o, static_cast<int>(st.speed.shape));
    }
    put(o, a.completion_margin);
    put_all(o, a.knot_s);
    put(o, a.knot_relax);
  }
  return o.str();
}

const gnep::Intersection& cached_intersection(const gnep::IntersectionSpec& spec) {
  thread_local std::map<std::string, std::unique_ptr<gnep::Intersection>> cache;
  const std::string key = intersection_key(spec);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto x = gnep::Intersection::create(spec);
  if (!x) throw std::runtime_error(x.error().message);
  if (cache.size() >= kMaxEntries) cache.clear();
  return *cache.emplace(key, std::make_unique<gnep::Intersection>(std::move(x.value()))).first->second;
}

gnep::IntersectionGame cached_game(const gnep::ScenarioSpec& spec) {
  thread_local std::map<std::string, std::unique_ptr<gnep::IntersectionGame>> cache;
  const std::string key = game_key(spec);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto g = gnep::IntersectionGame::create(spec);
  if (!g) throw std::runtime_error(spec.name + ": " + g.error().message);
  if (cache.size() >= kMaxEntries) cache.clear();
  return *cache.emplace(key, std::make_unique<gnep::IntersectionGame>(std::move(g.value()))).first->second;
}

}  // namespace gnep_sim

namespace gnep_sim {

std::string planner_key(const gnep::PlannerSpec& p) {
  gnep::ScenarioSpec game;
  game.intersection = p.map;
  game.horizon = p.horizon;
  game.agents = {p.ego, p.human};
  std::ostringstream o;
  o.precision(17);
  o << game_key(game) << '|';
  const gnep::SolverOptions& s = p.solver;
  put(o, static_cast<int>(s.kind)); put(o, s.threads); put(o, s.particles); put(o, s.max_iterations);
  put(o, s.sample_size); put(o, s.elite_size); put(o, s.omega); put(o, s.c1); put(o, s.c2); put(o, s.c_dev);
  put(o, s.tolerance); put(o, s.max_equilibria); put(o, s.collect_equilibria); put(o, static_cast<int>(s.selection));
  put(o, s.ego); put(o, s.max_ibr_rounds);
  const gnep::MatchOptions& m = p.match;
  put(o, m.max_lateral); put(o, m.max_heading); put(o, m.min_speed_ttc); put(o, m.max_ttc);
  const gnep::SafetyOptions& f = p.safety;
  put(o, f.check_margin); put(o, f.check_horizon); put(o, f.goes_below); put(o, f.braking_below);
  put(o, f.wait_decel); put(o, f.rest_speed); put(o, f.rest_margin); put(o, f.zone_lat_margin); put(o, f.reuse_for);
  const gnep::FallbackOptions& b = p.fallback;
  put(o, b.decel); put(o, b.jerk); put(o, b.jerk_max); put(o, b.zone_margin);
  put(o, p.max_objects);
  return o.str();
}

std::shared_ptr<const gnep::PlannerModel> cached_planner_model(const gnep::PlannerSpec& spec) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const gnep::PlannerModel>> cache;
  const std::string key = planner_key(spec);
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto m = gnep::PlannerModel::create(spec);
  if (!m) throw std::runtime_error("planner: " + m.error().message);
  if (cache.size() >= kMaxEntries) cache.clear();
  auto model = std::make_shared<const gnep::PlannerModel>(std::move(m.value()));
  cache.emplace(key, model);
  return model;
}

}  // namespace gnep_sim
