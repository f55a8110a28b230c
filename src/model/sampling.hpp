// Internal to src/model: the per-cycle sampling steps of set_states, on a model's agent i.
#pragma once

#include "gnep/model/game.hpp"

#include <algorithm>

namespace gnep::detail {

// Path p of agent i, from state st, resampled by reference arc length as far as any strategy can
// drive within the horizon (pose, curvature and its slope, road margin of the footprint) — and no
// further than what is read: driven distance need_sigma [m] and reference arc length need_ds [m]
// ahead (two points past both, so every value read is the one of the full table). ref: agent i's
// reference samples of this cycle (filled further as needed; filled = 0 after a new state).
void build_path_table(const GameModel& model, int i, int p, const AgentState& st, double need_sigma, double need_ds,
                      ReferenceSamples* ref, PathTable* table) noexcept;
// Speed profile q of agent i from state st, at every sample time (v, a, jerk, driven distance).
void build_speed_table(const GameModel& model, int i, int q, const AgentState& st, SpeedTable* table) noexcept;
// The path table at driven distance sigma [m]: pose, curvature and its slope, offset, and the
// footprint's road margin (min of the two points around it) [m]. *j: the walking index (start
// at 0, sigma increasing). Past the table: straight along the last heading, no road limit. The
// one place a strategy's sample is taken from its path table (set_states' unary pass and a row's
// sampling both call it, so the two give the same values).
struct PathSample {
  double x, y, yaw, c, s, kappa, dkappa, d, road;
};
inline PathSample path_sample(const PathTable& tb, double sigma, int* walk) noexcept {
  int j = *walk;
  while (j + 2 < tb.used && tb.sigma[j + 1] <= sigma) ++j;
  *walk = j;
  PathSample p;
  const double span = tb.sigma[j + 1] - tb.sigma[j];
  const double w = span > 0.0 ? (sigma - tb.sigma[j]) / span : 0.0;
  if (w <= 1.0) {
    auto lerp = [&](const std::vector<double>& v) { return v[j] + w * (v[j + 1] - v[j]); };
    p.x = lerp(tb.x); p.y = lerp(tb.y); p.yaw = lerp(tb.yaw); p.c = lerp(tb.c); p.s = lerp(tb.s);
    p.kappa = lerp(tb.kappa); p.dkappa = lerp(tb.dkappa); p.d = lerp(tb.d);
    p.road = std::min(tb.road[j], tb.road[j + 1]);
  } else {  // past the table: straight along the last heading
    const int e = tb.used - 1;
    const double extra = sigma - tb.sigma[e];
    p.yaw = tb.yaw[e]; p.c = tb.c[e]; p.s = tb.s[e];
    p.x = tb.x[e] + extra * p.c;
    p.y = tb.y[e] + extra * p.s;
    p.kappa = 0.0; p.dkappa = 0.0; p.d = tb.d[e];
    p.road = 1e9;  // beyond the table, i.e. beyond the route's end
  }
  return p;
}
inline double lateral_accel(double v, double kappa) noexcept { return v * v * kappa; }  // [m/s^2]
inline double lateral_jerk(double v, double a, double kappa, double dkappa) noexcept {   // d/dt (v^2 kappa) [m/s^3]
  return 2.0 * v * a * kappa + v * v * v * dkappa;
}
// Strategy k's trajectory (path table x speed table, T steps) into row k of bank.
void sample_trajectory(int T, const PathTable& path, const SpeedTable& speed, int k, TrajectoryBank* bank) noexcept;
// Driven distance [m] along a path table at reference arc length ds [m] ahead of its start
// (extended at the reference's rate past the table).
double driven_distance(const PathTable& path, double ds, double table_step) noexcept;

}  // namespace gnep::detail
