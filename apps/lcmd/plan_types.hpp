// A planned trajectory in plain storage sized once (the planner and the fallback fill it; the
// publisher copies it into the LCM message). Its points are the library planner's.
#pragma once

#include <gnep/planner/world.hpp>

#include <array>
#include <cstdint>

namespace gnep::lcmd {

inline constexpr int kMaxPlanPoints = gnep::kMaxPlanPoints;
using PlanPoint = gnep::TrajectoryPoint;  // t [s], x, y [m], yaw [rad], v [m/s], a [m/s^2], kappa [1/m], s [m driven]

struct PlanTrajectory {
  std::int8_t type = 0;            // trajectory_t::TYPE_*
  std::int64_t object_id = 0;
  std::int64_t source_utime = 0;   // t = 0 of the points [us]
  std::int64_t source_seq = -1;
  int num_points = 0;
  std::array<PlanPoint, kMaxPlanPoints> points{};
};

}  // namespace gnep::lcmd
