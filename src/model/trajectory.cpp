#include "gnep/model/trajectory.hpp"

#include "sampling.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

namespace {

// The profile from (v0, a0); with_jerk: plus c w^2 (1-w)^3 / 2 in w = t / tau, c making the
// initial jerk j0 (v and a at t = 0 and everything from tau on are unchanged).
SpeedSample speed_profile(const SpeedParams& p, double v0, double a0, bool with_jerk, double j0, double blend,
                          double t) noexcept {
  SpeedSample out;
  const double T = p.t_reach;
  if (t >= T) {
    out.v = std::max(p.v_target, 0.0);
    return out;
  }
  const double u = std::max(t, 0.0) / T, m = 1.0 - u, dv = p.v_target - v0;
  double s0, s1, s2, s2_at0;  // S, dS/du, d2S/du2, d2S/du2 at u = 0
  if (p.shape == SpeedShape::kQuintic) {
    s0 = smootherstep(u);
    s1 = smootherstep_d1(u);
    s2 = smootherstep_d2(u);
    s2_at0 = 0.0;
  } else {  // 6u^2 - 8u^3 + 3u^4
    s0 = u * u * (6.0 + u * (3.0 * u - 8.0));
    s1 = 12.0 * u * m * m;
    s2 = 12.0 * m * (1.0 - 3.0 * u);
    s2_at0 = 12.0;
  }
  out.v = v0 + dv * s0 + a0 * T * u * m * m * m;
  out.a = dv * s1 / T + a0 * m * m * (1.0 - 4.0 * u);
  out.j = dv * s2 / (T * T) + a0 * 6.0 * m * (2.0 * u - 1.0) / T;
  const double tau = std::min(blend, T);
  if (with_jerk && tau > 0.0 && t < tau) {
    const double w = std::max(t, 0.0) / tau, n = 1.0 - w;
    const double c = (j0 - dv * s2_at0 / (T * T) + 6.0 * a0 / T) * tau * tau;  // d2v/dw2 wanted minus the profile's, at 0
    out.v += 0.5 * c * w * w * n * n * n;
    out.a += c * w * n * n * (1.0 - 2.5 * w) / tau;
    out.j += c * (1.0 + w * (-9.0 + w * (18.0 - 10.0 * w))) / (tau * tau);
  }
  if (out.v <= 0.0) out = SpeedSample{};  // stopped: the vehicle does not reverse
  return out;
}

}  // namespace

SpeedSample speed_at(const SpeedParams& p, double v0, double a0, double t) noexcept {
  return speed_profile(p, v0, a0, false, 0.0, 0.0, t);
}

SpeedSample speed_at(const SpeedParams& p, double v0, double a0, double j0, double blend, double t) noexcept {
  return speed_profile(p, v0, a0, true, j0, blend, t);
}

void OffsetCurve::eval(double x, double* d0, double* d1, double* d2) const noexcept {
  if (x <= s[0]) {
    *d0 = d[0]; *d1 = x == s[0] ? d1_start : 0.0; *d2 = x == s[0] ? d2_start : 0.0;
    return;
  }
  for (int q = 0; q + 1 < n; ++q) {
    if (x < s[q + 1]) {
      const double h = s[q + 1] - s[q], u = (x - s[q]) / h, dd = d[q + 1] - d[q];
      *d0 = d[q] + dd * septic_step(u);
      *d1 = dd * septic_step_d1(u) / h;
      *d2 = dd * septic_step_d2(u) / (h * h);
      if (q == 0 && (d1_start != 0.0 || d2_start != 0.0)) {
        *d0 += h * d1_start * septic_slope(u) + h * h * d2_start * septic_bend(u);
        *d1 += d1_start * septic_slope_d1(u) + h * d2_start * septic_bend_d1(u);
        *d2 += d1_start * septic_slope_d2(u) / h + d2_start * septic_bend_d2(u);
      }
      return;
    }
  }
  *d0 = d[n - 1]; *d1 = 0.0; *d2 = 0.0;
}

