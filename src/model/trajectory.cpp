#include "gnep/model/trajectory.hpp"

#include "sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace gnep {

namespace {

// The jerk hand-back added to a profile whose own initial jerk misses j0 by e (jerk_handback()):
// a kernel e (1 - t/eps)^2 on [0, eps) hands the jerk back to the profile's within eps = tau/12,
// and a slow correction psi(t/tau), psi = w^2 (1-w)^2 (c1 + c2 w), takes back the acceleration
// and speed the kernel added, so that dv = da = dj = 0 from tau on (the moments of kernel and
// correction agree). Its jerk overshoots by ~0.13 e (a quintic blend c w^2 (1-w)^3 / 2: 0.37 e).
struct Handback {
  double dv = 0.0, da = 0.0, dj = 0.0;
};
Handback jerk_handback(double e, double tau, double t) noexcept {
  Handback h;
  if (!(tau > 0.0) || t >= tau || e == 0.0) return h;
  const double eps = tau / 12.0;
  // Kernel: dj = e (1-x)^2, x = t / eps, integrated twice (and its plateau after eps).
  if (t < eps) {
    const double x = t / eps, m = 1.0 - x;
    h.dj = e * m * m;
    h.da = e * eps * x * (1.0 + x * (-1.0 + x / 3.0));
    h.dv = e * eps * eps * x * x * (0.5 + x * (-1.0 / 3.0 + x / 12.0));
  } else {
    h.da = e * eps / 3.0;
    h.dv = e * eps * eps / 4.0 + e * eps / 3.0 * (t - eps);
  }
  // Correction: its integral e eps / 3 and first moment e eps^2 / 12 over [0, tau] are the kernel's.
  const double A = e * eps / (3.0 * tau), B = e * eps * eps / (12.0 * tau * tau);
  const double c2 = 840.0 * (B - 0.5 * A), c1 = 30.0 * A - 0.5 * c2;
  const double p2 = c1, p3 = c2 - 2.0 * c1, p4 = c1 - 2.0 * c2, p5 = c2;  // psi = sum p_n w^n
  const double w = t / tau;
  h.dj -= w * w * (p2 + w * (p3 + w * (p4 + w * p5)));
  h.da -= tau * w * w * w * (p2 / 3.0 + w * (p3 / 4.0 + w * (p4 / 5.0 + w * p5 / 6.0)));
  h.dv -= tau * tau * w * w * w * w * (p2 / 12.0 + w * (p3 / 20.0 + w * (p4 / 30.0 + w * p5 / 42.0)));
  return h;
}

// The profile from (v0, a0); with_jerk: plus the hand-back from j0 to its own initial jerk over
// blend [s] (v and a at t = 0, and everything from t = blend on, are unchanged).
SpeedSample speed_profile(const SpeedParams& p, double v0, double a0, bool with_jerk, double j0, double blend,
                          double t) noexcept {
  SpeedSample out;
  const double T = p.t_reach;
  const double dv = p.v_target - v0;
  double s2_at0 = 0.0;  // d2S/du2 at u = 0
  if (t >= T) {
    out.v = std::max(p.v_target, 0.0);
    if (p.shape == SpeedShape::kQuartic) s2_at0 = 12.0;
  } else {
    const double u = std::max(t, 0.0) / T, m = 1.0 - u;
    double s0, s1, s2;  // S, dS/du, d2S/du2
    if (p.shape == SpeedShape::kQuintic) {
      s0 = smootherstep(u);
      s1 = smootherstep_d1(u);
      s2 = smootherstep_d2(u);
    } else {  // 6u^2 - 8u^3 + 3u^4
      s0 = u * u * (6.0 + u * (3.0 * u - 8.0));
      s1 = 12.0 * u * m * m;
      s2 = 12.0 * m * (1.0 - 3.0 * u);
      s2_at0 = 12.0;
    }
    out.v = v0 + dv * s0 + a0 * T * u * m * m * m;
    out.a = dv * s1 / T + a0 * m * m * (1.0 - 4.0 * u);
    out.j = dv * s2 / (T * T) + a0 * 6.0 * m * (2.0 * u - 1.0) / T;
  }
  if (with_jerk) {
    const double e = j0 - (dv * s2_at0 / (T * T) - 6.0 * a0 / T);  // j0 minus the profile's own initial jerk
    const Handback h = jerk_handback(e, blend, std::max(t, 0.0));
    out.v += h.dv;
    out.a += h.da;
    out.j += h.dj;
  }
  if (out.v <= 0.0) out = SpeedSample{};  // stopped: the vehicle does not reverse
  return out;
}

// The quintic from (v0, a0, j0) to (v_target, 0, 0) at t_reach (a jerk-continuous start: the grid
// built from the handed-over state). With j0 the quartic's (or the smootherstep's) own initial
// jerk it is that profile: the quintic through six conditions is unique.
SpeedSample speed_quintic(const SpeedParams& p, double v0, double a0, double j0, double t) noexcept {
  SpeedSample out;
  const double T = p.t_reach;
  if (t >= T) {
    out.v = std::max(p.v_target, 0.0);
  } else {
    const double tt = std::max(t, 0.0), u = tt / T;
    // v = v0 + a0 t + j0 t^2 / 2 + x3 u^3 + x4 u^4 + x5 u^5, x_n from the three end conditions.
    const double D = p.v_target - v0 - a0 * T - 0.5 * j0 * T * T;  // speed still to gain [m/s]
    const double AT = -(a0 + j0 * T) * T, BT2 = -j0 * T * T;
    const double x3 = 10.0 * D - 4.0 * AT + 0.5 * BT2, x4 = -15.0 * D + 7.0 * AT - BT2, x5 = 6.0 * D - 3.0 * AT + 0.5 * BT2;
    out.v = v0 + a0 * tt + 0.5 * j0 * tt * tt + u * u * u * (x3 + u * (x4 + u * x5));
    out.a = a0 + j0 * tt + u * u * (3.0 * x3 + u * (4.0 * x4 + u * 5.0 * x5)) / T;
    out.j = j0 + u * (6.0 * x3 + u * (12.0 * x4 + u * 20.0 * x5)) / (T * T);
  }
  if (out.v <= 0.0) out = SpeedSample{};
  return out;
}

// A jerk ramp from j0 to j1 over [0, eps), then the shape's own profile from the state there with
// reach time t_reach - eps, j1 chosen as that profile's own initial jerk (linear in j1: solved), so
// the jerk is continuous (the snap steps) and stays within max(|j0|, |j1|) until the shape's.
SpeedSample speed_ramp(const SpeedParams& p, double v0, double a0, double j0, double ramp, double t) noexcept {
  const double T = p.t_reach;
  const double eps = std::min(ramp, 0.5 * T);
  if (!(eps > 0.0)) return speed_profile(p, v0, a0, false, 0.0, 0.0, t);
  const double T2 = T - eps;
  const double alpha = p.shape == SpeedShape::kQuartic ? 12.0 / (T2 * T2) : 0.0, beta = 6.0 / T2;
  const double V0 = v0 + a0 * eps + j0 * eps * eps / 3.0, A0 = a0 + 0.5 * j0 * eps;  // v, a at eps for j1 = 0
  const double j1 = (alpha * (p.v_target - V0) - beta * A0) / (1.0 + alpha * eps * eps / 6.0 + 0.5 * beta * eps);
  if (t >= eps) {
    const SpeedParams rest{p.v_target, T2, p.shape};
    return speed_profile(rest, V0 + eps * eps * j1 / 6.0, A0 + 0.5 * eps * j1, false, 0.0, 0.0, t - eps);
  }
  SpeedSample out;
  const double tt = std::max(t, 0.0), k = (j1 - j0) / eps;  // snap [m/s^4]
  out.j = j0 + k * tt;
  out.a = a0 + j0 * tt + 0.5 * k * tt * tt;
  out.v = v0 + a0 * tt + 0.5 * j0 * tt * tt + k * tt * tt * tt / 6.0;
  if (out.v <= 0.0) out = SpeedSample{};
  return out;
}

}  // namespace

