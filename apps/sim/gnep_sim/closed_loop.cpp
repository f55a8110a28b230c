#include "gnep_sim/closed_loop.hpp"

#include "gnep_sim/footprint.hpp"
#include "gnep_sim/rule_planners.hpp"
#include "gnep_sim/setup_cache.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace gnep_sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEndAfter = 1.0;  // keep simulating this long after both are done [s]

std::unique_ptr<Planner> make_planner(PlannerKind kind, const SimScenario& sc, const gnep::ReferencePath& ego_path,
                                      const ConflictIntervals& zone, std::uint64_t seed, const RunOptions& opt) {
  const gnep::Vehicle& ve = sc.game.agents[0].vehicle;
  const gnep::Vehicle& vo = sc.game.agents[1].vehicle;
  RuleParams rp;
  rp.dt = sc.game.horizon.dt;
  rp.steps = static_cast<int>(std::lround(sc.game.horizon.duration / rp.dt)) + 1;
  switch (kind) {
    case PlannerKind::kGnep: return std::make_unique<GnepPlanner>(sc, opt.solver, seed, opt.continuity);
    case PlannerKind::kConstantSpeed:
      return std::make_unique<RulePlanner>(RuleKind::kConstantSpeed, rp, ego_path, ve, vo, zone);
    case PlannerKind::kAlwaysYield:
      return std::make_unique<RulePlanner>(RuleKind::kAlwaysYield, rp, ego_path, ve, vo, zone);
    case PlannerKind::kGapAcceptance:
      return std::make_unique<RulePlanner>(RuleKind::kGapAcceptance, rp, ego_path, ve, vo, zone);
  }
  return nullptr;
}

// First time a monotone-ish arc length passes a threshold.
void mark(double* slot, double t, double s, double threshold) {
  if (std::isnan(*slot) && s >= threshold) *slot = t;
}

// The fixed picture of a run: map, both reference paths and the conflict zone seen from each car.
struct World {
  std::shared_ptr<const gnep::GameModel> model;  // the scenario's (cached) model: its intersection
  const gnep::Intersection* inter = nullptr;
  gnep::ReferencePath path_e, path_o;
  ConflictIntervals zone_e, zone_o;
};

World make_world(const SimScenario& sc) {
  World w;
  w.model = cached_model(sc.game);
  w.inter = &w.model->intersection();
  const gnep::AgentSpec& ae = sc.game.agents[0];
  const gnep::AgentSpec& ao = sc.game.agents[1];
  auto pe = w.inter->reference_path(ae.route), po = w.inter->reference_path(ao.route);
  if (!pe || !po) throw std::runtime_error("scenario " + sc.name + ": bad route");
  w.path_e = std::move(pe.value());
  w.path_o = std::move(po.value());
  w.zone_e = conflict_intervals(*w.inter, w.path_e, ae.vehicle, w.path_o, ao.vehicle);
  w.zone_o = swapped(w.zone_e);
  return w;
}

RunMap run_map(const World& w) {
  RunMap m;
  for (const gnep::Vec2& b : w.inter->boundary()) {
    m.boundary_x.push_back(b.x());
    m.boundary_y.push_back(b.y());
  }
  for (double s = 0.0; s <= w.path_e.length(); s += 0.5) {
    const gnep::PathPoint a = w.path_e.at(s), b = w.path_o.at(s);
    m.ego_path_x.push_back(a.x);
    m.ego_path_y.push_back(a.y);
    m.opp_path_x.push_back(b.x);
    m.opp_path_y.push_back(b.y);
  }
  const gnep::PathPoint e0 = w.path_e.at(w.zone_e.self_enter), e1 = w.path_e.at(w.zone_e.self_exit);
  const gnep::PathPoint o0 = w.path_o.at(w.zone_o.self_enter), o1 = w.path_o.at(w.zone_o.self_exit);
  m.ego_zone[0] = e0.x; m.ego_zone[1] = e0.y; m.ego_zone[2] = e1.x; m.ego_zone[3] = e1.y;
  m.opp_zone[0] = o0.x; m.opp_zone[1] = o0.y; m.opp_zone[2] = o1.x; m.opp_zone[3] = o1.y;
  return m;
}

