#include "gnep_sim/setup_cache.hpp"

#include <map>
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
