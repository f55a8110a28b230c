#include "fallback.hpp"

#include <algorithm>
#include <cmath>

namespace gnep::lcmd {

void make_stop_trajectory(const EgoKinematics& ego, const ReferencePath* path, double s0, double d0,
                          const StopProfile& profile, PlanTrajectory& out) noexcept {
  const double dmax = std::max(0.1, std::fabs(profile.decel));
  const double jerk = std::max(0.1, std::fabs(profile.jerk));
  const double dt = std::clamp(profile.dt, 0.01, 1.0);
  constexpr int kSub = 20;  // integration substeps per published point
  const double h = dt / kSub;

  double v = std::max(0.0, ego.v);
  double a = std::min(ego.a, 0.0);  // never keep accelerating in a fallback
  if (!std::isfinite(a)) a = 0.0;
  double dist = 0.0;                // driven [m]
  int n = 0;
  int rest_points = 0;
  bool easing_out = false;
  while (n < kMaxPlanPoints) {
    PlanPoint& q = out.points[static_cast<std::size_t>(n)];
    q.t = n * dt;
    q.v = v;
    q.a = a;
    q.s = dist;
    if (path != nullptr) {
      const PathPoint pp = path->at(s0 + dist);
      q.x = pp.x - d0 * std::sin(pp.yaw);
      q.y = pp.y + d0 * std::cos(pp.yaw);
      q.yaw = pp.yaw;
      q.kappa = pp.kappa;
    } else {
      q.x = ego.x + dist * std::cos(ego.yaw);
      q.y = ego.y + dist * std::sin(ego.yaw);
      q.yaw = ego.yaw;
      q.kappa = 0.0;
    }
    ++n;
    if (v <= 0.0 && ++rest_points >= 2) break;  // two points at rest close the plan
    for (int k = 0; k < kSub && v > 0.0; ++k) {
      // Ease out once the speed left equals what ramping a to 0 at jerk j consumes: a^2 / (2 j);
      // at that moment a = -sqrt(2 j v) (a step of at most j h), then a rises at exactly j.
      if (!easing_out && a < 0.0 && v <= a * a / (2.0 * jerk)) {
        easing_out = true;
        a = -std::sqrt(2.0 * jerk * v);
      }
      const double a_next = easing_out ? std::min(0.0, a + jerk * h) : std::max(-dmax, a - jerk * h);
      const double v_next = v + 0.5 * (a + a_next) * h;  // exact for a linear in time
      if (v_next <= 1e-9 || (easing_out && a_next >= 0.0)) {  // at rest within this substep
        dist += 0.5 * v * h;
        v = 0.0;
        a = 0.0;
        break;
      }
      dist += 0.5 * (v + v_next) * h;
      v = v_next;
      a = a_next;
    }
  }
  out.num_points = n;
}

}  // namespace gnep::lcmd
