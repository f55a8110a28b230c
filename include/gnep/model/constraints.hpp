// The shared constraints h(s_i, s_j) <= 0 of the GNEP (Sec. III of the paper). Each agent's own
// part is a worst case over its horizon (below); the pairwise part, that the two footprints never
// overlap, is decided by the pair kernel (pair_costs returns false). Units: docs/model.md.
#pragma once

#include "gnep/model/vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

// Unary components of the shared constraints h <= 0 (each a worst case over the horizon).
struct UnaryConstraints {
  double speed = 0.0;      // max v - v_max [m/s]
  double accel = 0.0;      // max a - a_max [m/s^2]
  double decel = 0.0;      // max (-a) - d_max [m/s^2]
  double lat_accel = 0.0;  // max |a_lat| - a_lat_max [m/s^2]
  double road = 0.0;       // max over footprint corners of minus the road margin [m]
  // Only for an agent whose limits are hard (AgentSpec::drivable_only), between consecutive
  // samples as the planner's drivability check measures them:
  double jerk_lon = 0.0;   // max |da/dt| - j_lon_max [m/s^3]
  double jerk_lat = 0.0;   // max |d a_lat/dt| - j_lat_max [m/s^3]
  double steer = 0.0;      // max |kappa| - tan(steer_max) / wheelbase [1/m]
  double steer_rate = 0.0; // max bound on |d atan(wheelbase kappa)/dt| - steer_rate_max [rad/s]
  // Only with a leader (AgentState::leader active): max over the samples of the stopping gap
  // missing behind it, minus what a state already breaking it may still miss (leader_deficit) [m].
  double leader = 0.0;
  double worst() const noexcept {
    return std::max({speed, accel, decel, lat_accel, road, jerk_lon, jerk_lat, steer, steer_rate, leader});
  }
  // Nothing noted yet: every component at -1e9.
  static UnaryConstraints none() noexcept { return {-1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9, -1e9}; }
};

// The leader's predicted arc length and speed at time t [s] from (s, v) at acceleration a <= 0
// (it stops and stays), and the stopping gap an agent at (s_e, v_e) misses behind it (> 0:
// missing) under LeaderState's rule [m].
inline void leader_at(double s, double v, double a, double t, double* s_t, double* v_t) noexcept {
  if (a < 0.0 && v + a * t <= 0.0) {
    *s_t = s + v * v / (-2.0 * a);
    *v_t = 0.0;
    return;
  }
  *s_t = s + v * t + 0.5 * std::min(a, 0.0) * t * t;
  *v_t = v + std::min(a, 0.0) * t;
}
inline double leader_deficit(double s_e, double v_e, double s_l, double v_l, double gap, double response,
                             double own_decel, double leader_decel) noexcept {
  const double ve = std::max(v_e, 0.0), vl = std::max(v_l, 0.0);
  return s_e + ve * response + ve * ve / (2.0 * own_decel) + gap - (s_l + vl * vl / (2.0 * leader_decel));
}

// Folds one sample into the worst case: speed v [m/s], acceleration a [m/s^2], lateral
// acceleration a_lat [m/s^2] and the footprint's road margin [m].
inline void note_sample(UnaryConstraints& c, const VehicleLimits& lim, double v, double a, double a_lat,
                        double road_margin) noexcept {
  c.speed = std::max(c.speed, v - lim.v_max);
  c.accel = std::max(c.accel, a - lim.a_max);
  c.decel = std::max(c.decel, -a - lim.d_max);
  c.lat_accel = std::max(c.lat_accel, std::fabs(a_lat) - lim.a_lat_max);
  c.road = std::max(c.road, -road_margin);
}

// Folds the step from sample (a0, a_lat0, kappa0) to (a1, a_lat1, kappa1), dt [s] apart, into the
// hard-limit components (AgentSpec::drivable_only). The steering rate is bounded from above
// without atan: by the mean value theorem |atan(L k1) - atan(L k0)| <= L |k1 - k0| / (1 + L^2 m^2),
// m = min(|k0|, |k1|) when both have one sign, else 0.
// kappa_max = tan(steer_max) / wheelbase [1/m], computed once by the caller.
inline void note_step(UnaryConstraints& c, const Vehicle& car, double kappa_max, double dt, double a0, double a1,
                      double a_lat0, double a_lat1, double kappa0, double kappa1) noexcept {
  const VehicleLimits& lim = car.limits;
  const double L = car.wheelbase;
  c.jerk_lon = std::max(c.jerk_lon, std::fabs(a1 - a0) / dt - lim.j_lon_max);
  c.jerk_lat = std::max(c.jerk_lat, std::fabs(a_lat1 - a_lat0) / dt - lim.j_lat_max);
  c.steer = std::max(c.steer, std::fabs(kappa1) - kappa_max);
  const double m = kappa0 * kappa1 > 0.0 ? std::min(std::fabs(kappa0), std::fabs(kappa1)) : 0.0;
  c.steer_rate = std::max(c.steer_rate, L * std::fabs(kappa1 - kappa0) / (dt * (1.0 + L * L * m * m)) - lim.steer_rate_max);
}

// A strategy satisfies its own constraints (tolerance 1e-9).
inline bool satisfied(const UnaryConstraints& c) noexcept { return c.worst() <= 1e-9; }

}  // namespace gnep
