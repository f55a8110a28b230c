#include "gnep/model/game.hpp"

#include "sampling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace gnep {

namespace {

Error validate_weights(const CostWeights& w, const std::string& f) {
  if (!all_finite(w.proximity, w.overlap, w.jerk_lon, w.jerk_lat, w.time, w.jerk_limit, w.offset))
    return make_error(Errc::kNonFinite, f + ": every weight must be finite");
  if (w.proximity < 0 || w.overlap < 0 || w.jerk_lon < 0 || w.jerk_lat < 0 || w.time < 0 || w.jerk_limit < 0 ||
      w.offset < 0)
    return make_error(Errc::kOutOfRange, f + ": every weight must be >= 0");
  return {};
}

// Samples per trajectory of horizon h, or an error naming the field.
Expected<int> horizon_steps(const HorizonSpec& h, const GameCapacity& cap) {
  if (!all_finite(h.dt, h.duration)) return make_error(Errc::kNonFinite, "horizon: dt and duration must be finite");
  if (h.dt <= 0.0 || h.duration <= 0.0) return make_error(Errc::kNonPositive, "horizon: dt and duration must be > 0");
  if (h.dt < 0.01 || h.dt > 1.0) return make_error(Errc::kOutOfRange, "horizon.dt: must be in [0.01, 1] s");
  const double steps_real = h.duration / h.dt;
  const int steps = static_cast<int>(std::lround(steps_real)) + 1;
  if (std::fabs(steps_real - std::round(steps_real)) > 1e-6)
    return make_error(Errc::kOutOfRange, "horizon.duration: must be a whole number of dt");
  if (cap.max_steps < 2 || cap.max_strategies < 1) return make_error(Errc::kOutOfRange, "capacity: must be positive");
  if (steps > cap.max_steps)
    return make_error(Errc::kCapacityExceeded, "horizon: " + std::to_string(steps) + " samples exceed the capacity of " +
                                                   std::to_string(cap.max_steps));
  return steps;
}

}  // namespace

Expected<GameModel> GameModel::create(const ScenarioSpec& spec, const GameCapacity& cap) {
  auto steps = horizon_steps(spec.horizon, cap);
  if (!steps) return steps.error();
  const int n = static_cast<int>(spec.agents.size());
  if (n < 1) return make_error(Errc::kOutOfRange, "agents: at least one agent is needed");
  if (n > kMaxAgents)
    return make_error(Errc::kCapacityExceeded, "agents: at most " + std::to_string(kMaxAgents) + " agents");
  auto inter = Intersection::create(spec.intersection);
  if (!inter) return inter.error();

  GameModel g;
  g.spec_ = spec;
  g.agents_ = spec.agents;
  g.intersection_ = std::move(inter.value());
  g.steps_ = *steps;
  g.windows_ = (g.steps_ + kWindow - 1) / kWindow;
  g.t_.resize(g.steps_);
  for (int t = 0; t < g.steps_; ++t) g.t_[t] = t * spec.horizon.dt;
  for (int i = 0; i < n; ++i)
    if (Error e = g.add_agent(i, cap); e.code != Errc::kOk) return e;
  // Path tables reach as far as any strategy can drive within the horizon.
  g.table_step_ = 0.1;
  double reach = 0.0;
  for (int i = 0; i < n; ++i) {
    double vmax = g.agents_[i].vehicle.limits.v_max;
    for (const Strategy& s : g.grids_[i].strategies) vmax = std::max(vmax, s.speed.v_target);
    reach = std::max(reach, 1.3 * vmax * spec.horizon.duration + 30.0);
  }
  g.table_points_ = static_cast<int>(reach / g.table_step_) + 2;
  if (Error e = g.check_initial_states(); e.code != Errc::kOk) return e;
  return g;
}

