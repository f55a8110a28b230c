// One planning cycle, as named steps: (1) map matching, (2) the games' states and the hypotheses,
// (3) the solve, warm-started from the last cycle, (4) the safety layer, (5) the fallback, (6) the
// output. Never allocates, throws or prints.
#include "planner/impl.hpp"

#include "gnep/planner/drivability.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace gnep {

namespace planner_detail {

void write_trajectory(const GameRef& g, int agent, int k, std::int64_t id, int route,
                      PlannedTrajectory* out) noexcept {
  const TrajectoryView tv = g.trajectory(agent, k);
  const int n = std::min(tv.steps, kMaxPlanPoints);
  double s = 0.0;
  for (int q = 0; q < n; ++q) {
    if (q > 0) s += std::hypot(tv.x[q] - tv.x[q - 1], tv.y[q] - tv.y[q - 1]);
    out->points[static_cast<std::size_t>(q)] =
        TrajectoryPoint{tv.t[q], tv.x[q], tv.y[q], tv.yaw[q], tv.v[q], tv.a[q], tv.kappa[q], s};
  }
  out->num_points = n;
  out->object_id = id;
  out->route = route;
  out->strategy = k;
}

// A failed cycle: the last plan while younger than reuse_for (a model failure only), else the
// minimum-risk manoeuvre.
void fail(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const GameRef* g, double now,
          const EgoPose& ego, bool may_reuse, PlanReason why, PlanResult* r) noexcept {
  r->reason = why;
  w.have_warm = false;
  const double age = now - w.last_time;
  if (may_reuse && w.have_last && age >= 0.0 && age <= m.spec.safety.reuse_for + 1e-9) {
    r->ego = w.last;
    for (int q = 0; q < r->ego.num_points; ++q) r->ego.points[static_cast<std::size_t>(q)].t -= age;
    r->has_ego_plan = true;
    r->status = PlanStatus::kReused;
    return;
  }
  minimum_risk(m, w, g, r->ego_s, r->ego_d, ego, r->ego_matched, r);
}

OffsetCurve ego_curve(const GameRef& g, int k, const AgentState& ego) noexcept {
  const StrategyGrid& grid = g.grid(0);
  return offset_curve(g.model->agent(0), grid.paths[static_cast<std::size_t>(grid.path_index[static_cast<std::size_t>(k)])], ego);
}

namespace {

// The time between successive reads of the monotonic clock [ms] (PlanResult::step_ms).
struct Laps {
  Clock::time_point last;
  double lap() noexcept {
    const Clock::time_point now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    return ms;
  }
};

bool finite_ego(const EgoPose& e) noexcept {
  return std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.yaw) && std::isfinite(e.v) && std::isfinite(e.a);
}


// The game's road users (Played::candidate): the distinct road users earliest at a conflict zone
// (each one's smallest time to conflict over its routes), up to PlannerSpec::max_players - 1, most
// urgent first; each on, of its routes, the one whose zone the ego reaches first (its other routes
// are hypotheses of the safety layer, as is every road user not played).
int select_players(const PlannerModel::Impl& m, const PlannerWorkspace::Impl& w, int* out) noexcept {
  const int cap = std::min(m.spec.max_players, kMaxPlayers) - 1;
  int n = 0;
  auto chosen = [&](int object) {
    for (int p = 0; p < n; ++p)
      if (w.candidates[static_cast<std::size_t>(out[p])].object == object) return true;
    return false;
  };
  while (n < cap) {
    int first = -1;
    for (int c = 0; c < w.num_candidates; ++c) {
      const Candidate& cand = w.candidates[static_cast<std::size_t>(c)];
      if (chosen(cand.object)) continue;
      if (first < 0 || cand.ttc < w.candidates[static_cast<std::size_t>(first)].ttc) first = c;
    }
    if (first < 0) break;
    const int object = w.candidates[static_cast<std::size_t>(first)].object;
    int best = first;
    for (int c = 0; c < w.num_candidates; ++c) {
      const Candidate& cand = w.candidates[static_cast<std::size_t>(c)];
      if (cand.object != object) continue;
      const double a = m.routes[static_cast<std::size_t>(cand.route)].zone.a_enter;
      if (a < m.routes[static_cast<std::size_t>(w.candidates[static_cast<std::size_t>(best)].route)].zone.a_enter) best = c;
    }
    out[n++] = best;
  }
  return n;
}

void reset(PlanResult* r) noexcept {
  r->status = PlanStatus::kEstop;
  r->reason = PlanReason::kNone;
  r->solve_status = SolveStatus::kInvalidInput;
  r->solved = false;
  r->order_kept = false;
  r->state_error = Errc::kOk;
  r->j_exact = 0.0;
  r->evaluations = 0;
  r->ego_matched = false;
  r->ego_s = r->ego_d = 0.0;
  r->objects_matched = r->objects_ignored = r->objects_bad = r->objects_over_capacity = r->hypotheses = 0;
  r->opponent_id = -1;
  r->opponent_route = -1;
  r->leader_id = -1;
  r->leader_s = r->leader_gap = r->leader_v = 0.0;
  r->stop_sign = StopSignState::kNone;
  r->stop_line_gap = 0.0;
  r->give_way = GiveWayState::kNone;
  r->give_way_to = -1;
  r->num_players = 0;
  r->players = {};
  r->ego_strategy = r->opponent_strategy = r->equilibrium_strategy = -1;
  r->safety_gap = 0.0;
  r->step_ms = PlanStepTimes{};
  r->checked = false;
  r->safety_passed = false;
  r->has_ego_plan = false;
  r->continued = false;
  r->drivability = Drivability{};
  r->ego.num_points = 0;
  r->num_predictions = 0;
}

// A strategy plan for the ego (kept as the last plan by drivable_gate once it passes).
void publish(PlannerWorkspace::Impl&, double, PlanResult* r) noexcept { r->has_ego_plan = true; }

// The last step: a plan that breaks a vehicle limit (check_drivable) is never published: the last
// published strategy plan while younger than reuse_for (it passed), else the minimum-risk stop if
// it passes, else no plan (ESTOP); reason kUndrivable. A strategy plan that passes becomes the
// last plan.
void drivable_gate(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, double now, const EgoPose& ego,
                   PlanResult* r) noexcept {
  if (!r->has_ego_plan) return;
  r->drivability = check_published(m.spec, r->status, r->ego);
  const PlanStatus st = r->status;
  if (r->drivability.drivable()) {
    if (continued_plan(st)) {
      w.last = r->ego;
      w.last_curve = w.plan_curve;
      w.have_last = true;
      w.last_time = now;
    }
    return;
  }
  r->reason = PlanReason::kUndrivable;
  w.have_warm = false;
  const double age = now - w.last_time;
  if (st != PlanStatus::kReused && w.have_last && age >= 0.0 && age <= m.spec.safety.reuse_for + 1e-9) {
    r->ego = w.last;
    for (int q = 0; q < r->ego.num_points; ++q) r->ego.points[static_cast<std::size_t>(q)].t -= age;
    r->status = PlanStatus::kReused;
    return;
  }
  // Else the minimum-risk stop (jerk-limited, along the lane) when it is drivable; else no plan.
  if (st != PlanStatus::kFallbackStop && r->ego_matched) {
    const Drivability refused = r->drivability;
    minimum_risk(m, w, nullptr, r->ego_s, r->ego_d, ego, true, r);
    const Drivability stop = check_published(m.spec, r->status, r->ego);
    r->drivability = refused;
    if (stop.drivable()) return;
  }
  r->has_ego_plan = false;
  r->ego.num_points = 0;
  r->status = PlanStatus::kEstop;
}

}  // namespace