RunSummary initial_summary(const SimScenario& sc, PlannerKind kind, std::uint64_t seed, const RunOptions& opt,
                           const KinematicCar& ego, const KinematicCar& opp) {
  RunSummary sum;
  sum.scenario = sc.name;
  sum.planner = to_string(kind);
  if (kind == PlannerKind::kGnep) sum.solver = opt.solver == GameSolverKind::kPso ? "pso" : "exhaustive";
  sum.seed = seed;
  sum.min_clearance_m = 1e9;
  sum.ego_enter_conflict_s = sum.ego_exit_conflict_s = sum.opp_enter_conflict_s = sum.opp_exit_conflict_s = kNaN;
  sum.ego_completion_s = sum.ego_cross_conflict_point_s = sum.opp_cross_conflict_point_s = kNaN;
  sum.ego_min_speed = ego.state().v;
  sum.opp_min_speed = opp.state().v;
  return sum;
}

// What every integration step measures into the summary.
class Meter {
 public:
  Meter(const SimScenario& sc, const World& w, const KinematicCar& ego)
      : ve_(sc.game.agents[0].vehicle), vo_(sc.game.agents[1].vehicle), zone_e_(w.zone_e), zone_o_(w.zone_o),
        ego_begin_(occupancy_begin(w.zone_e.self_enter, ve_)), ego_end_(occupancy_end(w.zone_e.self_exit, ve_)),
        opp_begin_(occupancy_begin(w.zone_o.self_enter, vo_)), opp_end_(occupancy_end(w.zone_o.self_exit, vo_)),
        ego_goal_(w.path_e.turn_end_s + sc.sim.completion_margin), a_lat_prev_(ego.lateral_accel()),
        steer_prev_(ego.state().steer) {}

  void step(double t, double dt, const KinematicCar& ego, const KinematicCar& opp, const Frenet& fe, const Frenet& fo,
            const FootprintChecker& checker, RunSummary* sum) {
    bool collide = false;
    const double clear = checker.distance(ego.state(), opp.state(), &collide);
    sum->collision = sum->collision || collide;
    sum->min_clearance_m = std::min(sum->min_clearance_m, clear);
    mark(&sum->ego_enter_conflict_s, t, fe.s, ego_begin_);
    mark(&sum->ego_exit_conflict_s, t, fe.s, ego_end_);
    mark(&sum->opp_enter_conflict_s, t, fo.s, opp_begin_);
    mark(&sum->opp_exit_conflict_s, t, fo.s, opp_end_);
    mark(&sum->ego_cross_conflict_point_s, t, fe.s, zone_e_.self_point);
    mark(&sum->opp_cross_conflict_point_s, t, fo.s, zone_o_.self_point);
    const double a_lat = ego.lateral_accel();
    if (std::isnan(sum->ego_completion_s)) {
      sum->ego_max_jerk_long = std::max(sum->ego_max_jerk_long, std::fabs(ego.state().jerk));
      sum->ego_max_jerk_lat = std::max(sum->ego_max_jerk_lat, std::fabs(a_lat - a_lat_prev_) / dt);
      sum->ego_min_speed = std::min(sum->ego_min_speed, ego.state().v);
      sum->ego_max_steer = std::max(sum->ego_max_steer, std::fabs(ego.state().steer));
      sum->ego_max_steer_rate = std::max(sum->ego_max_steer_rate, std::fabs(ego.state().steer - steer_prev_) / dt);
    }
    steer_prev_ = ego.state().steer;
    if (std::isnan(sum->opp_exit_conflict_s)) sum->opp_min_speed = std::min(sum->opp_min_speed, opp.state().v);
    if (fe.s >= ego_begin_ && fe.s < ego_end_) {
      zone_speed_sum_ += ego.state().v;
      ++zone_samples_;
    }
    a_lat_prev_ = a_lat;
    mark(&sum->ego_completion_s, t, fe.s, ego_goal_);
  }