Error GameModel::add_agent(int i, const GameCapacity& cap) {
  AgentSpec& a = agents_[i];
  const std::string f = "agents[" + std::to_string(i) + "]";
  if (Error e = validate(a.vehicle, f + ".vehicle"); e.code != Errc::kOk) return e;
  if (Error e = validate(a.zone, f + ".zone"); e.code != Errc::kOk) return e;
  if (Error e = validate_weights(a.weights, f + ".weights"); e.code != Errc::kOk) return e;
  if (a.route.from_arm < 0 || a.route.from_arm > 3) return make_error(Errc::kOutOfRange, f + ".route.from_arm: must be 0..3");
  if (!all_finite(a.completion_margin, a.knot_relax, a.knot_s[0], a.knot_s[1], a.knot_s[2]))
    return make_error(Errc::kNonFinite, f + ": completion_margin, knot_relax and knot_s must be finite");
  if (a.knot_relax <= 0.5) return make_error(Errc::kOutOfRange, f + ".knot_relax: must be > 0.5 m");
  if (!all_finite(a.jerk_blend, a.jerk_ramp, a.blend_kappa, a.blend_time))
    return make_error(Errc::kNonFinite, f + ": jerk_blend, jerk_ramp, blend_kappa and blend_time must be finite");
  if (a.jerk_blend < 0.0 || a.jerk_ramp < 0.0 || a.blend_kappa < 0.0 || a.blend_time < 0.0)
    return make_error(Errc::kOutOfRange, f + ": jerk_blend, jerk_ramp, blend_kappa and blend_time must be >= 0");
  auto path = intersection_.reference_path(a.route);
  if (!path) return make_error(path.error().code, f + "." + path.error().message);
  if (a.knot_s[0] == 0.0 && a.knot_s[1] == 0.0 && a.knot_s[2] == 0.0) {
    a.knot_s = {path->turn_begin_s - 4.0, path->center_s, path->turn_end_s + 4.0};
  }
  for (int q = 0; q + 1 < kPathKnots; ++q)
    if (!(a.knot_s[q + 1] > a.knot_s[q] + 0.5)) return make_error(Errc::kOutOfRange, f + ".knot_s: must increase by > 0.5 m");
  auto grid = StrategyGrid::build(a.grid, cap.max_strategies, f + ".grid");
  if (!grid) return grid.error();
  paths_.push_back(std::move(path.value()));
  grids_.push_back(std::move(grid.value()));
  int grp = -1;
  for (std::size_t q = 0; q < group_zone_.size(); ++q)
    if (group_zone_[q] == a.zone) grp = static_cast<int>(q);
  if (grp < 0) {
    grp = static_cast<int>(group_zone_.size());
    group_zone_.push_back(a.zone);
  }
  group_.push_back(grp);
  return {};
}

Error GameModel::check_initial_states() const {
  for (int i = 0; i < num_agents(); ++i) {
    const AgentState& st = agents_[i].initial;
    const Errc e = check_state(i, st);
    if (e == Errc::kOk) continue;
    const std::string f = "agents[" + std::to_string(i) + "].initial";
    if (e == Errc::kNonFinite) return make_error(e, f + ": must be finite");
    if (e == Errc::kOffRoad) return make_error(e, f + ": the start is off the road");
    if (st.v < 0.0 || st.v > 70.0) return make_error(e, f + ".v: must be in [0, 70] m/s");
    if (std::fabs(st.a) > 20.0) return make_error(e, f + ".a: |a| must be <= 20 m/s^2");
    if (std::fabs(st.d) > 5.0) return make_error(e, f + ".d: |d| must be <= 5 m");
    if (st.has_jerk && std::fabs(st.j) > 50.0) return make_error(e, f + ".j: |j| must be <= 50 m/s^3");
    if (st.has_heading && std::fabs(st.d1) > 1.0) return make_error(e, f + ".d1: |dd/ds| must be <= 1");
    if (st.has_heading && std::fabs(st.d2) > 2.0) return make_error(e, f + ".d2: |d''(s)| must be <= 2 1/m");
    return make_error(e, f + ".s: must be in [-50, path length + 50] m (path length " +
                             std::to_string(static_cast<int>(paths_[i].length())) + " m)");
  }
  return {};
}

