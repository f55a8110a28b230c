#include "gnep_sim/closed_loop.hpp"

#include "gnep_sim/footprint.hpp"
#include "gnep_sim/rule_planners.hpp"
#include "gnep_sim/traffic.hpp"
#include "gnep_sim/traffic_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace gnep_sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEndAfter = 1.0;  // keep simulating this long after every car is done [s]

std::unique_ptr<Planner> make_planner(PlannerKind kind, const SimScenario& sc, const Traffic& w, std::uint64_t seed,
                                      const RunOptions& opt) {
  const gnep::Vehicle& ve = sc.game.agents[0].vehicle;
  RuleParams rp;
  rp.dt = sc.game.horizon.dt;
  rp.steps = static_cast<int>(std::lround(sc.game.horizon.duration / rp.dt)) + 1;
  std::vector<RuleOther> others;
  for (int j = 1; j < w.cars(); ++j)
    others.push_back(RuleOther{sc.game.agents[static_cast<std::size_t>(j)].vehicle, w.zone[0][j], w.from_right(0, j)});
  auto rule = [&](RuleKind k) { return std::make_unique<RulePlanner>(k, rp, w.paths[0], ve, others); };
  switch (kind) {
    case PlannerKind::kGnep:
      return std::make_unique<GnepPlanner>(sc, opt.solver, gnep::drive_seed(opt.seeding, seed), opt.continuity,
                                           opt.keep_order);
    case PlannerKind::kConstantSpeed: return rule(RuleKind::kConstantSpeed);
    case PlannerKind::kAlwaysYield: return rule(RuleKind::kAlwaysYield);
    case PlannerKind::kGapAcceptance: return rule(RuleKind::kGapAcceptance);
    case PlannerKind::kRightBeforeLeft: return rule(RuleKind::kRightBeforeLeft);
  }
  return nullptr;
}

// First time a monotone-ish arc length passes a threshold.
void mark(double* slot, double t, double s, double threshold) {
  if (std::isnan(*slot) && s >= threshold) *slot = t;
}

RunMap run_map(const Traffic& w) {
  RunMap m;
  for (const gnep::Vec2& b : w.inter->boundary()) {
    m.boundary_x.push_back(b.x());
    m.boundary_y.push_back(b.y());
  }
  for (const gnep::ReferencePath& path : w.paths) {
    m.path_x.emplace_back();
    m.path_y.emplace_back();
    for (double s = 0.0; s <= path.length(); s += 0.5) {
      const gnep::PathPoint a = path.at(s);
      m.path_x.back().push_back(a.x);
      m.path_y.back().push_back(a.y);
    }
  }
  const ConflictIntervals& ze = w.zone[0][1];
  const ConflictIntervals& zo = w.zone[1][0];
  const gnep::PathPoint e0 = w.paths[0].at(ze.self_enter), e1 = w.paths[0].at(ze.self_exit);
  const gnep::PathPoint o0 = w.paths[1].at(zo.self_enter), o1 = w.paths[1].at(zo.self_exit);
  m.ego_zone[0] = e0.x; m.ego_zone[1] = e0.y; m.ego_zone[2] = e1.x; m.ego_zone[3] = e1.y;
  m.opp_zone[0] = o0.x; m.opp_zone[1] = o0.y; m.opp_zone[2] = o1.x; m.opp_zone[3] = o1.y;
  return m;
}

RunSummary initial_summary(const SimScenario& sc, PlannerKind kind, std::uint64_t seed, const RunOptions& opt,
                           const std::vector<KinematicCar>& cars) {
  RunSummary sum;
  sum.scenario = sc.name;
  sum.planner = to_string(kind);
  if (kind == PlannerKind::kGnep) sum.solver = opt.solver == GameSolverKind::kPso ? "pso" : "exhaustive";
  sum.seed = seed;
  sum.cars = sc.cars();
  sum.min_clearance_m = 1e9;
  sum.ego_enter_conflict_s = sum.ego_exit_conflict_s = sum.opp_enter_conflict_s = sum.opp_exit_conflict_s = kNaN;
  sum.ego_completion_s = sum.ego_cross_conflict_point_s = sum.opp_cross_conflict_point_s = kNaN;
  sum.completion_s.assign(cars.size(), kNaN);
  sum.ego_min_speed = cars[0].state().v;
  sum.opp_min_speed = cars[1].state().v;
  return sum;
}