namespace {
bool is_played(const Played& pl, int c) noexcept {
  for (int p = 0; p < pl.n; ++p)
    if (pl.candidate[static_cast<std::size_t>(p)] == c) return true;
  return false;
}

bool is_played_object(const PlannerWorkspace::Impl& w, const Played& pl, int object) noexcept {
  for (int p = 0; p < pl.n; ++p)
    if (w.candidates[static_cast<std::size_t>(pl.candidate[static_cast<std::size_t>(p)])].object == object) return true;
  return false;
}

// Step 2 for every candidate but the played ones: its route's game from (ego, object), its
// hypotheses, and its prediction when the route is its most relevant one (a played road user's
// prediction is its equilibrium strategy).
void candidate_hypotheses(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap,
                          const AgentState& ego, const Played& pl, PlanResult* r) noexcept {
  for (int c = 0; c < w.num_candidates; ++c) {
    if (is_played(pl, c)) continue;
    const Candidate& cand = w.candidates[static_cast<std::size_t>(c)];
    const WorldObject& o = snap.objects[cand.object];
    const GameRef g{&m.duels[static_cast<std::size_t>(cand.route)], &w.duels[static_cast<std::size_t>(cand.route)]};
    const AgentState st[2] = {ego, AgentState{cand.s, cand.d, o.v, o.a}};
    if (g.set_road_user_states(st, 2) != Errc::kOk) continue;  // off the model's road: no hypothesis
    add_hypotheses(m, w, g, c, o, ego.s, ego.v);
    if (cand.best_of_object && !is_played_object(w, pl, cand.object) &&
        r->num_predictions < static_cast<int>(r->predictions.size()))
      write_trajectory(g, 1, constant_speed_strategy(g, o.v), o.id, cand.route,
                       &r->predictions[static_cast<std::size_t>(r->num_predictions++)]);
  }
}
}  // namespace

}  // namespace planner_detail