  // Mean Ego speed while it occupied the zone [m/s]; NaN: never there.
  double zone_speed() const { return zone_samples_ > 0 ? zone_speed_sum_ / zone_samples_ : kNaN; }

 private:
  gnep::Vehicle ve_, vo_;
  ConflictIntervals zone_e_, zone_o_;
  double ego_begin_, ego_end_, opp_begin_, opp_end_, ego_goal_;
  double a_lat_prev_, steer_prev_, zone_speed_sum_ = 0.0;
  int zone_samples_ = 0;
};

TraceRow trace_row(double t, const SimScenario& sc, const KinematicCar& ego, const KinematicCar& opp, const Frenet& fe,
                   const Frenet& fo, double clearance, const PlanResult& res, const HumanDriver& human) {
  const gnep::AgentSpec& ae = sc.game.agents[0];
  const gnep::AgentSpec& ao = sc.game.agents[1];
  TraceRow row;
  row.t = t;
  row.ego = ego.state();
  row.opp = opp.state();
  row.ego_f = fe;
  row.opp_f = fo;
  row.ego_zone_a = ae.zone.semi_long(ae.vehicle, row.ego.v);
  row.ego_zone_b = ae.zone.semi_lat(ae.vehicle, row.ego.v);
  row.opp_zone_a = ae.zone.semi_long(ao.vehicle, row.opp.v);
  row.opp_zone_b = ae.zone.semi_lat(ao.vehicle, row.opp.v);
  row.clearance = clearance;
  row.result = res;
  row.human_yielding = human.yielding();
  row.human_offset_target = human.offset_target();
  return row;
}

// Who crossed first, from the enter/exit times.
const char* crossing_order(const RunSummary& sum) {
  const double ee = sum.ego_enter_conflict_s, ex = sum.ego_exit_conflict_s;
  const double oe = sum.opp_enter_conflict_s, ox = sum.opp_exit_conflict_s;
  if (!std::isnan(ox) && (std::isnan(ee) || ox <= ee)) return "opp-first";
  if (!std::isnan(ex) && (std::isnan(oe) || ex <= oe)) return "ego-first";
  if (!std::isnan(ee) && !std::isnan(oe)) return "overlap";
  return "incomplete";
}

}  // namespace

const char* to_string(PlannerKind k) noexcept {
  switch (k) {
    case PlannerKind::kGnep: return "gnep";
    case PlannerKind::kConstantSpeed: return "constant-speed";
    case PlannerKind::kAlwaysYield: return "always-yield";
    case PlannerKind::kGapAcceptance: return "gap-acceptance";
  }
  return "?";
}

bool parse_planner(const std::string& name, PlannerKind* out) noexcept {
  for (PlannerKind k : kAllPlanners)
    if (name == to_string(k)) {
      *out = k;
      return true;
    }
  return false;
}

