// The daemon's own stop, for inputs it cannot plan on (refused lists, the watchdog): the library's
// jerk-limited minimum-risk stop (gnep::jerk_limited_stop; Autoware's emergency-stop defaults:
// -2.5 m/s^2 reached at -1.5 m/s^3) from the last known ego state, along the ego's lane when known.
#pragma once

#include "plan_types.hpp"

#include <gnep/geometry/reference_path.hpp>

namespace gnep::lcmd {

struct StopProfile {
  double decel = 2.5;   // deceleration magnitude [m/s^2]
  double jerk = 1.5;    // jerk magnitude [m/s^3]
  double dt = 0.1;      // spacing of the published points [s]
};

struct EgoKinematics {
  double x = 0.0, y = 0.0, yaw = 0.0, v = 0.0, a = 0.0;  // [m], [m], [rad], [m/s], [m/s^2]
};

// Writes the stop into out.points / out.num_points (type, ids and times are the caller's). `path`
// may be null; with a path, s0 / d0 are the ego's arc length and lateral offset on it [m].
void make_stop_trajectory(const EgoKinematics& ego, const ReferencePath* path, double s0, double d0,
                          const StopProfile& profile, PlanTrajectory& out) noexcept;

}  // namespace gnep::lcmd