SpeedSample speed_at(const SpeedParams& p, double v0, double a0, double t) noexcept {
  return speed_profile(p, v0, a0, false, 0.0, 0.0, t);
}

SpeedSample speed_at(const SpeedParams& p, double v0, double a0, double j0, double blend, double t) noexcept {
  return speed_profile(p, v0, a0, true, j0, blend, t);
}

SpeedSample speed_from(const SpeedParams& p, double v0, double a0, double j0, double t) noexcept {
  return speed_quintic(p, v0, a0, j0, t);
}

SpeedSample speed_ramped(const SpeedParams& p, double v0, double a0, double j0, double ramp, double t) noexcept {
  return speed_ramp(p, v0, a0, j0, ramp, t);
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

double OffsetCurve::first_knot() const noexcept { return n > 2 ? knot0 : std::numeric_limits<double>::infinity(); }

// Knots too close ahead would force a sharp blend from the lane's heading (every strategy breaking
// the lateral acceleration limit), so without a handed-over heading only knots at least max(5 m,
// 1 s of travel) ahead shape the path. Continuing a last plan (has_heading), the path keeps the
// knots that plan had ahead until each is within kKnotMinGap: dropping one the last plan was
// blending towards would bend its continuation. It returns to 0 over knot_relax after the last.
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
  const bool sized = st.has_heading && a.blend_kappa > 0.0;
  for (int q = 0; q < kPathKnots; ++q) {
    double k = a.knot_s[q];
    const bool use = st.has_heading ? k >= st.first_knot && k > st.s + kKnotMinGap : k > st.s + knot_lead;
    if (!use) continue;
    if (sized && oc.n == 1) {
      // The first blend no shorter than its offset change needs at blend_kappa (the septic step's
      // peak d'' is 7.51 dd / h^2) and blend_time of travel: the knot moves ahead, and a knot so
      // moved past the next one's place gives way to it.
      const double need = std::max({std::sqrt(7.51 * std::fabs(pp.offsets[q] - st.d) / a.blend_kappa),
                                    st.v * a.blend_time, kKnotMinGap});
      k = std::max(k, st.s + need);
      if (q + 1 < kPathKnots && a.knot_s[q + 1] <= k + kKnotMinGap) continue;
    }
    if (oc.n == 1) oc.knot0 = a.knot_s[q];
    oc.s[oc.n] = k;
    oc.d[oc.n] = pp.offsets[q];
    ++oc.n;
  }
  oc.s[oc.n] = oc.s[oc.n - 1] + a.knot_relax;
  oc.d[oc.n] = 0.0;
  ++oc.n;
  return oc;
}

