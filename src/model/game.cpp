#include "gnep/model/game.hpp"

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

// Lateral offset d(s) of a path: septic smoothstep blends between knots (s_q, d_q), so that d is
// C3 and the driven curvature and its slope stay continuous.
struct OffsetCurve {
  std::array<double, kPathKnots + 2> s{}, d{};
  int n = 0;
  void eval(double x, double* d0, double* d1, double* d2) const noexcept {
    if (x <= s[0]) { *d0 = d[0]; *d1 = 0.0; *d2 = 0.0; return; }
    for (int q = 0; q + 1 < n; ++q) {
      if (x < s[q + 1]) {
        const double h = s[q + 1] - s[q], u = (x - s[q]) / h, dd = d[q + 1] - d[q];
        *d0 = d[q] + dd * septic_step(u);
        *d1 = dd * septic_step_d1(u) / h;
        *d2 = dd * septic_step_d2(u) / (h * h);
        return;
      }
    }
    *d0 = d[n - 1]; *d1 = 0.0; *d2 = 0.0;
  }
};

}  // namespace

Expected<IntersectionGame> IntersectionGame::create(const ScenarioSpec& spec, const GameCapacity& cap) {
  const HorizonSpec& h = spec.horizon;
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
  const int n = static_cast<int>(spec.agents.size());
  if (n < 1) return make_error(Errc::kOutOfRange, "agents: at least one agent is needed");
  if (n > kMaxAgents)
    return make_error(Errc::kCapacityExceeded, "agents: at most " + std::to_string(kMaxAgents) + " agents");
  auto inter = Intersection::create(spec.intersection);
  if (!inter) return inter.error();

  IntersectionGame g;
  g.spec_ = spec;
  g.agents_ = spec.agents;
  g.intersection_ = std::move(inter.value());
  g.steps_ = steps;
  g.capacity_steps_ = cap.max_steps;
  g.windows_ = (steps + kWindow - 1) / kWindow;
  g.t_.resize(steps);
  for (int t = 0; t < steps; ++t) g.t_[t] = t * h.dt;

  for (int i = 0; i < n; ++i) {
    AgentSpec& a = g.agents_[i];
    const std::string f = "agents[" + std::to_string(i) + "]";
    if (Error e = validate(a.vehicle, f + ".vehicle"); e.code != Errc::kOk) return e;
    if (Error e = validate(a.zone, f + ".zone"); e.code != Errc::kOk) return e;
    if (Error e = validate_weights(a.weights, f + ".weights"); e.code != Errc::kOk) return e;
    if (a.route.from_arm < 0 || a.route.from_arm > 3) return make_error(Errc::kOutOfRange, f + ".route.from_arm: must be 0..3");
    if (!all_finite(a.completion_margin, a.knot_relax, a.knot_s[0], a.knot_s[1], a.knot_s[2]))
      return make_error(Errc::kNonFinite, f + ": completion_margin, knot_relax and knot_s must be finite");
    if (a.knot_relax <= 0.5) return make_error(Errc::kOutOfRange, f + ".knot_relax: must be > 0.5 m");
    auto path = g.intersection_.reference_path(a.route);
    if (!path) return make_error(path.error().code, f + "." + path.error().message);
    if (a.knot_s[0] == 0.0 && a.knot_s[1] == 0.0 && a.knot_s[2] == 0.0) {
      a.knot_s = {path->turn_begin_s - 4.0, path->center_s, path->turn_end_s + 4.0};
    }
    for (int q = 0; q + 1 < kPathKnots; ++q)
      if (!(a.knot_s[q + 1] > a.knot_s[q] + 0.5)) return make_error(Errc::kOutOfRange, f + ".knot_s: must increase by > 0.5 m");
    auto grid = StrategyGrid::build(a.grid, cap.max_strategies, f + ".grid");
    if (!grid) return grid.error();
    g.paths_.push_back(std::move(path.value()));
    g.grids_.push_back(std::move(grid.value()));
    // Perspective groups: agents with identical safety zones share one set of ellipses.
    int grp = -1;
    for (std::size_t q = 0; q < g.group_zone_.size(); ++q)
      if (g.group_zone_[q] == a.zone) grp = static_cast<int>(q);
    if (grp < 0) {
      grp = static_cast<int>(g.group_zone_.size());
      g.group_zone_.push_back(a.zone);
    }
    g.group_.push_back(grp);
  }
  const int groups = static_cast<int>(g.group_zone_.size());
  // Path tables reach as far as any strategy can drive within the horizon.
  g.table_step_ = 0.1;
  double reach = 0.0;
  for (int i = 0; i < n; ++i) {
    double vmax = g.agents_[i].vehicle.limits.v_max;
    for (const Strategy& s : g.grids_[i].strategies) vmax = std::max(vmax, s.speed.v_target);
    reach = std::max(reach, 1.3 * vmax * h.duration + 30.0);
  }
  g.table_points_ = static_cast<int>(reach / g.table_step_) + 2;
  g.banks_.resize(n);
  g.path_tables_.resize(n);
  for (int i = 0; i < n; ++i) {
    Bank& b = g.banks_[i];
    const int K = g.grids_[i].size();
    b.strategies = K;
    const std::size_t kt = static_cast<std::size_t>(K) * steps;
    for (auto* arr : {&b.x, &b.y, &b.yaw, &b.c, &b.s, &b.v, &b.a, &b.j_lon, &b.kappa, &b.a_lat, &b.j_lat, &b.progress,
                      &b.offset})
      arr->assign(kt, 0.0);
    b.shape.assign(kt * groups, EllipseShape{});
    b.radius.assign(kt * groups, 0.0);
    b.window_box.assign(static_cast<std::size_t>(K) * g.windows_ * 4, 0.0);
    b.unary_cost.assign(K, 0.0);
    b.terms.assign(K, UnaryTerms{});
    b.constraints.assign(K, UnaryConstraints{});
    b.feasible.assign(K, 0);
    g.speed_tables_.resize(n);
    g.speed_tables_[i].resize(g.grids_[i].speeds.size());
    for (SpeedTable& sp : g.speed_tables_[i])
        for (auto* arr : {&sp.v, &sp.a, &sp.j, &sp.progress}) arr->assign(steps, 0.0);
    g.path_tables_[i].resize(g.grids_[i].paths.size());
    for (PathTable& pt : g.path_tables_[i]) {
      pt.n = g.table_points_;
      for (auto* arr : {&pt.sigma, &pt.x, &pt.y, &pt.yaw, &pt.c, &pt.s, &pt.kappa, &pt.dkappa, &pt.d, &pt.road})
        arr->assign(pt.n, 0.0);
    }
  }
  g.states_.resize(n);
  std::vector<AgentState> init(n);
  for (int i = 0; i < n; ++i) init[i] = g.agents_[i].initial;
  for (int i = 0; i < n; ++i) {
    const Errc e = g.validate_state(i, init[i]);
    if (e != Errc::kOk) {
      const std::string f = "agents[" + std::to_string(i) + "].initial";
      if (e == Errc::kNonFinite) return make_error(e, f + ": must be finite");
      if (e == Errc::kOffRoad) return make_error(e, f + ": the start is off the road");
      const AgentState& st = init[i];
      if (st.v < 0.0 || st.v > 70.0) return make_error(e, f + ".v: must be in [0, 70] m/s");
      if (std::fabs(st.a) > 20.0) return make_error(e, f + ".a: |a| must be <= 20 m/s^2");
      if (std::fabs(st.d) > 5.0) return make_error(e, f + ".d: |d| must be <= 5 m");
      return make_error(e, f + ".s: must be in [-50, path length + 50] m (path length " +
                               std::to_string(static_cast<int>(g.paths_[i].length())) + " m)");
    }
  }
  g.set_states(init.data(), n);
  return g;
}

