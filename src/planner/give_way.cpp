// Giving way to a road user with the right of way (GiveWayOptions, docs/planner.md "Giving way"):
// the cycle's strategy plan against every such road user, and the stop at the line where the ego
// must wait. Never allocates, throws or prints.
#include "planner/impl.hpp"

#include <algorithm>
#include <cmath>

namespace gnep::planner_detail {

namespace {
constexpr double kPassedBy = 0.5;  // the front this far past the line: committed [m]
constexpr double kNever = 1e300;

// Time [s] at which a plan's driven distance first reaches `distance` [m] (kNever: not within it).
double plan_time_to(const PlannedTrajectory& p, double distance) noexcept {
  if (p.num_points < 1) return kNever;
  if (distance <= 0.0) return p.points[0].t;
  for (int q = 1; q < p.num_points; ++q) {
    const TrajectoryPoint &a = p.points[static_cast<std::size_t>(q - 1)], &b = p.points[static_cast<std::size_t>(q)];
    if (b.s >= distance) return a.t + (b.t - a.t) * (distance - a.s) / std::max(b.s - a.s, 1e-12);
  }
  return kNever;
}

// Time [s] to cover `distance` [m] from speed v [m/s] at acceleration a [m/s^2] (0 for <= 0).
double time_to_cover(double distance, double v, double a) noexcept {
  if (distance <= 0.0) return 0.0;
  if (a <= 0.0) return v > 0.0 ? distance / v : kNever;
  return (std::sqrt(v * v + 2.0 * a * distance) - v) / a;
}

constexpr int kMaxInWay = 16;  // road users not cleared a gap plan is checked against (more: no gap plan)

// The cheapest strategy of the played game's ego that takes the gap before every road user with
// the right of way not cleared yet (its rear past clear_s[u] - ego_s by t_in[u] - clear_margin), feasible against the
// played road users' strategies, keeping the safety layer's margin to every hypothesis and not
// resting in a zone; -1: none. *gap: its hypotheses gap [m].
int gap_strategy(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const EgoChoice& c, double ego_s,
                 const double* t_in, const double* clear_s, int n, double* gap) noexcept {
  const Played& pl = *c.played;
  const GameRef& g = pl.ego();
  int best = -1;
  double best_cost = 1e300;
  for (int k = 0; k < g.num_strategies(0); ++k) {
    if (!g.unary_feasible(0, k)) continue;
    const TrajectoryView tv = g.trajectory(0, k);
    bool takes = true;
    for (int u = 0; u < n && takes; ++u)
      takes = time_to_reach(tv, clear_s[u] - ego_s) + m.spec.give_way.clear_margin <= t_in[u];
    if (!takes) continue;
    double q = g.unary_cost(0, k);
    bool feasible = true;
    for (int p = 0; p < pl.n && feasible; ++p) {
      if (c.k_players[p] < 0) continue;
      double c0 = 0.0, c1 = 0.0;
      feasible = pl.composite.pair_costs(0, p + 1, k, c.k_players[p], &c0, &c1);
      q += c0;
    }
    if (!feasible || q >= best_cost) continue;
    const double hyp = hypotheses_gap(m, w, g, k);
    if (hyp < m.spec.safety.check_margin || rests_in_zone(m, w, g, k, ego_s)) continue;
    best = k;
    best_cost = q;
    *gap = hyp;
  }
  return best;
}

}  // namespace

void give_way(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap,
              const EgoPose& measured, const EgoChoice& choice, PlanResult* r) noexcept {
  const bool was_stopping = w.give_way_stop;
  w.give_way_stop = false;
  if (!m.gives_way || !r->has_ego_plan || !r->ego_matched) return;
  // A cycle without a strategy plan (the last plan re-used, or the fallback stop) while the stop at
  // the line is under way: the stop goes on (the road user may have cleared, but the grid has
  // nothing drivable from the braking yet).
  const bool failed = r->status == PlanStatus::kReused || r->status == PlanStatus::kFallbackStop;
  if (was_stopping && failed) {
    if (stop_before_line(m, w, measured, r->ego_s, r->ego_d, m.line_s, false, true, r) == LineStop::kPlanned) {
      r->status = PlanStatus::kGiveWay;
      r->give_way = GiveWayState::kYield;
      w.give_way_stop = true;
    }
    return;
  }
  if (!continued_plan(r->status)) return;
  const GiveWayOptions& o = m.spec.give_way;
  const double half_ego = 0.5 * m.spec.ego.vehicle.length, half_user = 0.5 * m.spec.human.vehicle.length;
  const double to_line = m.line_s - (r->ego_s + half_ego);  // the front's distance to the line [m]
  const double t_line = plan_time_to(r->ego, to_line);      // the plan's front at the line [s]
  bool in_way = false, gap = false;
  std::int64_t first = -1;
  double user_t_in[kMaxInWay], user_clear[kMaxInWay];  // each not cleared: its arrival [s], the ego's clearing arc length [m]
  int n_users = 0;
  for (int c = 0; c < w.num_candidates; ++c) {
    const Candidate& cand = w.candidates[static_cast<std::size_t>(c)];
    const PlannerRoute& route = m.routes[static_cast<std::size_t>(cand.route)];
    if (route.right_of_way != RightOfWay::kSecond) continue;
    const ConflictZone& z = route.zone;
    const double user_end = route.merge ? std::min(z.b_exit, z.b_enter + o.merge_length) : z.b_exit;
    if (cand.s - half_user >= user_end) continue;  // its rear has left the zone
    const WorldObject& obj = snap.objects[cand.object];
    const double v = std::max(obj.v, 0.0);
    // Its front's earliest arrival at the zone, and when its rear has left it at its speed.
    const double t_in = time_to_cover(z.b_enter - (cand.s + half_user), std::max(v, o.min_speed), std::max(obj.a, 0.0));
    const double t_out = time_to_cover(user_end + half_user - cand.s, v, 0.0);
    // The plan's rear leaves the zone clear_margin before it can arrive: a gap accepted.
    const double t_clear = plan_time_to(r->ego, route.give_way_end - r->ego_s);
    if (n_users < kMaxInWay) {  // a gap plan must take the gap before every one not cleared
      user_t_in[n_users] = t_in;
      user_clear[n_users] = route.give_way_end;
    }
    ++n_users;
    if (t_clear + o.clear_margin <= t_in) {
      gap = true;
      if (first < 0) first = obj.id;
      continue;
    }
    // Else the front stays behind the line until the road user's rear has left the zone (waiting
    // for it already: until it has, not on a plan that would reach the line just after).
    if (!was_stopping && t_line >= t_out) continue;
    if (!in_way) first = obj.id;
    in_way = true;
  }
  r->give_way_to = first;
  if (!in_way) {
    r->give_way = gap ? GiveWayState::kGap : GiveWayState::kNone;
    return;
  }
  if (to_line < -kPassedBy) {
    r->give_way = GiveWayState::kCommitted;
    return;
  }
  // The plan is in the way. A strategy of the game that takes the gap before every road user in
  // the way goes instead (decisively: the game's own may have been a slower one).
  if (choice.played != nullptr && n_users <= kMaxInWay) {
    double hyp = 0.0;
    const int k = gap_strategy(m, w, choice, r->ego_s, user_t_in, user_clear, n_users, &hyp);
    if (k >= 0) {
      const GameRef& g = choice.played->ego();
      write_trajectory(g, 0, k, -1, -1, &r->ego);
      w.plan_curve = ego_curve(g, k, choice.ego);
      r->ego_strategy = k;
      r->status = PlanStatus::kChecked;
      r->checked = true;
      r->safety_gap = hyp;
      r->give_way = GiveWayState::kGapPlan;
      return;
    }
  }
  // Else the stop at the line, from the measured (v, a), once it must begin.
  const LineStop st = stop_before_line(m, w, measured, r->ego_s, r->ego_d, m.line_s, false, was_stopping, r);
  if (st == LineStop::kTooLate) {
    r->give_way = GiveWayState::kCommitted;
    return;
  }
  r->give_way = GiveWayState::kYield;
  if (st == LineStop::kNotYet) return;
  r->status = PlanStatus::kGiveWay;
  r->reason = PlanReason::kNone;
  r->checked = false;
  w.give_way_stop = true;
}

}  // namespace gnep::planner_detail