namespace detail {

namespace {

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
                      ReferenceSamples* reference, PathTable* table) noexcept {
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
  ReferenceSamples& rs = *reference;
  double sigma = 0.0, g_prev = 1.0, yaw_prev = 0.0;
  for (int n = 0; n < tb.used; ++n) {
    const double s = st.s + n * step;
    double d, d1, d2;
    oc.eval(s, &d, &d1, &d2);
    if (n >= rs.filled) {  // the reference at s, once per agent and cycle (every path reads the same s)
      const PathPoint at = ref.at(s);
      rs.x[n] = at.x; rs.y[n] = at.y; rs.yaw[n] = at.yaw; rs.kappa[n] = at.kappa; rs.dkappa[n] = at.dkappa;
      rs.sin_yaw[n] = std::sin(at.yaw);
      rs.cos_yaw[n] = std::cos(at.yaw);
      rs.filled = n + 1;
    }
    PathPoint r;
    r.x = rs.x[n]; r.y = rs.y[n]; r.yaw = rs.yaw[n]; r.kappa = rs.kappa[n]; r.dkappa = rs.dkappa[n];
    const double A = 1.0 - r.kappa * d;
    const double g = std::sqrt(A * A + d1 * d1);
    double yaw = r.yaw + std::atan2(d1, A);
    if (n > 0) yaw = yaw_prev + wrap_angle(yaw - yaw_prev);
    yaw_prev = yaw;
    if (n > 0) sigma += 0.5 * (g + g_prev) * step;
    g_prev = g;
    tb.sigma[n] = sigma;
    const Vec2 at_d = r.offset(d, rs.sin_yaw[n], rs.cos_yaw[n]);
    tb.x[n] = at_d.x();
    tb.y[n] = at_d.y();
    tb.yaw[n] = yaw;
    tb.kappa[n] = (A * (r.kappa * A + d2) - d1 * (-r.dkappa * d - 2.0 * r.kappa * d1)) / (g * g * g);
    tb.d[n] = d;
    // Where the heading is the reference's to the bit (a constant offset), so are its cos and sin.
    const bool same_yaw = std::memcmp(&yaw, &r.yaw, sizeof yaw) == 0;
    const double c = same_yaw ? rs.cos_yaw[n] : std::cos(yaw), sn = same_yaw ? rs.sin_yaw[n] : std::sin(yaw);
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
  const AgentSpec& ag = model.agent(i);
  const double blend = ag.jerk_blend;
  auto at = [&](double t) {
    if (!st.has_jerk) return speed_at(sp, st.v, st.a, t);
    switch (ag.jerk_start) {
      case JerkStart::kQuintic: return speed_from(sp, st.v, st.a, st.j, t);
      case JerkStart::kRamp: return speed_ramped(sp, st.v, st.a, st.j, ag.jerk_ramp, t);
      case JerkStart::kHandback: break;
    }
    return speed_at(sp, st.v, st.a, st.j, blend, t);
  };
  double sigma = 0.0;
  for (int t = 0; t < model.num_steps(); ++t) {
    const SpeedSample s = at(t_[t]);
    if (t > 0) {  // Simpson's rule over [t-1, t]
      const double th = t_[t] - 0.5 * dt;
      const double vm = at(th).v;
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