Errc IntersectionGame::validate_state(int i, const AgentState& st) const noexcept {
  if (!all_finite(st.s, st.d, st.v, st.a)) return Errc::kNonFinite;
  if (st.v < 0.0 || st.v > 70.0 || std::fabs(st.a) > 20.0 || std::fabs(st.d) > 5.0) return Errc::kOutOfRange;
  if (st.s < -50.0 || st.s > paths_[i].length() + 50.0) return Errc::kOutOfRange;
  const PathPoint p = paths_[i].at(st.s);
  const Vec2 c(p.x - st.d * std::sin(p.yaw), p.y + st.d * std::cos(p.yaw));
  if (!intersection_.on_road(c)) return Errc::kOffRoad;
  return Errc::kOk;
}

Errc IntersectionGame::set_states(const AgentState* states, int count) noexcept {
  if (states == nullptr || count != num_agents()) return Errc::kInvalidArgument;
  for (int i = 0; i < count; ++i) {
    const Errc e = validate_state(i, states[i]);
    if (e != Errc::kOk) return e;
  }
  for (int i = 0; i < count; ++i) states_[i] = states[i];
  for (int i = 0; i < count; ++i) {
    for (int p = 0; p < static_cast<int>(path_tables_[i].size()); ++p) build_path_table(i, p);
    for (int q = 0; q < static_cast<int>(speed_tables_[i].size()); ++q) build_speed_table(i, q);
    sample_agent(i);
  }
  return Errc::kOk;
}

