// Whether a car can drive a plan, sample by sample, within its vehicle limits: a kinematic
// single-track model (road-wheel angle delta = atan(wheelbase * kappa)) over the plan's points,
// derivatives by finite differences between consecutive samples. plan() checks every plan before
// it publishes it (PlanReason::kUndrivable otherwise); gnep-lcmd refuses such a plan too.
#pragma once

#include "gnep/model/trajectory.hpp"
#include "gnep/model/vehicle.hpp"
#include "gnep/planner/world.hpp"

#include <cstdint>

namespace gnep {

// DriveLimit and Drivability: gnep/planner/world.hpp (a PlanResult carries its check).
// Checks points [0, n) of a plan; each limit may be exceeded by `slack` (relative, e.g. 0.01 for
// 1 %) before it counts. Never allocates or throws.
Drivability check_drivable(const TrajectoryPoint* points, int n, const Vehicle& car, double slack = 1e-6) noexcept;
// The first n samples of a game trajectory (what write_trajectory would publish).
Drivability check_drivable(const TrajectoryView& trajectory, int n, const Vehicle& car, double slack = 1e-6) noexcept;
inline Drivability check_drivable(const PlannedTrajectory& plan, const Vehicle& car, double slack = 1e-6) noexcept {
  return check_drivable(plan.points.data(), plan.num_points, car, slack);
}

}  // namespace gnep
