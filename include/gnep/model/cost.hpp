// The cost Q_i of agent i (Sec. III of the paper), split into what depends on its own strategy
// alone (unary) and what each other agent adds (pairwise interaction):
//   Q_i(s) = U_i(s_i) + sum_{j != i} P_i(s_i, s_j),  with P_i >= 0.
// Formulas and units: docs/model.md. The shared constraints h <= 0: gnep/model/constraints.hpp.
// The pair kernel (both agents' P_i over two sampled trajectories): src/model/cost.cpp.
#pragma once

#include "gnep/model/vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

struct CostWeights {
  double proximity = 8.0;    // x max_t phi(mu_t) (minimum distance) [-]
  double overlap = 20.0;     // x sum_t psi(mu_t) dt (overlap severity) [1/s]
  double jerk_lon = 0.05;    // x integral of j_lon^2 dt [s^5/m^2]
  double jerk_lat = 0.05;    // x integral of j_lat^2 dt [s^5/m^2]
  double time = 1.0;         // x completion time of the manoeuvre [1/s]
  double jerk_limit = 10.0;  // x integral of (|j| - j_max)_+^2 dt, both axes [s^5/m^2]
  double offset = 0.5;       // x integral of d^2 dt, lateral offset from the lane centre [1/(m^2 s)]
};

// Proximity of two safety zones with contact scale mu: ((mu_cut - mu) / (mu_cut - 1))_+^2,
// 1 when the zones touch, 0 beyond mu_cut. The pairwise safety term takes its maximum over time.
inline double proximity_term(double mu, double mu_cut) noexcept {
  const double x = (mu_cut - mu) / (mu_cut - 1.0);
  return x > 0.0 ? x * x : 0.0;
}
// Overlap severity of two safety zones: (1 - mu)_+, the fraction by which both zones would have to
// shrink to separate. Integrated over time [s].
inline double overlap_term(double mu) noexcept { return mu < 1.0 ? 1.0 - mu : 0.0; }

// Unary cost terms of one strategy, before weighting.
struct UnaryTerms {
  double jerk_lon = 0.0;    // integral of j_lon^2 dt [m^2/s^5]
  double jerk_lat = 0.0;    // integral of j_lat^2 dt [m^2/s^5]
  double time = 0.0;        // completion time [s] (extrapolated past the horizon)
  double jerk_limit = 0.0;  // integral of squared jerk excess [m^2/s^5]
  double offset = 0.0;      // integral of d^2 dt [m^2 s]
};

// Adds one sample (trapezoidal weight wt [s]) of the jerks [m/s^3] and the lateral offset d [m].
inline void add_sample(UnaryTerms& u, const VehicleLimits& lim, double wt, double j_lon, double j_lat,
                       double d) noexcept {
  u.jerk_lon += wt * j_lon * j_lon;
  u.jerk_lat += wt * j_lat * j_lat;
  const double ex_l = std::max(std::fabs(j_lon) - lim.j_lon_max, 0.0), ex_t = std::max(std::fabs(j_lat) - lim.j_lat_max, 0.0);
  u.jerk_limit += wt * (ex_l * ex_l + ex_t * ex_t);
  u.offset += wt * d * d;
}

// Completion time [s]: when the driven distance `progress` (T samples, dt apart from t = 0)
// reaches goal [m], extrapolated at the final speed v_end (at least 0.5 m/s) past the horizon.
double completion_time(const double* progress, int T, double dt, double v_end, double goal) noexcept;

inline double weighted(const CostWeights& w, const UnaryTerms& u) noexcept {
  return w.jerk_lon * u.jerk_lon + w.jerk_lat * u.jerk_lat + w.time * u.time + w.jerk_limit * u.jerk_limit +
         w.offset * u.offset;
}

// Pairwise terms of two strategies from each agent's perspective, before weighting.
struct PairTerms {
  bool feasible = true;     // footprints never overlap
  double proximity_i = 0.0, overlap_i = 0.0;
  double proximity_j = 0.0, overlap_j = 0.0;
  double min_separation = 1e9;  // smallest footprint separating-axis gap [m] (h_collision = -this)
  double min_scale = 1e9;       // smallest contact scale seen by agent i (of steps not culled)
};

}  // namespace gnep
