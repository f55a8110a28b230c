#include "gnep_sim/setup_cache.hpp"

#include <scenario_json.hpp>  // apps/common's scenario writer (not gnep_sim/scenario_json.hpp)

#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace gnep_sim {

namespace {
constexpr std::size_t kMaxEntries = 16;  // per thread; cleared when full
}  // namespace

std::string model_key(const gnep::ScenarioSpec& spec) {
  gnep::ScenarioSpec s = spec;
  for (gnep::AgentSpec& a : s.agents) a.initial = gnep::AgentState{};
  return gnep::io::scenario_to_json(s).dump();
}

std::shared_ptr<const gnep::GameModel> cached_model(const gnep::ScenarioSpec& spec) {
  thread_local std::map<std::string, std::shared_ptr<const gnep::GameModel>> cache;
  const std::string key = model_key(spec);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  auto m = gnep::GameModel::create(spec);
  if (!m) throw std::runtime_error(spec.name + ": " + m.error().message);
  if (cache.size() >= kMaxEntries) cache.clear();
  auto shared = std::make_shared<const gnep::GameModel>(std::move(m.value()));
  cache.emplace(key, shared);
  return shared;
}

}  // namespace gnep_sim

namespace gnep_sim {

namespace {
template <class T>
void put(std::ostringstream& o, const T& v) {
  o << v << ';';
}
}  // namespace

std::string planner_key(const gnep::PlannerSpec& p) {
  gnep::ScenarioSpec game;
  game.intersection = p.map;
  game.horizon = p.horizon;
  game.agents = {p.ego, p.human};
  std::ostringstream o;
  o.precision(17);
  o << model_key(game) << '|';
  const gnep::SolverOptions& s = p.solver;
  put(o, static_cast<int>(s.kind)); put(o, s.threads); put(o, s.particles); put(o, s.max_iterations);
  put(o, s.sample_size); put(o, s.elite_size); put(o, s.omega); put(o, s.c1); put(o, s.c2); put(o, s.c_dev);
  put(o, s.tolerance); put(o, s.max_equilibria); put(o, s.collect_equilibria); put(o, static_cast<int>(s.selection));
  put(o, s.ego); put(o, s.max_ibr_rounds); put(o, s.worker_priority); put(o, s.worker_adaptive);
  const gnep::MatchOptions& m = p.match;
  put(o, m.max_lateral); put(o, m.max_heading); put(o, m.min_speed_ttc); put(o, m.max_ttc);
  const gnep::SafetyOptions& f = p.safety;
  put(o, f.check_margin); put(o, f.check_horizon); put(o, f.goes_below); put(o, f.braking_below); put(o, f.starting_above);
  put(o, f.wait_decel); put(o, f.rest_speed); put(o, f.rest_margin); put(o, f.zone_lat_margin); put(o, f.reuse_for);
  put(o, f.crawl_speed); put(o, f.yield);
  const gnep::FallbackOptions& b = p.fallback;
  put(o, b.decel); put(o, b.jerk); put(o, b.jerk_max); put(o, b.lat_accel_max); put(o, b.zone_margin);
  put(o, p.max_objects); put(o, p.max_players); put(o, p.plan_margin); put(o, p.drivable_slack);
  put(o, p.selection.keep_order); put(o, p.selection.rounds);
  const gnep::ContinuityOptions& c = p.continuity;
  put(o, c.enabled); put(o, c.jerk); put(o, c.heading); put(o, c.speed_tol); put(o, c.accel_tol); put(o, c.yaw_tol); put(o, c.offset_tol); put(o, c.heading_min_speed);
  put(o, c.max_age);
  const gnep::FollowOptions& l = p.follow;
  put(o, l.enabled); put(o, l.max_lateral); put(o, l.range); put(o, l.gap); put(o, l.response); put(o, l.ego_decel);
  put(o, l.leader_decel); put(o, l.recover_time);
  const gnep::StopSignOptions& g = p.stop_sign;
  put(o, g.obey); put(o, g.rest_speed); put(o, g.rest_time); put(o, g.reach); put(o, g.margin); put(o, g.decel); put(o, g.response);
  const gnep::GiveWayOptions& w = p.give_way;
  put(o, w.obey); put(o, w.clear_margin); put(o, w.min_speed); put(o, w.merge_length);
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
