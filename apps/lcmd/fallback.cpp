#include "fallback.hpp"

#include <gnep/planner/planner.hpp>

namespace gnep::lcmd {

void make_stop_trajectory(const EgoKinematics& ego, const ReferencePath* path, double s0, double d0,
                          const StopProfile& profile, PlanTrajectory& out) noexcept {
  const EgoPose pose{true, ego.x, ego.y, ego.yaw, ego.v, ego.a};
  jerk_limited_stop(path, pose, s0, d0, profile.decel, profile.jerk, profile.dt, out.points.data(), kMaxPlanPoints,
                    &out.num_points);
}

}  // namespace gnep::lcmd