namespace planner_detail {
namespace {

// Ego alone (no road user to play): its own optimum in the one-agent game.
void plan_alone(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap,
                const AgentState& ego, PlanResult* r) noexcept {
  const GameRef g{&m.solo, &w.solo};
  r->state_error = g.set_states(&ego, 1);
  if (r->state_error != Errc::kOk) {
    fail(m, w, nullptr, snap.time, snap.ego, true, PlanReason::kModelRefused, r);
    return;
  }
  int k = -1;  // the cheapest strategy within its limits (drivable: AgentSpec::drivable_only)
  for (int q = 0; q < g.num_strategies(0); ++q)
    if (g.unary_feasible(0, q) && (k < 0 || g.unary_cost(0, q) < g.unary_cost(0, k))) k = q;
  if (k < 0) {  // too close to the leader: no reuse of a plan made against its older state
    const PlanReason why = no_strategy_reason(g, w.leader);
    fail(m, w, &g, snap.time, snap.ego, why == PlanReason::kNoEgoStrategy, why, r);
    return;
  }
  w.have_warm = false;
  write_trajectory(g, 0, k, -1, -1, &r->ego);
  w.plan_curve = ego_curve(g, k, ego);
  r->ego_strategy = k;
  r->status = PlanStatus::kEgoAlone;
  r->safety_gap = 1e300;
  publish(w, snap.time, r);
}


// (6) The output: Ego's checked strategy and the played road users' predictions (their
// equilibrium strategies) and order of passage, kept as the warm start.
void output(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap, const Played& pl,
            const AgentState& ego, int k_ego, int k_checked, const int* k_players, PlanStatus status,
            PlanResult* r) noexcept {
  if (k_checked != k_ego && status == PlanStatus::kEquilibrium) status = PlanStatus::kChecked;
  w.warm = Profile{};
  w.warm[0] = k_checked;
  w.warm_n = pl.n;
  w.orders.n = 0;
  for (int p = 0; p < pl.n; ++p) {
    const Candidate& cand = w.candidates[static_cast<std::size_t>(pl.candidate[static_cast<std::size_t>(p)])];
    const WorldObject& o = snap.objects[cand.object];
    const GameRef& g = pl.game[static_cast<std::size_t>(p)];
    w.warm[static_cast<std::size_t>(p + 1)] = k_players[p];
    w.warm_id[static_cast<std::size_t>(p)] = o.id;
    w.warm_route[static_cast<std::size_t>(p)] = cand.route;
    PlayedRoadUser& u = r->players[static_cast<std::size_t>(p)];
    u.strategy = k_players[p];
    u.order = passage_order(m, pl.ego(), k_checked, ego.s, g, cand.route, cand.s, k_players[p]);
    if (u.order != PassageOrder::kUndecided) {
      w.orders.id[static_cast<std::size_t>(w.orders.n)] = o.id;
      w.orders.order[static_cast<std::size_t>(w.orders.n++)] = u.order;
    }
    if (p < static_cast<int>(r->predictions.size()))
      write_trajectory(g, 1, k_players[p], o.id, cand.route, &r->predictions[static_cast<std::size_t>(p)]);
  }
  w.have_warm = true;
  r->status = status;
  r->ego_strategy = k_checked;
  r->equilibrium_strategy = k_ego;
  r->opponent_strategy = k_players[0];
  r->checked = k_checked != k_ego;
  write_trajectory(pl.ego(), 0, k_checked, -1, -1, &r->ego);
  w.plan_curve = ego_curve(pl.ego(), k_checked, ego);
  publish(w, snap.time, r);
}

// Drops predictions slot `slot` (reserved for a played road user, not written yet): the later ones move down.
void drop_prediction(int slot, PlanResult* r) noexcept {
  if (slot >= r->num_predictions) return;
  for (int q = slot + 1; q < r->num_predictions; ++q) r->predictions[static_cast<std::size_t>(q - 1)] = r->predictions[static_cast<std::size_t>(q)];
  --r->num_predictions;
}

// Without an equilibrium (the solve or the safety layer failed after the played game's states):
// each played road user's prediction is its constant-speed hypothesis.
void predict_unsolved(const PlannerWorkspace::Impl& w, const WorldSnapshot& snap, PlanResult* r) noexcept {
  const Played& pl = w.played;
  for (int p = 0; p < r->num_players && p < pl.n && p < static_cast<int>(r->predictions.size()); ++p) {
    const PlayedRoadUser& u = r->players[static_cast<std::size_t>(p)];
    if (u.strategy >= 0) continue;  // its equilibrium strategy was written
    const GameRef& g = pl.game[static_cast<std::size_t>(p)];
    const Candidate& cand = w.candidates[static_cast<std::size_t>(pl.candidate[static_cast<std::size_t>(p)])];
    write_trajectory(g, 1, constant_speed_strategy(g, snap.objects[cand.object].v), u.id, u.route,
                     &r->predictions[static_cast<std::size_t>(p)]);
  }
}

// (2) The played game's states: Ego and each played road user on its route, each road user in its
// own player slot (the first with the ego, sampled on the solver's two threads), and the composite
// game over them. A road user other than the first whose state the model refuses is not played
// (nor predicted: no hypothesis either, as for any candidate the model refuses); false (fallback
// done) if the model refuses the first.
bool game_states(const PlannerModel::Impl& m, PlannerWorkspace::Impl& w, const WorldSnapshot& snap, Played& pl,
                 const AgentState& ego, Laps& laps, PlanResult* r) noexcept {
  const ChunkRunner runner = w.solvers[2]->chunk_runner();
  const Sampling road_user_only[2] = {Sampling::kNone, Sampling::kFull};
  int p = 0;
  while (p < pl.n) {
    const Candidate& cand = w.candidates[static_cast<std::size_t>(pl.candidate[static_cast<std::size_t>(p)])];
    const WorldObject& o = snap.objects[cand.object];
    GameRef& g = pl.game[static_cast<std::size_t>(p)];
    g = GameRef{&m.duels[static_cast<std::size_t>(cand.route)], &w.players[static_cast<std::size_t>(p)]};
    const AgentState st[2] = {ego, AgentState{cand.s, cand.d, o.v, o.a}};
    // The first with the ego, both agents at once on two threads; the others without the ego.
    const Errc e = set_states(*g.model, *g.data, st, 2, p == 0 ? nullptr : road_user_only, &runner);
    if (e == Errc::kOk) {
      ++p;
      continue;
    }
    if (p == 0) {
      r->state_error = e;
      r->step_ms.game_states += laps.lap();
      r->opponent_id = o.id;
      r->opponent_route = cand.route;
      for (int q = pl.n - 1; q >= 0; --q) drop_prediction(q, r);
      pl.n = 0;
      fail(m, w, nullptr, snap.time, snap.ego, true, PlanReason::kModelRefused, r);
      return false;
    }
    for (int q = p + 1; q < pl.n; ++q) pl.candidate[static_cast<std::size_t>(q - 1)] = pl.candidate[static_cast<std::size_t>(q)];
    --pl.n;
    drop_prediction(pl.n, r);  // one reserved slot fewer
  }
  r->step_ms.game_states += laps.lap();
  AgentRef sources[kMaxPlayers];
  sources[0] = AgentRef{pl.ego().model, pl.ego().data, 0};
  r->num_players = pl.n;
  for (int q = 0; q < pl.n; ++q) {
    const Candidate& cand = w.candidates[static_cast<std::size_t>(pl.candidate[static_cast<std::size_t>(q)])];
    const GameRef& g = pl.game[static_cast<std::size_t>(q)];
    sources[q + 1] = AgentRef{g.model, g.data, 1};
    r->players[static_cast<std::size_t>(q)] = PlayedRoadUser{snap.objects[cand.object].id, cand.route, -1, PassageOrder::kUndecided};
    add_hypotheses(m, w, g, pl.candidate[static_cast<std::size_t>(q)], snap.objects[cand.object], ego.s, ego.v);
  }
  r->opponent_id = r->players[0].id;
  r->opponent_route = r->players[0].route;
  r->hypotheses = w.num_hypotheses;
  r->step_ms.hypotheses += laps.lap();
  if (pl.composite.assign(sources, pl.n + 1) != Errc::kOk) {  // the duels share one horizon and zones: not expected
    r->state_error = Errc::kInvalidArgument;
    fail(m, w, nullptr, snap.time, snap.ego, true, PlanReason::kModelRefused, r);
    return false;
  }
  return true;
}

}  // namespace
}  // namespace planner_detail