Errc GameModel::check_state(int i, const AgentState& st) const noexcept {
  if (!all_finite(st.s, st.d, st.v, st.a)) return Errc::kNonFinite;
  if (st.v < 0.0 || st.v > 70.0 || std::fabs(st.a) > 20.0 || std::fabs(st.d) > 5.0) return Errc::kOutOfRange;
  if (st.has_jerk) {
    if (!std::isfinite(st.j)) return Errc::kNonFinite;
    if (std::fabs(st.j) > 50.0) return Errc::kOutOfRange;
  }
  if (st.has_heading) {  // within 45 deg of the lane's heading, |d''| physical
    if (!all_finite(st.d1, st.d2)) return Errc::kNonFinite;
    if (std::fabs(st.d1) > 1.0 || std::fabs(st.d2) > 2.0) return Errc::kOutOfRange;
    if (std::isnan(st.first_knot)) return Errc::kNonFinite;
  }
  if (st.s < -50.0 || st.s > paths_[i].length() + 50.0) return Errc::kOutOfRange;
  if (!intersection_.on_road(paths_[i].point(st.s, st.d))) return Errc::kOffRoad;
  return Errc::kOk;
}

GameData GameModel::create_data() const {
  GameData d;
  const int n = num_agents(), T = steps_, groups = num_groups();
  d.t_ = t_;
  d.steps_ = T;
  d.states_.resize(n);
  d.windows_ = windows_;
  d.group_zone_ = group_zone_;
  d.scratch_.assign(2 * 3 * static_cast<std::size_t>(T), 0.0);  // per thread of set_states
  d.banks_.resize(n);
  d.path_tables_.resize(n);
  d.reference_.resize(n);
  d.path_ready_.resize(n);
  d.unary_ready_.resize(n);
  d.need_sigma_.assign(n, 0.0);
  d.need_ds_.assign(n, 0.0);
  d.speed_tables_.resize(n);
  for (int i = 0; i < n; ++i) {
    detail::TrajectoryBank& b = d.banks_[i];
    const int K = grids_[i].size();
    b.strategies = K;
    const std::size_t kt = static_cast<std::size_t>(K) * T;
    for (auto* arr : {&b.x, &b.y, &b.yaw, &b.c, &b.s, &b.v, &b.a, &b.j_lon, &b.kappa, &b.a_lat, &b.j_lat, &b.progress,
                      &b.offset})
      arr->assign(kt, 0.0);
    b.shape.assign(kt * groups, EllipseShape{});
    b.radius.assign(kt * groups, 0.0);
    b.window_box.assign(static_cast<std::size_t>(K) * windows_ * 4, 0.0);
    b.unary_cost.assign(K, 0.0);
    b.terms.assign(K, UnaryTerms{});
    b.constraints.assign(K, UnaryConstraints{});
    b.feasible.assign(K, 0);
    b.car = agents_[i].vehicle;
    b.path_index = grids_[i].path_index;
    b.speed_index = grids_[i].speed_index;
    b.sampled = detail::RowTags(K);
    d.speed_tables_[i].resize(grids_[i].speeds.size());
    for (detail::SpeedTable& sp : d.speed_tables_[i])
      for (auto* arr : {&sp.v, &sp.a, &sp.j, &sp.progress}) arr->assign(T, 0.0);
    d.path_tables_[i].resize(grids_[i].paths.size());
    d.path_ready_[i].assign(grids_[i].paths.size(), 0);
    d.unary_ready_[i].assign(static_cast<std::size_t>(K), 0);
    for (detail::PathTable& pt : d.path_tables_[i]) {
      pt.n = table_points_;
      for (auto* arr : {&pt.sigma, &pt.x, &pt.y, &pt.yaw, &pt.c, &pt.s, &pt.kappa, &pt.dkappa, &pt.d, &pt.road})
        arr->assign(pt.n, 0.0);
    }
    detail::ReferenceSamples& rs = d.reference_[i];
    for (auto* arr : {&rs.x, &rs.y, &rs.yaw, &rs.kappa, &rs.dkappa, &rs.sin_yaw, &rs.cos_yaw}) arr->assign(table_points_, 0.0);
  }
  AgentState init[kMaxAgents];
  for (int i = 0; i < n; ++i) init[i] = agents_[i].initial;
  set_states(*this, d, init, n);  // validated by create()
  return d;
}

Profile map_profile(const GameModel& from, const Profile& profile, const GameModel& to) noexcept {
  Profile out{};
  const int n = std::min(from.num_agents(), to.num_agents());
  for (int i = 0; i < n; ++i) {
    const int k = std::clamp(profile[i], 0, from.num_strategies(i) - 1);
    out[i] = to.grid(i).nearest(from.grid(i).strategies[k]);
  }
  return out;
}

}  // namespace gnep