void IntersectionGame::build_path_table(int i, int p) noexcept {
  const AgentSpec& a = agents_[i];
  const AgentState& st = states_[i];
  const PathParams& pp = grids_[i].paths[p];
  OffsetCurve oc;
  oc.s[0] = st.s;
  oc.d[0] = st.d;
  oc.n = 1;
  // Knots too close ahead would force a sharp lateral blend (every strategy breaking the lateral
  // acceleration limit): only knots at least max(5 m, 1 s of travel) ahead shape the path.
  const double knot_lead = std::max(5.0, st.v * 1.0);
  for (int q = 0; q < kPathKnots; ++q) {
    if (a.knot_s[q] > st.s + knot_lead) {
      oc.s[oc.n] = a.knot_s[q];
      oc.d[oc.n] = pp.offsets[q];
      ++oc.n;
    }
  }
  oc.s[oc.n] = oc.s[oc.n - 1] + a.knot_relax;
  oc.d[oc.n] = 0.0;
  ++oc.n;
  PathTable& tb = path_tables_[i][p];
  const ReferencePath& ref = paths_[i];
  // Only as far as any strategy can drive: speeds never exceed max(v0, v_target) + a0+ t_reach.
  double v_bound = st.v + std::max(st.a, 0.0) * 10.0;
  for (const Strategy& strat : grids_[i].strategies)
    v_bound = std::max(v_bound, strat.speed.v_target + std::max(st.a, 0.0) * strat.speed.t_reach);
  const double reach = v_bound * spec_.horizon.duration * 1.05 + 5.0;
  tb.used = std::min(tb.n, static_cast<int>(reach / table_step_) + 3);
  const double hl = 0.5 * a.vehicle.length, hw = 0.5 * a.vehicle.width;
  double sigma = 0.0, g_prev = 1.0, yaw_prev = 0.0;
  for (int n = 0; n < tb.used; ++n) {
    const double s = st.s + n * table_step_;
    double d, d1, d2;
    oc.eval(s, &d, &d1, &d2);
    const PathPoint r = ref.at(s);
    const double A = 1.0 - r.kappa * d;
    const double g = std::sqrt(A * A + d1 * d1);
    double yaw = r.yaw + std::atan2(d1, A);
    if (n > 0) yaw = yaw_prev + wrap_angle(yaw - yaw_prev);
    yaw_prev = yaw;
    if (n > 0) sigma += 0.5 * (g + g_prev) * table_step_;
    g_prev = g;
    tb.sigma[n] = sigma;
    tb.x[n] = r.x - d * std::sin(r.yaw);
    tb.y[n] = r.y + d * std::cos(r.yaw);
    tb.yaw[n] = yaw;
    tb.kappa[n] = (A * (r.kappa * A + d2) - d1 * (-r.dkappa * d - 2.0 * r.kappa * d1)) / (g * g * g);
    tb.d[n] = d;
    const double c = std::cos(yaw), sn = std::sin(yaw);
    tb.c[n] = c;
    tb.s[n] = sn;
    double road = 1e9;
    for (int corner = 0; corner < 4; ++corner) {
      const double sl = (corner & 1) ? hl : -hl, sw = (corner & 2) ? hw : -hw;
      road = std::min(road, intersection_.road_margin(Vec2(tb.x[n] + sl * c - sw * sn, tb.y[n] + sl * sn + sw * c)));
    }
    // Past the end of its route the map says nothing: no road constraint there.
    tb.road[n] = s > ref.length() ? 1e9 : road;
  }
  for (int n = 0; n < tb.used; ++n) {
    const int lo = std::max(n - 1, 0), hi = std::min(n + 1, tb.used - 1);
    const double dsig = tb.sigma[hi] - tb.sigma[lo];
    tb.dkappa[n] = dsig > 0.0 ? (tb.kappa[hi] - tb.kappa[lo]) / dsig : 0.0;
  }
}