// The footprints of every pair of cars (gnep_sim::PairChecker, FCL boxes) into the summary.
class PairMeter {
 public:
  explicit PairMeter(const SimScenario& sc) : checker_(vehicles_of(sc)), states_(static_cast<std::size_t>(sc.cars())) {}
  // Updates the summary's collision, pairs and clearance from this step's states.
  void step(const std::vector<KinematicCar>& cars, RunSummary* sum) {
    const double clear = checker_.step(states(cars), [sum](int i, int j) {
      sum->collision = true;
      const std::string name = std::to_string(i) + "-" + std::to_string(j);
      if (std::find(sum->collision_pairs.begin(), sum->collision_pairs.end(), name) == sum->collision_pairs.end())
        sum->collision_pairs.push_back(name);
    });
    sum->min_clearance_m = std::min(sum->min_clearance_m, clear);
  }
  // Smallest footprint distance of Ego to another car [m].
  double ego_clearance(const std::vector<KinematicCar>& cars) { return checker_.ego_clearance(states(cars)); }

 private:
  static std::vector<gnep::Vehicle> vehicles_of(const SimScenario& sc) {
    std::vector<gnep::Vehicle> v;
    for (const gnep::AgentSpec& a : sc.game.agents) v.push_back(a.vehicle);
    return v;
  }
  const CarState* states(const std::vector<KinematicCar>& cars) {
    for (std::size_t i = 0; i < cars.size(); ++i) states_[i] = cars[i].state();
    return states_.data();
  }
  PairChecker checker_;
  std::vector<CarState> states_;
};

// What every integration step measures of Ego and Opp (agent 1) into the summary.
class Meter {
 public:
  Meter(const SimScenario& sc, const Traffic& w, const KinematicCar& ego)
      : ve_(sc.game.agents[0].vehicle), vo_(sc.game.agents[1].vehicle), zone_e_(w.zone[0][1]), zone_o_(w.zone[1][0]),
        ego_begin_(occupancy_begin(zone_e_.self_enter, ve_)), ego_end_(occupancy_end(zone_e_.self_exit, ve_)),
        opp_begin_(occupancy_begin(zone_o_.self_enter, vo_)), opp_end_(occupancy_end(zone_o_.self_exit, vo_)),
        ego_goal_(w.paths[0].turn_end_s + sc.sim.completion_margin), a_lat_prev_(ego.lateral_accel()),
        steer_prev_(ego.state().steer) {}

