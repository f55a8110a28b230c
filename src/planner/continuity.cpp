// Continuity from plan to plan (ContinuityOptions, docs/planner.md): what a plan starts from, the
// last published plan's command or the measurement. Never allocates, throws or prints.
#include "planner/impl.hpp"

#include <algorithm>
#include <cmath>

namespace gnep::planner_detail {

Handover handover(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const WorldSnapshot& snap) noexcept {
  Handover h;
  h.ego = snap.ego;
  const ContinuityOptions& c = m.spec.continuity;
  const double age = snap.time - w.last_time;
  if (!c.enabled || !w.have_last || !(age >= 0.0) || age > c.max_age || w.last.num_points < 2) return h;
  const PlannedTrajectory& p = w.last;
  int q = 0;
  while (q + 2 < p.num_points && p.points[static_cast<std::size_t>(q + 1)].t <= age) ++q;
  const TrajectoryPoint& a = p.points[static_cast<std::size_t>(q)];
  const TrajectoryPoint& b = p.points[static_cast<std::size_t>(q + 1)];
  const double span = b.t - a.t;
  const double f = span > 0.0 ? std::clamp((age - a.t) / span, 0.0, 1.0) : 0.0;
  const double v = a.v + f * (b.v - a.v), acc = a.a + f * (b.a - a.a);
  if (std::fabs(v - h.ego.v) > c.speed_tol || std::fabs(acc - h.ego.a) > c.accel_tol) return h;  // re-anchor
  h.ego.v = std::max(v, 0.0);
  h.ego.a = acc;
  h.continued = true;
  if (!(span > 0.0)) return h;
  // The jerk of a grid strategy's plan, within what a strategy may use (a fallback's emergency
  // jerk or a sampling overshoot would leave no strategy of the grid drivable from the start).
  const double j_bound = m.spec.plan_margin * m.spec.ego.vehicle.limits.j_lon_max;
  h.jerk = c.jerk && p.strategy >= 0;
  h.j = std::clamp((b.a - a.a) / span, -j_bound, j_bound);
  h.heading = c.heading;
  return h;
}

// The ego's game state at (s, d) on its path. With the heading handed over: the last plan's
// offset, its slope d' and curvature d'' at s (its offset curve, so the lateral path continues
// along the lane whatever the along-track error) and the knots it still had ahead. Dropped (the
// measured offset and the lane's own heading, as without continuity) below heading_min_speed
// (at a restart the lane's heading, whatever the car's; the steering catches up at any rate it
// has there), when the measured offset is more than offset_tol or the yaw more than yaw_tol off
// the commanded ones, or when out of the model's range.
AgentState ego_state(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const Handover& h, double s,
                     double d) noexcept {
  AgentState st{s, d, h.ego.v, h.ego.a};
  st.has_jerk = h.jerk;
  st.j = h.jerk ? h.j : 0.0;
  if (!h.heading || h.ego.v < m.spec.continuity.heading_min_speed) return st;
  double d_cmd, d1, d2;
  w.last_curve.eval(s, &d_cmd, &d1, &d2);
  if (std::fabs(d_cmd - d) > m.spec.continuity.offset_tol) return st;  // re-anchor: off the commanded offset
  const PathPoint r = m.ego_path.at(s);
  const double A = 1.0 - r.kappa * d_cmd;
  if (!(A > 0.2)) return st;
  const double yaw_cmd = r.yaw + std::atan2(d1, A);
  if (std::fabs(wrap_angle(yaw_cmd - h.ego.yaw)) > m.spec.continuity.yaw_tol) return st;
  if (std::fabs(d1) <= 0.5 && std::fabs(d2) <= 1.0) {
    st.has_heading = true;
    st.d = d_cmd;
    st.d1 = d1;
    st.d2 = d2;
    st.first_knot = w.last_curve.first_knot();
  }
  return st;
}

}  // namespace gnep::planner_detail