void IntersectionGame::build_speed_table(int i, int q) noexcept {
  const AgentState& st = states_[i];
  const SpeedParams& sp = grids_[i].speeds[q];
  SpeedTable& tb = speed_tables_[i][q];
  const double dt = spec_.horizon.dt;
  double sigma = 0.0;
  for (int t = 0; t < steps_; ++t) {
    const SpeedSample s = speed_at(sp, st.v, st.a, t_[t]);
    if (t > 0) {  // Simpson's rule over [t-1, t]
      const double vm = speed_at(sp, st.v, st.a, t_[t] - 0.5 * dt).v;
      sigma += dt * (tb.v[t - 1] + 4.0 * vm + s.v) / 6.0;
    }
    tb.v[t] = s.v;
    tb.a[t] = s.a;
    tb.j[t] = s.j;
    tb.progress[t] = sigma;
  }
}

void IntersectionGame::sample_agent(int i) noexcept {
  const AgentSpec& a = agents_[i];
  const AgentState& st = states_[i];
  const StrategyGrid& grid = grids_[i];
  Bank& b = banks_[i];
  const VehicleLimits& lim = a.vehicle.limits;
  const int T = steps_, K = b.strategies, G = static_cast<int>(group_zone_.size());
  const double dt = spec_.horizon.dt;
  const double r_fp = a.vehicle.half_diagonal();
  const double goal_s = paths_[i].turn_end_s + a.completion_margin;
  for (int k = 0; k < K; ++k) {
    const PathTable& tb = path_tables_[i][grid.path_index[k]];
    const SpeedTable& spd = speed_tables_[i][grid.speed_index[k]];
    const std::size_t base = static_cast<std::size_t>(k) * T;
    UnaryTerms terms;
    UnaryConstraints cons{-1e9, -1e9, -1e9, -1e9, -1e9};
    int j = 0;  // walking index into the path table
    for (int t = 0; t < T; ++t) {
      const SpeedSample sp{spd.v[t], spd.a[t], spd.j[t]};
      const double sigma = spd.progress[t];
      while (j + 2 < tb.used && tb.sigma[j + 1] <= sigma) ++j;
      double x, y, yaw, c, s, kappa, dkappa, d, road;
      const double span = tb.sigma[j + 1] - tb.sigma[j];
      const double w = span > 0.0 ? (sigma - tb.sigma[j]) / span : 0.0;
      if (w <= 1.0) {
        auto lerp = [&](const std::vector<double>& v) { return v[j] + w * (v[j + 1] - v[j]); };
        x = lerp(tb.x); y = lerp(tb.y); yaw = lerp(tb.yaw); c = lerp(tb.c); s = lerp(tb.s);
        kappa = lerp(tb.kappa); dkappa = lerp(tb.dkappa); d = lerp(tb.d);
        road = std::min(tb.road[j], tb.road[j + 1]);
      } else {  // past the table: straight along the last heading
        const int e = tb.used - 1;
        const double extra = sigma - tb.sigma[e];
        yaw = tb.yaw[e]; c = tb.c[e]; s = tb.s[e];
        x = tb.x[e] + extra * c;
        y = tb.y[e] + extra * s;
        kappa = 0.0; dkappa = 0.0; d = tb.d[e];
        road = 1e9;  // beyond the table, i.e. beyond the route's end
      }
      const std::size_t q = base + t;
      b.x[q] = x; b.y[q] = y; b.yaw[q] = yaw; b.c[q] = c; b.s[q] = s;
      b.v[q] = sp.v; b.a[q] = sp.a; b.j_lon[q] = sp.j; b.kappa[q] = kappa;
      b.a_lat[q] = sp.v * sp.v * kappa;
      b.j_lat[q] = 2.0 * sp.v * sp.a * kappa + sp.v * sp.v * sp.v * dkappa;
      b.progress[q] = sigma; b.offset[q] = d;
      for (int gi = 0; gi < G; ++gi) {
        const SafetyZone& z = group_zone_[gi];
        const double ea = z.semi_long(a.vehicle, sp.v), eb = z.semi_lat(a.vehicle, sp.v);
        const std::size_t gq = (static_cast<std::size_t>(gi) * K + k) * T + t;
        b.shape[gq] = shape_of_cs(c, s, ea, eb);
        b.radius[gq] = std::max(ea, eb);
      }
      // Unary terms, trapezoidal weights.
      const double wt = (t == 0 || t == T - 1) ? 0.5 * dt : dt;
      const double jl = b.j_lon[q], jt = b.j_lat[q];
      terms.jerk_lon += wt * jl * jl;
      terms.jerk_lat += wt * jt * jt;
      const double ex_l = std::max(std::fabs(jl) - lim.j_lon_max, 0.0), ex_t = std::max(std::fabs(jt) - lim.j_lat_max, 0.0);
      terms.jerk_limit += wt * (ex_l * ex_l + ex_t * ex_t);
      terms.offset += wt * d * d;
      cons.speed = std::max(cons.speed, sp.v - lim.v_max);
      cons.accel = std::max(cons.accel, sp.a - lim.a_max);
      cons.decel = std::max(cons.decel, -sp.a - lim.d_max);
      cons.lat_accel = std::max(cons.lat_accel, std::fabs(b.a_lat[q]) - lim.a_lat_max);
      cons.road = std::max(cons.road, -road);
    }
    // Completion time: when the driven distance reaches the goal's, extrapolated at the final
    // speed (at least 0.5 m/s) when the horizon ends first.
    double goal_sigma = 0.0;
    {
      const double f = (goal_s - st.s) / table_step_;
      if (f <= 0.0) {
        goal_sigma = 0.0;
      } else if (f >= tb.used - 1) {
        goal_sigma = tb.sigma[tb.used - 1] + (f - (tb.used - 1)) * table_step_;
      } else {
        const int fi = static_cast<int>(f);
        goal_sigma = tb.sigma[fi] + (f - fi) * (tb.sigma[fi + 1] - tb.sigma[fi]);
      }
    }
    double t_done = -1.0;
    if (goal_sigma <= 0.0) t_done = 0.0;
    for (int t = 1; t < T && t_done < 0.0; ++t) {
      const double p0 = b.progress[base + t - 1], p1 = b.progress[base + t];
      if (p1 >= goal_sigma) t_done = t_[t - 1] + dt * (goal_sigma - p0) / std::max(p1 - p0, 1e-12);
    }
    if (t_done < 0.0) {
      const double rest = goal_sigma - b.progress[base + T - 1];
      t_done = t_[T - 1] + rest / std::max(b.v[base + T - 1], 0.5);
    }
    terms.time = t_done;
    b.terms[k] = terms;
    b.constraints[k] = cons;
    b.unary_cost[k] = weighted(a.weights, terms);
    b.feasible[k] = cons.worst() <= 1e-9 ? 1 : 0;
    // Broad-phase window boxes, inflated by the largest reach of any perspective's zone.
    for (int w = 0; w < windows_; ++w) {
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (int t = w * kWindow; t < std::min(T, (w + 1) * kWindow); ++t) {
        double r = r_fp;
        for (int gi = 0; gi < G; ++gi)
          r = std::max(r, group_zone_[gi].mu_cut * b.radius[(static_cast<std::size_t>(gi) * K + k) * T + t]);
        const std::size_t q = base + t;
        x0 = std::min(x0, b.x[q] - r); x1 = std::max(x1, b.x[q] + r);
        y0 = std::min(y0, b.y[q] - r); y1 = std::max(y1, b.y[q] + r);
      }
      double* box = &b.window_box[(static_cast<std::size_t>(k) * windows_ + w) * 4];
      box[0] = x0; box[1] = x1; box[2] = y0; box[3] = y1;
    }
  }
}

