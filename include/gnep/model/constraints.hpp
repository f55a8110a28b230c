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
  double worst() const noexcept { return std::max({speed, accel, decel, lat_accel, road}); }
  // Nothing noted yet: every component at -1e9.
  static UnaryConstraints none() noexcept { return {-1e9, -1e9, -1e9, -1e9, -1e9}; }
};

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

// A strategy satisfies its own constraints (tolerance 1e-9).
inline bool satisfied(const UnaryConstraints& c) noexcept { return c.worst() <= 1e-9; }

}  // namespace gnep
