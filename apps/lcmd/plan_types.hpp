// A planned trajectory in plain storage sized once (the planner and the fallback fill it; the
// publisher copies it into the LCM message).
#pragma once

#include <array>
#include <cstdint>

namespace gnep::lcmd {

inline constexpr int kMaxPlanPoints = 256;

struct PlanPoint {
  double t = 0.0;                  // [s] from the plan's start
  double x = 0.0, y = 0.0, yaw = 0.0;  // [m], [m], [rad]
  double v = 0.0, a = 0.0;         // [m/s], [m/s^2]
  double kappa = 0.0;              // [1/m]
  double s = 0.0;                  // distance driven from the start [m]
};

struct PlanTrajectory {
  std::int8_t type = 0;            // trajectory_t::TYPE_*
  std::int64_t object_id = 0;
  std::int64_t source_utime = 0;   // t = 0 of the points [us]
  std::int64_t source_seq = -1;
  int num_points = 0;
  std::array<PlanPoint, kMaxPlanPoints> points{};
};

}  // namespace gnep::lcmd