bool IntersectionGame::pair_costs(int i, int j, int ki, int kj, double* cost_i, double* cost_j) const noexcept {
  return pair_costs_impl<false>(i, j, ki, kj, cost_i, cost_j, nullptr);
}

bool IntersectionGame::pair_costs_counted(int i, int j, int ki, int kj, double* cost_i, double* cost_j,
                                          BroadPhaseCounts* counts) const noexcept {
  return pair_costs_impl<true>(i, j, ki, kj, cost_i, cost_j, counts);
}

template <bool kCount>
bool IntersectionGame::pair_costs_impl(int i, int j, int ki, int kj, double* cost_i, double* cost_j,
                                       BroadPhaseCounts* counts) const noexcept {
  const Bank& A = banks_[i];
  const Bank& B = banks_[j];
  const int T = steps_;
  const int gi = group_[i], gj = group_[j];
  const bool same = gi == gj;
  const double mci = group_zone_[gi].mu_cut, mcj = group_zone_[gj].mu_cut;
  const double dt = spec_.horizon.dt;
  const Vehicle& vi = agents_[i].vehicle;
  const Vehicle& vj = agents_[j].vehicle;
  const double hli = 0.5 * vi.length, hwi = 0.5 * vi.width, hlj = 0.5 * vj.length, hwj = 0.5 * vj.width;
  const double rfp = vi.half_diagonal() + vj.half_diagonal(), rfp2 = rfp * rfp;
  const std::size_t ai = static_cast<std::size_t>(ki) * T, bj = static_cast<std::size_t>(kj) * T;
  const std::size_t gai = (static_cast<std::size_t>(gi) * A.strategies + ki) * T;
  const std::size_t gbi = (static_cast<std::size_t>(gi) * B.strategies + kj) * T;
  const std::size_t gaj = (static_cast<std::size_t>(gj) * A.strategies + ki) * T;
  const std::size_t gbj = (static_cast<std::size_t>(gj) * B.strategies + kj) * T;
  const double* wa = &A.window_box[static_cast<std::size_t>(ki) * windows_ * 4];
  const double* wb = &B.window_box[static_cast<std::size_t>(kj) * windows_ * 4];
  double prox_i = 0.0, ov_i = 0.0, prox_j = 0.0, ov_j = 0.0;
  for (int w = 0; w < windows_; ++w) {
    const double* p = wa + 4 * w;
    const double* q = wb + 4 * w;
    const int t_end = std::min(T, (w + 1) * kWindow);
    if constexpr (kCount) counts->steps += t_end - w * kWindow;
    if (p[1] < q[0] || q[1] < p[0] || p[3] < q[2] || q[3] < p[2]) continue;
    if constexpr (kCount) counts->window_steps += t_end - w * kWindow;
    for (int t = w * kWindow; t < t_end; ++t) {
      const double dx = B.x[bj + t] - A.x[ai + t], dy = B.y[bj + t] - A.y[ai + t];
      const double d2 = dx * dx + dy * dy;
      if (d2 < rfp2) {
        if constexpr (kCount) ++counts->box_tests;
        const double sep = box_separation(A.x[ai + t], A.y[ai + t], A.c[ai + t], A.s[ai + t], hli, hwi, B.x[bj + t],
                                          B.y[bj + t], B.c[bj + t], B.s[bj + t], hlj, hwj);
        if (sep < 0.0) return false;
      }
      const double wt = (t == 0 || t == T - 1) ? 0.5 * dt : dt;
      const double ri = A.radius[gai + t] + B.radius[gbi + t];
      if (d2 < mci * mci * ri * ri) {
        if constexpr (kCount) ++counts->ellipse_steps;
        const double mu = contact_scale_if_below(dx, dy, A.shape[gai + t], B.shape[gbi + t], mci);
        prox_i = std::max(prox_i, proximity_term(mu, mci));
        ov_i += wt * overlap_term(mu);
      }
      if (!same) {
        const double rj = A.radius[gaj + t] + B.radius[gbj + t];
        if (d2 < mcj * mcj * rj * rj) {
          const double mu = contact_scale_if_below(dx, dy, A.shape[gaj + t], B.shape[gbj + t], mcj);
          prox_j = std::max(prox_j, proximity_term(mu, mcj));
          ov_j += wt * overlap_term(mu);
        }
      }
    }
  }
  if (same) { prox_j = prox_i; ov_j = ov_i; }
  const CostWeights& wi = agents_[i].weights;
  const CostWeights& wj = agents_[j].weights;
  *cost_i = wi.proximity * prox_i + wi.overlap * ov_i;
  *cost_j = wj.proximity * prox_j + wj.overlap * ov_j;
  return true;
}

