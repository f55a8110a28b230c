// Step 4, the safety layer (docs/sim.md, "safety check", gives the measurement behind each rule).
// The equilibrium predicts what the human does at the equilibrium; a human may not. Ego's strategy
// must also keep the footprints SafetyOptions::check_margin apart, over check_horizon, from each
// hypothesis on every road user on every route it may drive:
//  (a) it keeps its speed and lane (the feasible grid strategy nearest to that, at any speed);
//  (b) when slower than goes_below and not braking (it may be waiting at its line), while Ego can
//      still stop (at wait_decel) with its front outside the first zone ahead, or wherever Ego is
//      when it is seen starting (accelerating at starting_above or more): it starts at once;
// and (c) Ego's strategy must not come to rest (below rest_speed, decelerating) in a zone or with
// its front less than rest_margin before it. Measured on 1000 runs of case 1 (seeds 1, 100001):
// without a check Ego collided; with (a) alone 0 and 2 collisions (Ego stopped in the zone); (a),
// (c) and (b) for every slow human: 0 and 0 collisions but 249 and 267 runs with a stop; (a), (b),
// (c) as here: 0 and 0 collisions, 7 and 22 runs with a stop. When no strategy passes, the stop
// before the first zone while it still fits (yield_before_zone, SafetyOptions::yield), else the
// widest gap of the strategies not resting in a zone: seeded as the car, case 1 2 -> 0 collisions
// in 1000 draws (draws 525 and 743 had come to rest in the human's path; docs/planner.md).
#include "planner/impl.hpp"

#include "gnep/planner/drivability.hpp"

#include <algorithm>
#include <cmath>

