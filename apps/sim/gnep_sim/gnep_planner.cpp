#include "gnep_sim/gnep_planner.hpp"

#include "gnep_sim/setup_cache.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <gnep/solver/solver.hpp>

namespace gnep_sim {

GameSolverKind default_game_solver() noexcept { return GameSolverKind::kPso; }

struct GnepPlanner::LibrarySolver {
  gnep::Solver solver;
};

GnepPlanner::~GnepPlanner() = default;

GnepPlanner::GnepPlanner(const SimScenario& sc, const ConflictIntervals& zone, GameSolverKind kind, std::uint64_t seed)
    : kind_(kind), zone_(zone), ego_vehicle_(sc.game.agents[0].vehicle), seed_(seed), deadline_ms_(sc.sim.deadline_ms) {
  model_ = cached_model(sc.game);
  data_ = model_->create_data();
  // The cached model was built from some earlier run's spec: start from this scenario's states.
  const gnep::AgentState init[2] = {sc.game.agents[0].initial, sc.game.agents[1].initial};
  if (gnep::set_states(*model_, data_, init, 2) != gnep::Errc::kOk)
    throw std::runtime_error("scenario " + sc.name + ": bad initial states");
  // The library's solvers: gnep's PSO, or exhaustive enumeration (every pure GNE of the grid,
  // the one of least total cost returned).
  gnep::SolverOptions opt;
  opt.kind = kind_ == GameSolverKind::kPso ? gnep::SolverKind::kPso : gnep::SolverKind::kExhaustive;
  opt.threads = 1;  // Monte Carlo runs use the cores
  auto s = gnep::Solver::create(*model_, opt);
  if (!s) throw std::runtime_error("solver: " + s.error().message);
  solver_ = std::make_unique<LibrarySolver>(LibrarySolver{std::move(s.value())});
}

namespace {
// Largest lateral offset of a strategy's path [m].
double max_offset(const gnep::Strategy& st) {
  double amp = 0.0;
  for (double o : st.path.offsets) amp = std::max(amp, std::fabs(o));
  return amp;
}

// True when each agent has strategies within its own limits, so that no feasible profile means
// every pair of them collides: a safety problem, answered by braking.
bool interaction_infeasible_impl(const gnep::GameModel& m, const gnep::GameData& g) {
  for (int i = 0; i < m.num_agents(); ++i) {
    bool any = false;
    for (int k = 0; k < m.num_strategies(i) && !any; ++k) any = g.unary_feasible(i, k);
    if (!any) return false;
  }
  return true;
}
}  // namespace

bool GnepPlanner::interaction_infeasible(const gnep::GameData& g) const noexcept {
  return interaction_infeasible_impl(*model_, g);
}

int GnepPlanner::constant_speed_strategy(const gnep::GameData& g, double v) const noexcept {
  const gnep::StrategyGrid& grid = model_->grid(1);
  int best = 0;
  double best_err = 1e300;
  for (int k = 0; k < grid.size(); ++k) {
    if (!g.unary_feasible(1, k)) continue;  // within the model's limits (e.g. slowed for the turn)
    const gnep::Strategy& st = grid.strategies[k];
    const double amp = max_offset(st);
    // Speed error first, then the straightest path, then the longest reach time (the gentlest).
    const double err = std::fabs(st.speed.v_target - v) + 0.1 * amp - 0.001 * st.speed.t_reach;
    if (err < best_err) {
      best_err = err;
      best = k;
    }
  }
  return best;
}

double GnepPlanner::check_gap(const gnep::GameData& g, int k_ego, int k_opp) const noexcept {
  const int steps = std::min(model_->num_steps(), static_cast<int>(std::lround(kCheckHorizon / model_->dt())) + 1);
  double gap = 1e9;
  for (int t = 0; t < steps; ++t)
    gap = std::min(gap, gnep::box_separation(gnep::footprint(*model_, g, 0, k_ego, t), gnep::footprint(*model_, g, 1, k_opp, t)));
  return gap;
}

int GnepPlanner::goes_strategy(const gnep::GameData& g) const noexcept {
  const int last = std::min(model_->num_steps(), static_cast<int>(std::lround(kCheckHorizon / model_->dt())) + 1) - 1;
  int best = -1;
  double best_progress = -1.0, best_amp = 1e300;
  for (int k = 0; k < model_->num_strategies(1); ++k) {
    if (!g.unary_feasible(1, k)) continue;
    const double amp = max_offset(model_->grid(1).strategies[k]);
    const double progress = g.trajectory(1, k).progress[last];
    // The straightest path first, then the farthest progress.
    if (amp < best_amp - 1e-9 || (amp < best_amp + 1e-9 && progress > best_progress)) {
      best_amp = amp;
      best_progress = progress;
      best = k;
    }
  }
  return best;
}

GnepPlanner::Hypotheses GnepPlanner::hypotheses(const gnep::GameData& g, const PlannerInput& in) const noexcept {
  Hypotheses h;
  h.k[h.count++] = constant_speed_strategy(g, in.opp.v);
  // A slow Opp that is not braking may start at any moment (it may be waiting at its line, or
  // creeping up to it): while Ego can still stop with its front outside the zone, it does not
  // enter in front of it. Once it cannot, clearing the zone is safer than stopping in it.
  const double ego_stop_s = in.ego_f.s + in.ego.v * in.ego.v / (2.0 * kWaitDecel);
  const bool braking = in.opp.a < kBrakingBelow;
  if (in.opp.v < kGoesBelow && !braking && ego_stop_s < occupancy_begin(zone_.self_enter, ego_vehicle_)) {
    const int k_go = goes_strategy(g);
    if (k_go >= 0 && k_go != h.k[0]) h.k[h.count++] = k_go;
  }
  return h;
}

bool GnepPlanner::rests_in_zone(const gnep::GameData& g, int k_ego, double ego_s) const noexcept {
  const gnep::TrajectoryView e = g.trajectory(0, k_ego);
  // Resting is allowed with the front kRestMargin or more before the zone (tracking overshoots).
  const double lo = occupancy_begin(zone_.self_enter, ego_vehicle_) - kRestMargin;
  const double hi = occupancy_end(zone_.self_exit, ego_vehicle_);
  for (int t = 1; t < e.steps; ++t) {
    const double s = ego_s + e.progress[t];
    if (s >= hi) return false;  // through the zone
    if (s > lo && e.v[t] < kRestSpeed && e.a[t] <= 0.0) return true;  // stopping (not starting) there
  }
  return false;
}

double GnepPlanner::hypotheses_gap(const gnep::GameData& g, int k_ego, const Hypotheses& opp) const noexcept {
  double gap = 1e300;
  for (int q = 0; q < opp.count; ++q) gap = std::min(gap, check_gap(g, k_ego, opp.k[q]));
  return gap;
}

int GnepPlanner::safety_check(const gnep::GameData& g, int k_ego, int k_opp, const Hypotheses& opp,
                              double ego_s) const noexcept {
  if (hypotheses_gap(g, k_ego, opp) >= kCheckMargin && !rests_in_zone(g, k_ego, ego_s)) return k_ego;
  int best = -1, widest = -1;
  double best_cost = 1e300, widest_gap = -1e300;
  for (int k = 0; k < model_->num_strategies(0); ++k) {
    if (!g.unary_feasible(0, k)) continue;
    const double hyp_gap = hypotheses_gap(g, k, opp);
    double c0 = 0.0, c1 = 0.0;
    const bool with_eq = gnep::pair_costs(*model_, g, 0, 1, k, k_opp, &c0, &c1);
    if (with_eq && hyp_gap >= kCheckMargin && !rests_in_zone(g, k, ego_s)) {
      const double q = g.unary_cost(0, k) + c0;
      if (q < best_cost) {
        best_cost = q;
        best = k;
      }
    }
    // The strategy keeping the widest gap to every prediction (when none passes).
    const double gap = std::min(hyp_gap, check_gap(g, k, k_opp));
    if (gap > widest_gap) {
      widest_gap = gap;
      widest = k;
    }
  }
  return best >= 0 ? best : widest;
}

void GnepPlanner::fill_plan(const gnep::GameData& game, int k_ego, int k_opp, const PlannerInput& in,
                            Plan* plan) const {
  plan->clear();
  const gnep::TrajectoryView e = game.trajectory(0, k_ego);
  const gnep::ReferencePath& path = model_->path(0);
  double s = in.ego_f.s;
  for (int t = 0; t < e.steps; ++t) {
    if (t > 0) s += e.progress[t] - e.progress[t - 1];  // a guess, refined by the projection
    const Frenet f = project_local(path, e.x[t], e.y[t], e.yaw[t], s);
    s = std::max(f.s, t > 0 ? plan->s.back() : f.s);
    plan->t.push_back(e.t[t]);
    plan->x.push_back(e.x[t]);
    plan->y.push_back(e.y[t]);
    plan->yaw.push_back(e.yaw[t]);
    plan->v.push_back(e.v[t]);
    plan->a.push_back(e.a[t]);
    plan->s.push_back(s);
    plan->d.push_back(f.d);
  }
  const gnep::TrajectoryView o = game.trajectory(1, k_opp);
  for (int t = 0; t < o.steps; ++t) {
    plan->opp_x.push_back(o.x[t]);
    plan->opp_y.push_back(o.y[t]);
    plan->opp_yaw.push_back(o.yaw[t]);
    plan->opp_v.push_back(o.v[t]);
  }
}

PlanResult GnepPlanner::plan(const PlannerInput& in, Plan* plan) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  const gnep::AgentState states[2] = {{in.ego_f.s, in.ego_f.d, in.ego.v, in.ego.a},
                                      {in.opp_f.s, in.opp_f.d, in.opp.v, in.opp.a}};
  gnep::GameData& game = data_;
  const gnep::Errc e = gnep::set_states(*model_, game, states, 2);
  bool ok = e == gnep::Errc::kOk;
  int k_ego = -1, k_opp = -1;
  if (!ok) {
    r.status = "bad-state";
  } else {
    gnep::SolveRequest req;
    req.seed = seed_ * 1000003ULL + cycle_;
    if (deadline_ms_ > 0.0)
      req.deadline = gnep::Clock::now() + std::chrono::microseconds(static_cast<long>(deadline_ms_ * 1000.0));
    req.warm_start = have_warm_ && kind_ == GameSolverKind::kPso ? &warm_ : nullptr;
    const gnep::SolveResult s = solver_->solver.solve(*model_, game, req);
    r.status = gnep::to_string(s.status);
    r.j_exact = s.j_exact;
    r.evaluations = s.evaluations;
    ok = s.status == gnep::SolveStatus::kCertified || s.status == gnep::SolveStatus::kApproximate ||
         (s.status == gnep::SolveStatus::kDeadline && std::isfinite(s.j_exact));
    k_ego = s.profile[0];
    k_opp = s.profile[1];
  }
  ++cycle_;
  if (!ok && e == gnep::Errc::kOk && interaction_infeasible(game)) {
    // Every pair collides in the model: take the strategy keeping the widest gap to Opp's
    // constant-speed strategy rather than brake (braking inside the zone is what gets hit).
    const int k_cv = constant_speed_strategy(game, in.opp.v);
    double widest = -1e300;
    for (int k = 0; k < model_->num_strategies(0); ++k) {
      if (!game.unary_feasible(0, k)) continue;
      const double gap = check_gap(game, k, k_cv);
      if (gap > widest) {
        widest = gap;
        k_ego = k;
      }
    }
    if (k_ego >= 0) {
      k_opp = k_cv;
      ok = true;
      r.status = "evade(" + r.status + ")";
    }
  }
  if (ok && k_ego >= 0 && k_opp >= 0) {
    const int k_checked = safety_check(game, k_ego, k_opp, hypotheses(game, in), in.ego_f.s);
    if (k_checked != k_ego) r.status += k_checked < 0 ? "+unsafe" : "+checked";  // "+checked": Ego's strategy changed
    if (k_checked < 0) ok = false;
    k_ego = k_checked;
  }
  if (ok && k_ego >= 0 && k_opp >= 0) {
    warm_ = gnep::Profile{};
    warm_[0] = k_ego;
    warm_[1] = k_opp;
    have_warm_ = true;
    r.ego_strategy = k_ego;
    r.opp_strategy = k_opp;
    fill_plan(game, k_ego, k_opp, in, plan);
    last_ = *plan;
    last_time_ = in.time;
  } else if (!interaction_infeasible(game) && in.time - last_time_ <= kReuseFor + 1e-9 && last_.size() > 0) {
    // A model failure (an agent has no strategy within its own limits): keep the last plan.
    have_warm_ = false;
    *plan = last_;
    const double age = in.time - last_time_;
    for (double& t : plan->t) t -= age;
    r.status = "reuse(" + r.status + ")";
  } else {  // brake on the lane centre
    have_warm_ = false;
    const double decel = 0.75 * model_->agent(0).vehicle.limits.d_max;
    speed_plan(model_->path(0), in.ego_f.s, in.ego.v, model_->num_steps(), model_->dt(),
               [decel](double, double, double) { return -decel; }, plan);
    r.status = "brake(" + r.status + ")";
  }
  r.solver_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace gnep_sim