PairTerms IntersectionGame::pair_terms(int i, int j, int ki, int kj) const noexcept {
  PairTerms out;
  const Bank& A = banks_[i];
  const Bank& B = banks_[j];
  const int T = steps_;
  const int gi = group_[i], gj = group_[j];
  const double dt = spec_.horizon.dt;
  const Vehicle& vi = agents_[i].vehicle;
  const Vehicle& vj = agents_[j].vehicle;
  for (int t = 0; t < T; ++t) {
    const std::size_t a = static_cast<std::size_t>(ki) * T + t, b = static_cast<std::size_t>(kj) * T + t;
    const double sep = box_separation(A.x[a], A.y[a], A.c[a], A.s[a], 0.5 * vi.length, 0.5 * vi.width, B.x[b], B.y[b],
                                      B.c[b], B.s[b], 0.5 * vj.length, 0.5 * vj.width);
    out.min_separation = std::min(out.min_separation, sep);
    if (sep < 0.0) out.feasible = false;
    const double wt = (t == 0 || t == T - 1) ? 0.5 * dt : dt;
    const double dx = B.x[b] - A.x[a], dy = B.y[b] - A.y[a];
    const std::size_t gai = (static_cast<std::size_t>(gi) * A.strategies + ki) * T + t;
    const std::size_t gbi = (static_cast<std::size_t>(gi) * B.strategies + kj) * T + t;
    const double mui = contact_scale(dx, dy, A.shape[gai], B.shape[gbi]);
    out.min_scale = std::min(out.min_scale, mui);
    out.proximity_i = std::max(out.proximity_i, proximity_term(mui, group_zone_[gi].mu_cut));
    out.overlap_i += wt * overlap_term(mui);
    const std::size_t gaj = (static_cast<std::size_t>(gj) * A.strategies + ki) * T + t;
    const std::size_t gbj = (static_cast<std::size_t>(gj) * B.strategies + kj) * T + t;
    const double muj = gi == gj ? mui : contact_scale(dx, dy, A.shape[gaj], B.shape[gbj]);
    out.proximity_j = std::max(out.proximity_j, proximity_term(muj, group_zone_[gj].mu_cut));
    out.overlap_j += wt * overlap_term(muj);
  }
  return out;
}