RunRecord run_closed_loop(const SimScenario& sc, PlannerKind kind, std::uint64_t seed, const RunOptions& opt) {
  if (sc.game.agents.size() != 2) throw std::runtime_error("scenario " + sc.name + ": needs exactly 2 agents");
  const SimSettings& cfg = sc.sim;
  const int substeps = static_cast<int>(std::lround(cfg.plan_period / cfg.sim_dt));
  if (substeps < 1 || std::fabs(substeps * cfg.sim_dt - cfg.plan_period) > 1e-9)
    throw std::runtime_error("sim.plan_period must be a whole multiple of sim.sim_dt");
  const World w = make_world(sc);
  const gnep::AgentSpec& ae = sc.game.agents[0];
  const gnep::AgentSpec& ao = sc.game.agents[1];

  Actuators act;
  KinematicCar ego(ae.vehicle, act), opp(ao.vehicle, act);
  ego.reset(w.path_e, ae.initial.s, ae.initial.d, ae.initial.v);
  opp.reset(w.path_o, ao.initial.s, ao.initial.d, ao.initial.v);
  HumanDriver human(sc.human, w.path_o, ao.vehicle, ae.vehicle, w.zone_o, seed);
  std::unique_ptr<Planner> own = opt.planner != nullptr ? nullptr : make_planner(kind, sc, w.path_e, w.zone_e, seed, opt);
  Planner* planner = opt.planner != nullptr ? opt.planner : own.get();
  PlanFollower follower(w.path_e);
  const FootprintChecker checker(ae.vehicle, ao.vehicle);

  RunRecord rec;
  RunSummary& sum = rec.summary;
  sum = initial_summary(sc, kind, seed, opt, ego, opp);
  if (opt.keep_trace) rec.map = run_map(w);
  Meter meter(sc, w, ego);
  Frenet fe = project_local(w.path_e, ego.state().x, ego.state().y, ego.state().yaw, ae.initial.s);
  Frenet fo = project_local(w.path_o, opp.state().x, opp.state().y, opp.state().yaw, ao.initial.s);
  std::vector<double>& solver_ms = rec.cycle_ms;
  Plan plan;
  double t = 0.0, t_done = kNaN;
  const int cycles = static_cast<int>(std::floor(cfg.duration / cfg.plan_period + 1e-9));
  for (int c = 0; c < cycles; ++c) {
    PlannerInput in{t, ego.state(), opp.state(), fe, fo};
    const PlanResult res = planner->plan(in, &plan);
    solver_ms.push_back(res.solver_ms);
    ++sum.status_counts[res.status];
    if (res.drivable >= 0) {
      ++sum.plans_checked;
      sum.plans_undrivable += res.drivable == 0 ? 1 : 0;
    }
    ++sum.cycles;
    if (opt.keep_snapshots) {  // what the library planner is given (the same conversion)
      RecordedCycle rc;
      gnep::WorldObject o;
      const gnep::WorldSnapshot snap = GnepPlanner::snapshot(in, &o);
      rc.time = snap.time;
      rc.ego = snap.ego;
      rc.objects.assign(snap.objects, snap.objects + snap.num_objects);
      rc.status = res.status;
      rc.ego_strategy = res.ego_strategy;
      rec.snapshots.push_back(std::move(rc));
    }
    if (opt.keep_trace) {
      bool collide_now = false;
      const double clear_now = checker.distance(ego.state(), opp.state(), &collide_now);
      rec.rows.push_back(trace_row(t, sc, ego, opp, fe, fo, clear_now, res, human));
      rec.plans.push_back(plan);
    }
    for (int k = 0; k < substeps; ++k) {
      const double tau = k * cfg.sim_dt;
      const DriverCommand ce = follower.command(plan, tau, fe, ego.state().v);
      const DriverCommand co = human.step(t, fo, opp.state().v, fe.s, ego.state().v, cfg.sim_dt);
      ego.step(ce.accel, ce.kappa, cfg.sim_dt);
      opp.step(co.accel, co.kappa, cfg.sim_dt);
      t += cfg.sim_dt;
      fe = project_local(w.path_e, ego.state().x, ego.state().y, ego.state().yaw, fe.s);
      fo = project_local(w.path_o, opp.state().x, opp.state().y, opp.state().yaw, fo.s);
      meter.step(t, cfg.sim_dt, ego, opp, fe, fo, checker, &sum);
    }
    if (std::isnan(t_done) && !std::isnan(sum.ego_completion_s) && !std::isnan(sum.opp_exit_conflict_s)) t_done = t;
    if (!std::isnan(t_done) && t >= t_done + kEndAfter - 1e-9) break;
  }
  sum.duration_s = t;
  sum.ego_stopped = sum.ego_min_speed < cfg.stop_speed;
  sum.ego_turn_speed = meter.zone_speed();
  sum.order = crossing_order(sum);
  sum.solver_ms = {percentile(solver_ms, 50.0), percentile(solver_ms, 99.0),
                   solver_ms.empty() ? 0.0 : *std::max_element(solver_ms.begin(), solver_ms.end())};
  return rec;
}

}  // namespace gnep_sim
