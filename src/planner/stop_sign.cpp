// The stop sign on the ego's arm (StopSignOptions, docs/planner.md "Stop signs"): the ego's memory
// of its full stop, and the planned stop with its front at the line. Never allocates, throws or
// prints.
#include "planner/impl.hpp"

#include <algorithm>
#include <cmath>

namespace gnep::planner_detail {

namespace {
constexpr double kPassedBy = 0.5;  // the front this far past the line without a stop: passed [m]
}

void stop_sign_state(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, double time, double ego_s,
                     double measured_v, PlanResult* r) noexcept {
  if (m.stop_line_s < 0.0) return;  // no stop sign on the ego's arm (or not obeyed): kNone
  const StopSignOptions& o = m.spec.stop_sign;
  const double to_line = m.stop_line_s - (ego_s + 0.5 * m.spec.ego.vehicle.length);  // the front's [m]
  r->stop_line_gap = to_line;
  if (!w.stop_done && to_line < -kPassedBy) {  // past the line without a stop: nothing left to stop at
    w.stop_done = true;
    w.rest_since = -1.0;
  }
  if (!w.stop_done) {
    if (measured_v <= o.rest_speed && to_line <= o.reach) {
      if (w.rest_since < 0.0) w.rest_since = time;
      if (time - w.rest_since >= o.rest_time - 1e-9) w.stop_done = true;
    } else {
      w.rest_since = -1.0;
    }
  }
  r->stop_sign = !w.stop_done          ? StopSignState::kApproaching
                 : w.rest_since >= 0.0 ? StopSignState::kStopped
                                       : StopSignState::kPassed;
}

LineStop stop_before(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const EgoPose& ego, double ego_s,
                     double ego_d, double stop_s, StopMode mode, PlanResult* r) noexcept {
  const StopSignOptions& o = m.spec.stop_sign;
  const double dt = m.spec.horizon.dt;
  const double jerk = m.spec.plan_margin * m.spec.ego.vehicle.limits.j_lon_max;
  const double v = std::max(0.0, ego.v);
  const double to_stop = stop_s - ego_s;
  const double braking = planned_stop(&m.ego_path, ego_s, ego_d, ego, o.decel, jerk, dt, nullptr);
  // Not yet: braking at decel from the next cycle on still ends before the line (a car ahead:
  // kept by the cycle's usual plan, LeaderState).
  if (!mode.under_way && v > o.rest_speed && braking + v * (dt + o.response) < to_stop) return LineStop::kNotYet;
  if (mode.roll_up && v <= o.rest_speed && to_stop > o.reach - o.margin) return LineStop::kNotYet;  // at rest short of the line: roll up to it
  // The stop ends at stop_s, or behind the car ahead where that one would stop first.
  const bool behind_leader = w.leader.active && leader_stop_limit(w.leader) < stop_s;
  const double room = (behind_leader ? leader_stop_limit(w.leader) : stop_s) - ego_s;
  // The stop that ends at the line: the braking (at this jerk) whose distance is the room left,
  // found by bisection within [0.1 decel, d_max]; beyond d_max, the ego's hardest planned stop.
  const double d_max = m.spec.ego.vehicle.limits.d_max;
  double lo = 0.1 * o.decel, hi = d_max;
  const bool in_time = planned_stop(&m.ego_path, ego_s, ego_d, ego, hi, jerk, dt, nullptr) <= room + o.margin;
  if (!in_time && (behind_leader || !mode.late_stop)) return LineStop::kTooLate;  // (a car ahead: its rule decides, leader-gap)
  if (in_time) {
    for (int it = 0; it < 24; ++it) {
      const double mid = 0.5 * (lo + hi);
      (planned_stop(&m.ego_path, ego_s, ego_d, ego, mid, jerk, dt, nullptr) > room ? lo : hi) = mid;
    }
  }
  planned_stop(&m.ego_path, ego_s, ego_d, ego, hi, jerk, dt, &r->ego);
  r->has_ego_plan = true;
  r->ego_strategy = -1;
  r->safety_gap = 1e300;
  return in_time ? LineStop::kPlanned : LineStop::kTooLate;
}

LineStop stop_before_line(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const EgoPose& ego, double ego_s,
                          double ego_d, double line_s, bool late_stop, bool under_way, PlanResult* r) noexcept {
  // Where the ego's centre stops at the latest: the front StopSignOptions::margin before the line [m].
  const double stop_s = line_s - m.spec.stop_sign.margin - 0.5 * m.spec.ego.vehicle.length;
  return stop_before(m, w, ego, ego_s, ego_d, stop_s, StopMode{late_stop, under_way, true}, r);
}

bool stop_at_line(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const EgoPose& ego, double ego_s,
                  double ego_d, PlanResult* r) noexcept {
  if (r->stop_sign != StopSignState::kApproaching) return false;
  const LineStop st = stop_before_line(m, w, ego, ego_s, ego_d, m.stop_line_s, true, false, r);
  if (st == LineStop::kNotYet || (st == LineStop::kTooLate && !r->has_ego_plan)) return false;
  r->status = PlanStatus::kStopSign;
  r->reason = st == LineStop::kPlanned ? PlanReason::kNone : PlanReason::kStopLine;  // too late: it ends past the line
  return true;
}

}  // namespace gnep::planner_detail