ProfileReport IntersectionGame::evaluate(const Profile& profile) const noexcept {
  ProfileReport r;
  const int n = num_agents();
  r.num_agents = n;
  r.feasible = true;
  for (int i = 0; i < n; ++i) {
    const int k = profile[i];
    if (k < 0 || k >= num_strategies(i)) {
      r.feasible = false;
      return r;
    }
    r.unary_cost[i] = unary_cost(i, k);
    r.unary[i] = unary_terms(i, k);
    r.constraints[i] = unary_constraints(i, k);
    if (!unary_feasible(i, k)) r.feasible = false;
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const PairTerms pt = pair_terms(i, j, profile[i], profile[j]);
      double ci = 0.0, cj = 0.0;
      // Costs come from the hot-path routine so that reports match the solver to the bit.
      if (!pair_costs(i, j, profile[i], profile[j], &ci, &cj)) r.feasible = false;
      r.interaction_cost[i] += ci;
      r.interaction_cost[j] += cj;
      r.worst_collision = std::max(r.worst_collision, -pt.min_separation);
      if (i == 0) r.min_scale = std::min(r.min_scale, pt.min_scale);
    }
  for (int i = 0; i < n; ++i) r.cost[i] = r.unary_cost[i] + r.interaction_cost[i];
  return r;
}