namespace gnep::planner_detail {

namespace {

double max_offset(const Strategy& st) noexcept {
  double amp = 0.0;
  for (double o : st.path.offsets) amp = std::max(amp, std::fabs(o));
  return amp;
}

}  // namespace

int constant_speed_strategy(const GameRef& g, double v) noexcept {
  // The feasible strategy of least error (ties: the lowest index), else 0. Speed error first, then
  // the straightest path, then the longest reach time (the gentlest). Candidates in increasing
  // (error, index) order, so that only they are sampled (a hypothesis game samples on demand).
  const StrategyGrid& grid = g.grid(1);
  auto error = [&](int k) {
    const Strategy& st = grid.strategies[static_cast<std::size_t>(k)];
    return std::fabs(st.speed.v_target - v) + 0.1 * max_offset(st) - 0.001 * st.speed.t_reach;
  };
  double last_err = -1e300;
  int last = -1;
  for (int tries = 0; tries < 8; ++tries) {
    int next = -1;
    double next_err = 1e300;
    for (int k = 0; k < grid.size(); ++k) {
      const double err = error(k);
      const bool after = err > last_err || (err == last_err && k > last);
      if (after && (next < 0 || err < next_err)) {
        next = k;
        next_err = err;
      }
    }
    if (next < 0 || !(next_err < 1e300)) return 0;  // no candidate left: none is feasible
    if (g.unary_feasible(1, next)) return next;  // within the model's limits (e.g. slowed for the turn)
    last = next;
    last_err = next_err;
  }
  // Eight infeasible in a row: the plain scan (each strategy once).
  int best = 0;
  double best_err = 1e300;
  for (int k = 0; k < grid.size(); ++k) {
    if (!g.unary_feasible(1, k)) continue;
    const double err = error(k);
    if (err < best_err) {
      best_err = err;
      best = k;
    }
  }
  return best;
}

int goes_strategy(const GameRef& g, int check_steps) noexcept {
  const int last = check_steps - 1;
  int best = -1;
  double best_progress = -1.0, best_amp = 1e300;
  for (int k = 0; k < g.num_strategies(1); ++k) {
    if (!g.unary_feasible(1, k)) continue;
    const double amp = max_offset(g.grid(1).strategies[static_cast<std::size_t>(k)]);
    const double progress = g.data->progress(1, k, last);  // without sampling the row
    // The straightest path first, then the farthest progress.
    if (amp < best_amp - 1e-9 || (amp < best_amp + 1e-9 && progress > best_progress)) {
      best_amp = amp;
      best_progress = progress;
      best = k;
    }
  }
  return best;
}

void add_hypotheses(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const GameRef& g, int c,
                    const WorldObject& o, double ego_s, double ego_v) noexcept {
  const SafetyOptions& opt = m.spec.safety;
  int k[2] = {constant_speed_strategy(g, o.v), -1};
  const double ego_stop_s = ego_s + ego_v * ego_v / (2.0 * opt.wait_decel);
  // Before the first zone ahead only: once Ego is committed to it, stopping before a later zone
  // (e.g. a right-turner's merge) would stop it inside the first. A road user seen starting
  // (accelerating from slow) is not a hypothesis: it is checked wherever Ego is (three-cars draw
  // 357: Ego crept inside the first zone, the straight car from its right started from its line
  // into Ego's exit, and Ego, checked against its standstill only, went with it).
  const bool starting = o.a >= opt.starting_above;
  if (o.v < opt.goes_below && o.a >= opt.braking_below && (starting || ego_stop_s < w.first_stop_limit)) {
    const int k_go = goes_strategy(g, m.check_steps);
    if (k_go >= 0 && k_go != k[0]) k[1] = k_go;
  }
  for (int kk : k) {
    if (kk < 0 || w.num_hypotheses >= static_cast<int>(w.hypotheses.size())) continue;
    Hypothesis& h = w.hypotheses[static_cast<std::size_t>(w.num_hypotheses)];
    h.candidate = c;
    h.first_box = w.num_hypotheses * m.check_steps;
    for (int t = 0; t < m.check_steps; ++t) w.boxes[static_cast<std::size_t>(h.first_box + t)] = g.footprint(1, kk, t);
    ++w.num_hypotheses;
  }
}

double pair_gap(const GameRef& ego, int k_ego, const GameRef& opp, int k_opp, int check_steps) noexcept {
  double gap = 1e9;
  for (int t = 0; t < check_steps; ++t)
    gap = std::min(gap, box_separation(ego.footprint(0, k_ego, t), opp.footprint(1, k_opp, t)));
  return gap;
}

double players_gap(const Played& played, int k_ego, const int* k_players, int check_steps) noexcept {
  double gap = 1e300;
  for (int p = 0; p < played.n; ++p)
    if (k_players[p] >= 0)
      gap = std::min(gap, pair_gap(played.ego(), k_ego, played.game[static_cast<std::size_t>(p)], k_players[p], check_steps));
  return gap;
}

namespace {
// Smallest footprint gap [m] of the ego's box e at check step t to every hypothesis.
double step_hypotheses_gap(const PlannerWorkspace::Impl& w, const OrientedBox& e, int t) noexcept {
  double gap = 1e300;
  for (int h = 0; h < w.num_hypotheses; ++h)
    gap = std::min(gap, box_separation(e, w.boxes[static_cast<std::size_t>(w.hypotheses[static_cast<std::size_t>(h)].first_box + t)]));
  return gap;
}
}  // namespace

double hypotheses_gap(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const GameRef& g,
                      int k) noexcept {
  double gap = 1e300;
  for (int t = 0; t < m.check_steps; ++t) gap = std::min(gap, step_hypotheses_gap(w, g.footprint(0, k, t), t));
  return gap;
}

bool rests_in_zone(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const GameRef& g, int k,
                   double ego_s) noexcept {
  const SafetyOptions& opt = m.spec.safety;
  const TrajectoryView e = g.trajectory(0, k);
  for (int c = 0; c < w.num_candidates; ++c) {
    const PlannerRoute& route = m.routes[static_cast<std::size_t>(w.candidates[static_cast<std::size_t>(c)].route)];
    // Resting is allowed with the front rest_margin or more before the zone (tracking overshoots).
    const double lo = route.ego_stop_limit - opt.rest_margin, hi = route.ego_zone_end;
    for (int t = 1; t < e.steps; ++t) {
      const double s = ego_s + e.progress[t];
      if (s >= hi) break;  // through the zone
      if (s > lo && e.v[t] < opt.rest_speed && e.a[t] <= 0.0) return true;  // stopping (not starting) there
      // Still in it at the end of the check, slower than crawl_speed: creeping in (a road user
      // waiting at its line takes the ego for a car at rest and goes).
      if (t == m.check_steps - 1 && s > route.ego_stop_limit && e.v[t] < opt.crawl_speed) return true;
    }
  }
  return false;
}

int safety_check(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, const Played& played, int k_ego,
                 const int* k_players, double ego_s, double* gap, bool* passed) noexcept {
  const double margin = m.spec.safety.check_margin;
  const GameRef& g = played.ego();
  *passed = false;
  if (k_ego >= 0) {
    const double hyp = hypotheses_gap(m, w, g, k_ego);
    if (hyp >= margin && !rests_in_zone(m, w, g, k_ego, ego_s)) {
      *gap = hyp;
      *passed = true;
      return k_ego;
    }
  }
  int best = -1, widest = -1;
  bool widest_rests = true;
  double best_cost = 1e300, widest_gap = -1e300, best_gap = 0.0;
  for (int k = 0; k < g.num_strategies(0); ++k) {
    if (!g.unary_feasible(0, k)) continue;  // the ego's: drivable (AgentSpec::drivable_only)
    const double hyp = hypotheses_gap(m, w, g, k);
    // Feasible against every played road user's strategy, and Ego's cost against them all.
    double q = g.unary_cost(0, k);
    bool with_eq = true;
    for (int p = 0; p < played.n && with_eq; ++p) {
      if (k_players[p] < 0) continue;
      double c0 = 0.0, c1 = 0.0;
      with_eq = played.composite.pair_costs(0, p + 1, k, k_players[p], &c0, &c1);
      q += c0;
    }
    const bool rests = rests_in_zone(m, w, g, k, ego_s);
    if (with_eq && hyp >= margin && !rests && q < best_cost) {
      best_cost = q;
      best = k;
      best_gap = hyp;
    }
    // The strategy keeping the widest gap to every prediction (when none passes), of those not
    // coming to rest in a zone first (resting there is what a committed road user hits).
    const double wide = std::min(hyp, players_gap(played, k, k_players, m.check_steps));
    if (wider_choice(rests, wide, widest, widest_rests, widest_gap)) {
      widest_gap = wide;
      widest = k;
      widest_rests = rests;
    }
  }
  *gap = best >= 0 ? best_gap : widest_gap;
  *passed = best >= 0;
  return best >= 0 ? best : widest;
}

double plan_hypotheses_gap(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w,
                           const PlannedTrajectory& plan) noexcept {
  if (plan.num_points < 1) return 1e300;
  const Vehicle& car = m.spec.ego.vehicle;
  double gap = 1e300;
  for (int t = 0; t < m.check_steps; ++t) {
    const TrajectoryPoint& q = plan.points[static_cast<std::size_t>(std::min(t, plan.num_points - 1))];  // at rest after its end
    gap = std::min(gap, step_hypotheses_gap(w, OrientedBox{q.x, q.y, q.yaw, 0.5 * car.length, 0.5 * car.width}, t));
  }
  return gap;
}

bool yield_before_zone(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const EgoPose& ego,
                       bool under_way, PlanResult* r) noexcept {
  const SafetyOptions& opt = m.spec.safety;
  if (!opt.yield || !r->ego_matched) return false;
  const double zone_s = w.first_stop_limit;  // the centre's where the front reaches the first zone [m]
  if (!(zone_s < 1e299) || r->ego_s > zone_s) return false;  // no zone ahead, or the front in it
  // Committed where even the hardest planned stop (d_max at the comfort jerk) ends with the front in it.
  const Vehicle& car = m.spec.ego.vehicle;
  const double jerk = m.spec.plan_margin * car.limits.j_lon_max;
  if (r->ego_s + planned_stop(&m.ego_path, r->ego_s, r->ego_d, ego, car.limits.d_max, jerk, m.spec.horizon.dt, nullptr) > zone_s)
    return false;
  // The front rest_margin before the zone; already nearer (a stop that overshot): where it is.
  const double stop_s = std::max(zone_s - opt.rest_margin, r->ego_s);
  const LineStop st = stop_before(m, w, ego, r->ego_s, r->ego_d, stop_s, StopMode{true, under_way, false}, r);
  if (st == LineStop::kNotYet) return false;  // braking later still stops there: the checked strategy goes on
  r->status = PlanStatus::kYield;
  r->reason = PlanReason::kUnsafe;
  r->checked = true;
  r->safety_gap = plan_hypotheses_gap(m, w, r->ego);
  // Along the lane at the ego's offset: what the next plan continues (ContinuityOptions::heading).
  w.plan_curve = OffsetCurve{};
  w.plan_curve.n = 1;
  w.plan_curve.s[0] = r->ego_s;
  w.plan_curve.d[0] = r->ego_d;
  w.yield_stop = true;
  return true;
}

}  // namespace gnep::planner_detail