  void step(double t, double dt, const KinematicCar& ego, const KinematicCar& opp, const Frenet& fe, const Frenet& fo,
            RunSummary* sum) {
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

TraceRow trace_row(double t, const SimScenario& sc, const std::vector<KinematicCar>& cars,
                   const std::vector<Frenet>& frenet, double clearance, const PlanResult& res,
                   const std::vector<HumanDriver>& humans) {
  const gnep::AgentSpec& ae = sc.game.agents[0];
  TraceRow row;
  row.t = t;
  for (std::size_t i = 0; i < cars.size(); ++i) {
    const CarState& c = cars[i].state();
    row.cars.push_back(c);
    row.frenet.push_back(frenet[i]);
    row.zone_a.push_back(ae.zone.semi_long(sc.game.agents[i].vehicle, c.v));
    row.zone_b.push_back(ae.zone.semi_lat(sc.game.agents[i].vehicle, c.v));
    row.human_yielding.push_back(i > 0 && humans[i - 1].yielding());
    row.human_offset_target.push_back(i > 0 ? humans[i - 1].offset_target() : 0.0);
  }
  row.clearance = clearance;
  row.result = res;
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

// Car i's human seed: the run's seed for Opp (as before N cars), a distinct one for each other.
std::uint64_t human_seed(std::uint64_t seed, int agent) {
  return seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(agent - 1);
}

// The run is done once Ego has completed, every car crossing Ego's path has left that zone, and
// (more than two cars) every car has completed.
bool run_done(const RunSummary& sum, const Traffic& w, const std::vector<Frenet>& frenet,
              const std::vector<gnep::Vehicle>& vehicles) {
  if (std::isnan(sum.ego_completion_s) || std::isnan(sum.opp_exit_conflict_s)) return false;
  for (int j = 2; j < w.cars(); ++j)
    if (has_conflict(w.zone[j][0]) && frenet[j].s < occupancy_end(w.zone[j][0].self_exit, vehicles[j])) return false;
  if (w.cars() > 2)
    for (double c : sum.completion_s)
      if (std::isnan(c)) return false;
  return true;
}

}  // namespace

const char* to_string(PlannerKind k) noexcept {
  switch (k) {
    case PlannerKind::kGnep: return "gnep";
    case PlannerKind::kConstantSpeed: return "constant-speed";
    case PlannerKind::kAlwaysYield: return "always-yield";
    case PlannerKind::kGapAcceptance: return "gap-acceptance";
    case PlannerKind::kRightBeforeLeft: return "right-before-left";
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
  const int n = sc.cars();
  if (n < 2 || n > gnep::kMaxAgents) throw std::runtime_error("scenario " + sc.name + ": needs 2 to 8 agents");
  if (static_cast<int>(sc.humans.size()) != n - 1)
    throw std::runtime_error("scenario " + sc.name + ": needs one human per car but Ego");
  const SimSettings& cfg = sc.sim;
  const int substeps = static_cast<int>(std::lround(cfg.plan_period / cfg.sim_dt));
  if (substeps < 1 || std::fabs(substeps * cfg.sim_dt - cfg.plan_period) > 1e-9)
    throw std::runtime_error("sim.plan_period must be a whole multiple of sim.sim_dt");
  const Traffic w = make_traffic(sc);

  Actuators act;
  std::vector<KinematicCar> cars;
  std::vector<gnep::Vehicle> vehicles;
  std::vector<Frenet> frenet;
  std::vector<HumanDriver> humans;
  std::vector<double> goal;  // completion arc length of each car [m]
  for (int i = 0; i < n; ++i) {
    const gnep::AgentSpec& a = sc.game.agents[static_cast<std::size_t>(i)];
    const gnep::ReferencePath& path = w.paths[static_cast<std::size_t>(i)];
    cars.emplace_back(a.vehicle, act);
    cars.back().reset(path, a.initial.s, a.initial.d, a.initial.v);
    vehicles.push_back(a.vehicle);
    goal.push_back(path.turn_end_s + cfg.completion_margin);
  }
  for (int i = 0; i < n; ++i) {
    const CarState& c = cars[static_cast<std::size_t>(i)].state();
    frenet.push_back(project_local(w.paths[static_cast<std::size_t>(i)], c.x, c.y, c.yaw,
                                   sc.game.agents[static_cast<std::size_t>(i)].initial.s));
  }
  for (int i = 1; i < n; ++i)
    humans.emplace_back(sc.human(i), w.paths[static_cast<std::size_t>(i)], vehicles[static_cast<std::size_t>(i)],
                        w.others_of(i, sc), human_seed(seed, i));
  std::unique_ptr<Planner> own = opt.planner != nullptr ? nullptr : make_planner(kind, sc, w, seed, opt);
  Planner* planner = opt.planner != nullptr ? opt.planner : own.get();
  PlanFollower follower(w.paths[0]);
  PairMeter checker(sc);

  RunRecord rec;
  RunSummary& sum = rec.summary;
  sum = initial_summary(sc, kind, seed, opt, cars);
  if (opt.keep_trace) rec.map = run_map(w);
  Meter meter(sc, w, cars[0]);
  StandstillMeter standstill(cfg.stop_speed);
  OrderFlipCounter flips;
  std::vector<double>& solver_ms = rec.cycle_ms;
  std::vector<DriverCommand> cmd(static_cast<std::size_t>(n));
  std::array<double, kMaxOtherCars> seen_s{}, seen_v{};
  Plan plan;
  double t = 0.0, t_done = kNaN;
  const int cycles = static_cast<int>(std::floor(cfg.duration / cfg.plan_period + 1e-9));
  for (int c = 0; c < cycles; ++c) {
    PlannerInput in;
    in.time = t;
    in.ego = cars[0].state();
    in.ego_f = frenet[0];
    in.num_others = n - 1;
    for (int j = 1; j < n; ++j) {
      in.others[static_cast<std::size_t>(j - 1)] = cars[static_cast<std::size_t>(j)].state();
      in.others_f[static_cast<std::size_t>(j - 1)] = frenet[static_cast<std::size_t>(j)];
    }
    const PlanResult res = planner->plan(in, &plan);
    flips.cycle(res);
    solver_ms.push_back(res.solver_ms);
    ++sum.status_counts[res.status];
    if (res.drivable >= 0) {
      ++sum.plans_checked;
      sum.plans_undrivable += res.drivable == 0 ? 1 : 0;
    }
    ++sum.cycles;
    if (opt.keep_snapshots) {  // what the library planner is given (the same conversion)
      RecordedCycle rc;
      std::array<gnep::WorldObject, kMaxOtherCars> objects;
      const gnep::WorldSnapshot snap = GnepPlanner::snapshot(in, objects.data());
      rc.time = snap.time;
      rc.ego = snap.ego;
      rc.objects.assign(snap.objects, snap.objects + snap.num_objects);
      rc.status = res.status;
      rc.ego_strategy = res.ego_strategy;
      rec.snapshots.push_back(std::move(rc));
    }
    if (opt.keep_trace) {
      rec.rows.push_back(trace_row(t, sc, cars, frenet, checker.ego_clearance(cars), res, humans));
      rec.plans.push_back(plan);
    }
    for (int k = 0; k < substeps; ++k) {
      const double tau = k * cfg.sim_dt;
      cmd[0] = follower.command(plan, tau, frenet[0], cars[0].state().v);
      for (int i = 1; i < n; ++i) {  // every other car as car i sees it (agent order, i skipped)
        int q = 0;
        for (int j = 0; j < n; ++j)
          if (j != i) {
            seen_s[static_cast<std::size_t>(q)] = frenet[static_cast<std::size_t>(j)].s;
            seen_v[static_cast<std::size_t>(q++)] = cars[static_cast<std::size_t>(j)].state().v;
          }
        cmd[static_cast<std::size_t>(i)] = humans[static_cast<std::size_t>(i - 1)].step(
            t, frenet[static_cast<std::size_t>(i)], cars[static_cast<std::size_t>(i)].state().v, seen_s.data(),
            seen_v.data(), cfg.sim_dt);
      }
      for (int i = 0; i < n; ++i) cars[static_cast<std::size_t>(i)].step(cmd[static_cast<std::size_t>(i)].accel,
                                                                         cmd[static_cast<std::size_t>(i)].kappa, cfg.sim_dt);
      t += cfg.sim_dt;
      int pending = 0;
      bool moving = false;
      for (int i = 0; i < n; ++i) {
        const CarState& cs = cars[static_cast<std::size_t>(i)].state();
        Frenet& f = frenet[static_cast<std::size_t>(i)];
        f = project_local(w.paths[static_cast<std::size_t>(i)], cs.x, cs.y, cs.yaw, f.s);
        mark(&sum.completion_s[static_cast<std::size_t>(i)], t, f.s, goal[static_cast<std::size_t>(i)]);
        if (std::isnan(sum.completion_s[static_cast<std::size_t>(i)])) {
          ++pending;
          moving = moving || cs.v > cfg.stop_speed;
        }
      }
      checker.step(cars, &sum);
      meter.step(t, cfg.sim_dt, cars[0], cars[1], frenet[0], frenet[1], &sum);
      standstill.step(cfg.sim_dt, pending, moving);
    }
    if (std::isnan(t_done) && run_done(sum, w, frenet, vehicles)) t_done = t;
    if (!std::isnan(t_done) && t >= t_done + kEndAfter - 1e-9) break;
  }
  sum.duration_s = t;
  sum.ego_stopped = sum.ego_min_speed < cfg.stop_speed;
  sum.ego_turn_speed = meter.zone_speed();
  sum.order = crossing_order(sum);
  sum.deadlocks = standstill.deadlocks();
  sum.longest_standstill_s = standstill.longest_s();
  sum.order_flips = flips.flips();
  sum.solver_ms = {percentile(solver_ms, 50.0), percentile(solver_ms, 99.0),
                   solver_ms.empty() ? 0.0 : *std::max_element(solver_ms.begin(), solver_ms.end())};
  return rec;
}

}  // namespace gnep_sim