namespace detail {

namespace {

// The offset curve of path p from state st: knots too close ahead would force a sharp lateral
// blend (every strategy breaking the lateral acceleration limit), so only knots at least
// max(5 m, 1 s of travel) ahead shape the path; it returns to 0 over knot_relax after the last.
OffsetCurve offset_curve(const AgentSpec& a, const PathParams& pp, const AgentState& st) noexcept {
  OffsetCurve oc;
  oc.s[0] = st.s;
  oc.d[0] = st.d;
  oc.n = 1;
  if (st.has_heading) {
    oc.d1_start = st.d1;
    oc.d2_start = st.d2;
  }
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
  return oc;
}

// Road margin [m] of a footprint (half length hl, half width hw) at (x, y) with heading (c, s).
double footprint_road_margin(const Intersection& map, double x, double y, double c, double sn, double hl,
                             double hw) noexcept {
  double road = 1e9;
  for (int corner = 0; corner < 4; ++corner) {
    const double sl = (corner & 1) ? hl : -hl, sw = (corner & 2) ? hw : -hw;
    road = std::min(road, map.road_margin(Vec2(x + sl * c - sw * sn, y + sl * sn + sw * c)));
  }
  return road;
}

}  // namespace

void build_path_table(const GameModel& model, int i, int p, const AgentState& st, double need_sigma, double need_ds,
                      PathTable* table) noexcept {
  const AgentSpec& a = model.agent(i);
  const OffsetCurve oc = offset_curve(a, model.grid(i).paths[p], st);
  PathTable& tb = *table;
  const ReferencePath& ref = model.path(i);
  const double step = model.table_step();
  // Only as far as any strategy can drive: speeds never exceed max(v0, v_target) + a0+ t_reach.
  double v_bound = st.v + std::max(st.a, 0.0) * 10.0;
  for (const Strategy& strat : model.grid(i).strategies)
    v_bound = std::max(v_bound, strat.speed.v_target + std::max(st.a, 0.0) * strat.speed.t_reach);
  const double reach = v_bound * model.spec().horizon.duration * 1.05 + 5.0;
  tb.used = std::min(tb.n, static_cast<int>(reach / step) + 3);
  const double hl = 0.5 * a.vehicle.length, hw = 0.5 * a.vehicle.width;
  double sigma = 0.0, g_prev = 1.0, yaw_prev = 0.0;
  for (int n = 0; n < tb.used; ++n) {
    const double s = st.s + n * step;
    double d, d1, d2;
    oc.eval(s, &d, &d1, &d2);
    const PathPoint r = ref.at(s);
    const double A = 1.0 - r.kappa * d;
    const double g = std::sqrt(A * A + d1 * d1);
    double yaw = r.yaw + std::atan2(d1, A);
    if (n > 0) yaw = yaw_prev + wrap_angle(yaw - yaw_prev);
    yaw_prev = yaw;
    if (n > 0) sigma += 0.5 * (g + g_prev) * step;
    g_prev = g;
    tb.sigma[n] = sigma;
    const Vec2 at_d = r.offset(d);
    tb.x[n] = at_d.x();
    tb.y[n] = at_d.y();
    tb.yaw[n] = yaw;
    tb.kappa[n] = (A * (r.kappa * A + d2) - d1 * (-r.dkappa * d - 2.0 * r.kappa * d1)) / (g * g * g);
    tb.d[n] = d;
    const double c = std::cos(yaw), sn = std::sin(yaw);
    tb.c[n] = c;
    tb.s[n] = sn;
    // Past the end of its route the map says nothing: no road constraint there.
    tb.road[n] = s > ref.length() ? 1e9 : footprint_road_margin(model.intersection(), tb.x[n], tb.y[n], c, sn, hl, hw);
    // Far enough: sampling walks to the first point past need_sigma and reads it and its
    // neighbour; the goal's driven distance reads the points around need_ds.
    if (n >= 2 && tb.sigma[n - 2] > need_sigma && (n - 2) * step > need_ds + step) {
      tb.used = n + 1;
      break;
    }
  }
  for (int n = 0; n < tb.used; ++n) {
    const int lo = std::max(n - 1, 0), hi = std::min(n + 1, tb.used - 1);
    const double dsig = tb.sigma[hi] - tb.sigma[lo];
    tb.dkappa[n] = dsig > 0.0 ? (tb.kappa[hi] - tb.kappa[lo]) / dsig : 0.0;
  }
}

void build_speed_table(const GameModel& model, int i, int q, const AgentState& st, SpeedTable* table) noexcept {
  const SpeedParams& sp = model.grid(i).speeds[q];
  SpeedTable& tb = *table;
  const double dt = model.dt();
  const double* t_ = model.times();
  const double blend = model.agent(i).jerk_blend;
  double sigma = 0.0;
  for (int t = 0; t < model.num_steps(); ++t) {
    const SpeedSample s = st.has_jerk ? speed_at(sp, st.v, st.a, st.j, blend, t_[t]) : speed_at(sp, st.v, st.a, t_[t]);
    if (t > 0) {  // Simpson's rule over [t-1, t]
      const double th = t_[t] - 0.5 * dt;
      const double vm = st.has_jerk ? speed_at(sp, st.v, st.a, st.j, blend, th).v : speed_at(sp, st.v, st.a, th).v;
      sigma += dt * (tb.v[t - 1] + 4.0 * vm + s.v) / 6.0;
    }
    tb.v[t] = s.v;
    tb.a[t] = s.a;
    tb.j[t] = s.j;
    tb.progress[t] = sigma;
  }
}

void sample_trajectory(int T, const PathTable& tb, const SpeedTable& spd, int k, TrajectoryBank* bank) noexcept {
  TrajectoryBank& b = *bank;
  const std::size_t base = static_cast<std::size_t>(k) * T;
  int j = 0;  // walking index into the path table
  for (int t = 0; t < T; ++t) {
    const double v = spd.v[t], a = spd.a[t], sigma = spd.progress[t];
    const PathSample p = path_sample(tb, sigma, &j);
    const std::size_t q = base + t;
    b.x[q] = p.x; b.y[q] = p.y; b.yaw[q] = p.yaw; b.c[q] = p.c; b.s[q] = p.s;
    b.v[q] = v; b.a[q] = a; b.j_lon[q] = spd.j[t]; b.kappa[q] = p.kappa;
    b.a_lat[q] = lateral_accel(v, p.kappa);
    b.j_lat[q] = lateral_jerk(v, a, p.kappa, p.dkappa);
    b.progress[q] = sigma; b.offset[q] = p.d;
  }
}

double driven_distance(const PathTable& tb, double ds, double table_step) noexcept {
  const double f = ds / table_step;
  if (f <= 0.0) return 0.0;
  if (f >= tb.used - 1) return tb.sigma[tb.used - 1] + (f - (tb.used - 1)) * table_step;
  const int fi = static_cast<int>(f);
  return tb.sigma[fi] + (f - fi) * (tb.sigma[fi + 1] - tb.sigma[fi]);
}

}  // namespace detail
}  // namespace gnep
