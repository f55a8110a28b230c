// Step 5, the fallback: a minimum-risk manoeuvre, the last resort (counted by status and reason).
//  - the ego can still stop with its front FallbackOptions::zone_margin before the nearest conflict
//    zone ahead (comfortably, else at its full braking VehicleLimits::d_max): a jerk-limited stop;
//  - it is inside a zone or can no longer stop before it: the strategy that does not come to rest
//    in any zone with the widest footprint gap to every prediction (never a stop inside the zone:
//    that is what a committed human hits);
//  - no strategy samples (the ego is off its lane, or the game refused its state): a stop.
#include "planner/impl.hpp"

#include "gnep/model/scenarios.hpp"
#include "gnep/planner/drivability.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

namespace {

// Integrates the stop; writes points when out is not null. Returns the distance driven [m].
// from_accel: a positive acceleration ramps down at jerk (a planned stop: continuous in a), else
// it is dropped to 0 at once (the minimum-risk stop never keeps accelerating).
double stop_points(const ReferencePath* path, double s0, double d0, const EgoPose& ego, double decel, double jerk,
                   double dt, TrajectoryPoint* points, int capacity, int* num_points, bool from_accel = false) noexcept {
  const double dmax = std::max(0.1, std::fabs(decel));
  const double j = std::max(0.1, std::fabs(jerk));
  dt = std::clamp(dt, 0.01, 1.0);
  constexpr int kSub = 20;  // integration substeps per point
  const double h = dt / kSub;
  double v = std::max(0.0, ego.v);
  double a = std::isfinite(ego.a) ? (from_accel ? ego.a : std::min(ego.a, 0.0)) : 0.0;
  double dist = 0.0;
  int n = 0, rest_points = 0;
  bool easing_out = false;
  const int cap = points != nullptr ? capacity : kMaxPlanPoints;
  while (n < cap) {
    if (points != nullptr) {
      TrajectoryPoint& q = points[n];
      q.t = n * dt;
      q.v = v;
      q.a = a;
      q.s = dist;
      if (path != nullptr) {
        const PathPoint pp = path->at(s0 + dist);
        const Vec2 at_d = pp.offset(d0);
        q.x = at_d.x();
        q.y = at_d.y();
        q.yaw = pp.yaw;
        q.kappa = pp.kappa;
      } else {
        q.x = ego.x + dist * std::cos(ego.yaw);
        q.y = ego.y + dist * std::sin(ego.yaw);
        q.yaw = ego.yaw;
        q.kappa = 0.0;
      }
    }
    ++n;
    if (v <= 0.0 && ++rest_points >= 2) break;  // two points at rest close the plan
    for (int k = 0; k < kSub && v > 0.0; ++k) {
      // Ease out once the speed left equals what ramping a to 0 at jerk j consumes: a^2 / (2 j).
      if (!easing_out && a < 0.0 && v <= a * a / (2.0 * j)) {
        easing_out = true;
        a = -std::sqrt(2.0 * j * v);
      }
      const double a_next = easing_out ? std::min(0.0, a + j * h) : std::max(-dmax, a - j * h);
      const double v_next = v + 0.5 * (a + a_next) * h;  // exact for a linear in time
      if (v_next <= 1e-9 || (easing_out && a_next >= 0.0)) {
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
  if (num_points != nullptr) *num_points = n;
  return dist;
}

double stop_profile(const ReferencePath* path, double s0, double d0, const EgoPose& ego, double decel, double jerk,
                    double dt, PlannedTrajectory* out) noexcept {
  if (out == nullptr) return stop_points(path, s0, d0, ego, decel, jerk, dt, nullptr, 0, nullptr);
  out->strategy = -1;
  out->object_id = -1;
  out->route = -1;
  return stop_points(path, s0, d0, ego, decel, jerk, dt, out->points.data(), kMaxPlanPoints, &out->num_points);
}

}  // namespace

double jerk_limited_stop(const ReferencePath* path, const EgoPose& ego, double s0, double d0, double decel,
                         double jerk, double dt, TrajectoryPoint* points, int capacity, int* num_points) noexcept {
  return stop_points(path != nullptr && !path->empty() ? path : nullptr, s0, d0, ego, decel, jerk, dt, points,
                     std::max(0, capacity), num_points);
}

namespace planner_detail {

double planned_stop(const ReferencePath* path, double s0, double d0, const EgoPose& ego, double decel, double jerk,
                    double dt, PlannedTrajectory* out) noexcept {
  if (out == nullptr) return stop_points(path, s0, d0, ego, decel, jerk, dt, nullptr, 0, nullptr, true);
  out->strategy = -1;
  out->object_id = -1;
  out->route = -1;
  return stop_points(path, s0, d0, ego, decel, jerk, dt, out->points.data(), kMaxPlanPoints, &out->num_points, true);
}

}  // namespace planner_detail

GridSpec planner_grid(int n) {
  GridSpec g;
  if (n == kValidatedGrid) {
    g.path_amplitudes = {-0.5, 0.0, 0.5};
    g.target_speeds = {0.0, 1.0, 2.0, 3.0, 3.5, 4.0, 5.5, 7.0};
    g.reach_times = {1.5, 3.0, 6.0};
  } else if (n == kPaperExperimentGrid) {
    // The 6 s reach time lets a plan re-made every cycle brake late and gently for the turn.
    g.path_amplitudes = {-0.6, -0.3, 0.0, 0.3, 0.6};
    g.target_speeds = {0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0};
    g.reach_times = {1.0, 2.5, 4.0, 6.0};
  } else {
    g = paper_grid(n);
  }
  return g;
}

AgentSpec human_model(const AgentSpec& base) {
  AgentSpec h = base;
  h.vehicle.limits.a_lat_max = kHumanLatAccel;
  h.vehicle.limits.d_max = kHumanDecel;
  return h;
}

namespace planner_detail {

namespace {
// Within the ego's speed, acceleration, braking and road limits, and drivable within the
// emergency limits (publish_limits): what a clearing manoeuvre may do.
bool emergency_feasible(const PlannerModel::Impl& m, const GameRef& g, int k) noexcept {
  const UnaryConstraints c = g.data->unary_constraints(0, k);
  if (std::max({c.speed, c.accel, c.decel, c.road, c.leader}) > 1e-9) return false;
  const Vehicle car = publish_limits(m.spec, PlanStatus::kFallbackClear);
  return check_drivable(g.trajectory(0, k), kMaxPlanPoints, car, m.spec.drivable_slack).drivable();
}
}  // namespace

void minimum_risk(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const GameRef* g, double ego_s,
                  double ego_d, const EgoPose& ego, bool ego_matched, PlanResult* result) noexcept {
  const FallbackOptions& f = m.spec.fallback;
  const double dt = m.spec.horizon.dt;
  const ReferencePath* path = ego_matched ? &m.ego_path : nullptr;
  result->has_ego_plan = true;
  result->ego_strategy = -1;
  // The nearest zone ahead that a candidate's route makes relevant (none: any stop is before it).
  double limit = 1e300;
  bool inside = false;
  for (int c = 0; c < w.num_candidates; ++c) {
    const PlannerRoute& r = m.routes[static_cast<std::size_t>(w.candidates[static_cast<std::size_t>(c)].route)];
    if (ego_s >= r.ego_zone_end) continue;
    if (ego_s > r.ego_stop_limit) inside = true;
    limit = std::min(limit, r.ego_stop_limit - f.zone_margin);
  }
  // The car ahead (leader.cpp): the stop ends behind where it would stop braking hard, at full
  // braking if need be, never a clearing manoeuvre into it.
  const double behind = ego_matched ? leader_stop_limit(w.leader) : 1e300;
  const bool leader_first = behind < limit;
  limit = std::min(limit, behind);
  const bool have_strategies = g != nullptr && ego_matched;
  if (!inside || !have_strategies || leader_first) {
    const double room = limit - ego_s;
    const double d_hard = std::max(f.decel, m.spec.ego.vehicle.limits.d_max);
    const double j_hard = f.jerk_max;  // beyond the comfort j_lon_max: see emergency_vehicle()
    const bool comfortable = stop_profile(path, ego_s, ego_d, ego, f.decel, f.jerk, dt, nullptr) <= room;
    const bool hard = comfortable || stop_profile(path, ego_s, ego_d, ego, d_hard, j_hard, dt, nullptr) <= room;
    if (hard || !have_strategies || leader_first) {
      if (comfortable) stop_profile(path, ego_s, ego_d, ego, f.decel, f.jerk, dt, &result->ego);
      else stop_profile(path, ego_s, ego_d, ego, d_hard, j_hard, dt, &result->ego);
      result->status = PlanStatus::kFallbackStop;
      return;
    }
  }
  // Clear the zone: no rest in any zone, the widest gap to every prediction (feasible first).
  int best = -1;
  bool best_feasible = false, best_rests = true;
  double best_gap = -1e300;
  for (int k = 0; k < g->num_strategies(0); ++k) {
    const bool feasible = emergency_feasible(m, *g, k);
    const bool rests = rests_in_zone(m, w, *g, k, ego_s);
    const double gap = hypotheses_gap(m, w, *g, k);  // every road user's hypotheses (no equilibrium: the solve failed)
    const bool better = best < 0 || (best_rests && !rests) ||
                        (best_rests == rests && ((!best_feasible && feasible) || (best_feasible == feasible && gap > best_gap)));
    if (better) {
      best = k;
      best_feasible = feasible;
      best_rests = rests;
      best_gap = gap;
    }
  }
  write_trajectory(*g, 0, best, -1, -1, &result->ego);
  result->ego_strategy = best;
  result->safety_gap = best_gap;
  result->status = PlanStatus::kFallbackClear;
}

}  // namespace planner_detail
}  // namespace gnep