TrajectoryView IntersectionGame::trajectory(int i, int k) const noexcept {
  const Bank& b = banks_[i];
  const std::size_t o = static_cast<std::size_t>(k) * steps_;
  return {t_.data(), &b.x[o], &b.y[o], &b.yaw[o], &b.v[o], &b.a[o], &b.j_lon[o], &b.kappa[o], &b.a_lat[o],
          &b.j_lat[o], &b.progress[o], &b.offset[o], steps_};
}

Ellipse IntersectionGame::safety_ellipse(int perspective, int i, int k, int step) const noexcept {
  const Bank& b = banks_[i];
  const std::size_t q = static_cast<std::size_t>(k) * steps_ + step;
  const SafetyZone& z = agents_[perspective].zone;
  const Vehicle& car = agents_[i].vehicle;
  return {b.x[q], b.y[q], b.yaw[q], z.semi_long(car, b.v[q]), z.semi_lat(car, b.v[q])};
}

OrientedBox IntersectionGame::footprint(int i, int k, int step) const noexcept {
  const Bank& b = banks_[i];
  const std::size_t q = static_cast<std::size_t>(k) * steps_ + step;
  return {b.x[q], b.y[q], b.yaw[q], 0.5 * agents_[i].vehicle.length, 0.5 * agents_[i].vehicle.width};
}

Profile map_profile(const IntersectionGame& from, const Profile& profile, const IntersectionGame& to) noexcept {
  Profile out{};
  const int n = std::min(from.num_agents(), to.num_agents());
  for (int i = 0; i < n; ++i) {
    const int k = std::clamp(profile[i], 0, from.num_strategies(i) - 1);
    out[i] = to.grid(i).nearest(from.grid(i).strategies[k]);
  }
  return out;
}

std::size_t IntersectionGame::memory_bytes() const noexcept {
  std::size_t bytes = 0;
  for (const Bank& b : banks_) {
    bytes += 13 * b.x.size() * sizeof(double) + b.shape.size() * sizeof(EllipseShape) + b.radius.size() * sizeof(double) +
             b.window_box.size() * sizeof(double) + b.strategies * (sizeof(double) + sizeof(UnaryTerms) +
                                                                    sizeof(UnaryConstraints) + 1);
  }
  for (const auto& v : path_tables_)
    for (const PathTable& t : v) bytes += 10 * t.sigma.size() * sizeof(double);
  return bytes;
}

}  // namespace gnep
