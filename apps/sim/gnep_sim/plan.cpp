#include "gnep_sim/plan.hpp"

#include <algorithm>
#include <cmath>

namespace gnep_sim {

void Plan::clear() noexcept {
  for (auto* vec : {&t, &x, &y, &yaw, &v, &a, &s, &d, &opp_x, &opp_y, &opp_yaw, &opp_v}) vec->clear();
}

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double q) noexcept {
  const int n = static_cast<int>(xs.size());
  if (n == 0) return 0.0;
  if (q <= xs[0]) return ys[0];
  if (q >= xs[n - 1]) return ys[n - 1];
  const auto it = std::upper_bound(xs.begin(), xs.end(), q);
  const int i = static_cast<int>(it - xs.begin()) - 1;
  const double span = xs[i + 1] - xs[i];
  const double w = span > 0.0 ? (q - xs[i]) / span : 0.0;
  return ys[i] + w * (ys[i + 1] - ys[i]);
}

DriverCommand PlanFollower::command(const Plan& plan, double tau, const Frenet& at, double v) const noexcept {
  DriverCommand cmd;
  const gnep::PathPoint ref = path_->at(at.s);
  if (plan.size() == 0) {  // no plan: brake, keep the lane
    cmd.accel = -3.0;
    cmd.kappa = tracking_curvature(ref, at, 0.0, 0.0, std::max(4.0, 1.2 * v));
    return cmd;
  }
  // Speed: the plan's acceleration now (feedforward) plus a speed feedback with time constant
  // preview_. Each plan starts from the (v, a) the last one commanded (continuity), so the command
  // stays continuous from plan to plan and its rate stays near the plans' own jerk.
  const double v_ahead = interpolate(plan.t, plan.v, tau + preview_);
  cmd.accel = interpolate(plan.t, plan.a, tau) + (interpolate(plan.t, plan.v, tau) - v) / preview_;
  // Braking eases out before rest: |a| <= sqrt(2 j v) reaches a = 0 with v = 0 at jerk j, so the
  // standstill has no brake jerk even when the feedback still asks for deceleration.
  constexpr double kStopJerk = 1.0;  // [m/s^3]
  if (cmd.accel < 0.0) cmd.accel = std::max(cmd.accel, -std::sqrt(2.0 * kStopJerk * std::max(v, 0.0)));
  // Hold at rest once (nearly) there: the speed feedback alone eases the stop out (a -> 0 as
  // v -> 0), so the standstill comes without a brake jerk (|a| <= 0.02 m/s^2 when v reaches 0).
  if (v_ahead < 0.05 && v < 0.02) cmd.accel = std::min(cmd.accel, -0.02);
  // Target offset at the current arc length, from the plan's (s, d) samples (s non-decreasing).
  double d_t = plan.d.back(), slope = 0.0;
  const int n = plan.size();
  for (int k = 0; k + 1 < n; ++k) {
    if (plan.s[k + 1] >= at.s && plan.s[k + 1] > plan.s[k] + 1e-6) {
      const double span = plan.s[k + 1] - plan.s[k];
      const double w = std::clamp((at.s - plan.s[k]) / span, 0.0, 1.0);
      d_t = plan.d[k] + w * (plan.d[k + 1] - plan.d[k]);
      slope = (plan.d[k + 1] - plan.d[k]) / span;
      break;
    }
  }
  cmd.kappa = tracking_curvature(ref, at, d_t, slope, std::max(4.0, 1.2 * v));
  return cmd;
}

}  // namespace gnep_sim