double memory_horizon(const PlannerSpec& spec) noexcept {
  return std::max(spec.safety.reuse_for, spec.continuity.max_age);
}

void plan(const PlannerModel& model, PlannerWorkspace& workspace, const WorldSnapshot& measured,
          Clock::time_point deadline, PlanResult* r) noexcept {
  using namespace planner_detail;
  const auto t0 = Clock::now();
  Laps laps{t0};
  const PlannerModel::Impl& m = model.impl();
  PlannerWorkspace::Impl& w = *workspace.impl;
  reset(r);
  // A new drive (the first snapshot, the time going back, a gap longer than any memory): the
  // workspace's memory starts over, as a new workspace's (the same snapshots, the same plans).
  const double gap = measured.time - w.last_cycle_time;
  if (!w.have_cycle || !(gap >= 0.0) || gap > memory_horizon(m.spec)) {
    w.cycle = 0;
    w.have_warm = false;
    w.have_last = false;
    w.last_time = -1e300;
    w.orders.n = 0;
    w.stop_done = false;
    w.rest_since = -1.0;
    w.give_way_stop = false;
    w.yield_stop = false;
  }
  w.have_cycle = true;
  w.last_cycle_time = measured.time;
  const bool was_yielding = w.yield_stop;  // the safety layer's stop was under way (yield_before_zone)
  w.yield_stop = false;
  WorldSnapshot snap = measured;
  Handover hand;
  if (snap.ego.known && finite_ego(snap.ego)) {
    hand = handover(m, w, measured);
    snap.ego = hand.ego;
    r->continued = hand.continued;
  }
  w.num_candidates = 0;
  w.num_hypotheses = 0;
  w.leader = LeaderState{};
  const std::uint64_t seed = w.seed * 1000003ULL + w.cycle++;
  EgoChoice choice;  // the played game's, once its equilibrium is out: what giving way may choose from
  auto done = [&] {
    predict_unsolved(w, snap, r);
    give_way(m, w, snap, measured.ego, choice, r);  // the map's right of way on the cycle's plan
    drivable_gate(m, w, snap.time, snap.ego, r);
    r->step_ms.output += laps.lap();
    r->time_ms = std::chrono::duration<double, std::milli>(laps.last - t0).count();
  };

  // (1) Map matching, from the state the last plan hands over (continuity).
  if (!measured.ego.known || !finite_ego(measured.ego)) {
    r->status = PlanStatus::kEstop;
    r->reason = PlanReason::kNoEgoState;
    w.have_warm = false;
    return done();
  }
  r->ego_matched = match_ego(m, snap.ego, &r->ego_s, &r->ego_d);
  if (!r->ego_matched) {
    fail(m, w, nullptr, snap.time, snap.ego, false, PlanReason::kEgoOffRoute, r);
    return done();
  }
  match_objects(m, w, snap, r->ego_s, r);
  w.leader = find_leader(m, snap, r->ego_s, r);  // the car ahead: every ego strategy keeps its gap
  stop_sign_state(m, w, snap.time, r->ego_s, measured.ego.v, r);  // the full stop made yet?
  if (stop_at_line(m, w, measured.ego, r->ego_s, r->ego_d, r)) {  // the stop sign's stop, from the measured (v, a)
    r->step_ms.matching += laps.lap();
    return done();
  }
  Played& pl = w.played;
  pl.n = select_players(m, w, pl.candidate.data());
  w.first_stop_limit = 1e300;
  for (int c = 0; c < w.num_candidates; ++c) {
    const PlannerRoute& route = m.routes[static_cast<std::size_t>(w.candidates[static_cast<std::size_t>(c)].route)];
    w.first_stop_limit = std::min(w.first_stop_limit, route.ego_stop_limit);
  }
  const AgentState ego = [&] {
    AgentState st = ego_state(m, w, hand, r->ego_s, r->ego_d);
    st.leader = w.leader;
    return st;
  }();
  r->step_ms.matching += laps.lap();

  // (2) Game states and hypotheses (slots 0..n-1 of the predictions: the played road users').
  r->num_predictions = std::min(pl.n, static_cast<int>(r->predictions.size()));
  candidate_hypotheses(m, w, snap, ego, pl, r);
  r->step_ms.hypotheses += laps.lap();
  if (pl.n == 0) {
    plan_alone(m, w, snap, ego, r);
    r->step_ms.game_states += laps.lap();
    return done();
  }
  if (!game_states(m, w, snap, pl, ego, laps, r)) return done();

  // (3) The solve, (4) the safety layer, (5) the fallback where either finds nothing, (6) the output.
  int k_ego = -1, k_players[kMaxPlayers - 1] = {-1, -1, -1};
  PlanStatus status = PlanStatus::kEquilibrium;
  if (!has_feasible_strategy(pl.composite, 0)) {  // nothing drivable to play: no game (the last plan, else the fallback)
    const PlanReason why = no_strategy_reason(pl.ego(), w.leader);  // leader-gap: no reuse
    fail(m, w, &pl.ego(), snap.time, snap.ego, why == PlanReason::kNoEgoStrategy, why, r);
    return done();
  }
  const bool solved = solve_game(m, w, snap, pl, ego.s, seed, deadline, &k_ego, k_players, &status, r);
  r->step_ms.solve += laps.lap();
  if (!solved) return done();
  bool passed = false;
  const int k_checked = safety_check(m, w, pl, k_ego, k_players, ego.s, &r->safety_gap, &passed);
  r->step_ms.safety += laps.lap();
  if (k_checked < 0) {
    fail(m, w, &pl.ego(), snap.time, snap.ego, true, PlanReason::kUnsafe, r);
    return done();
  }
  output(m, w, snap, pl, ego, k_ego, k_checked, k_players, status, r);
  r->safety_passed = passed;
  // Nothing passed: the stop before the zone while there is room for it, else the widest gap.
  if (!passed && yield_before_zone(m, w, snap.ego, was_yielding, r)) return done();
  choice = EgoChoice{&pl, k_players, ego};
  done();
}

}  // namespace gnep
