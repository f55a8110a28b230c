// The library planner: map matching and bad inputs, the fallback (a stop before the zone when it is
// still possible, never a stop inside it), seeded random snapshots by the hundred, and plan()
// allocating nothing (the counting allocator).
#include <gnep/model/scenarios.hpp>
#include <gnep/planner/planner.hpp>

#include "counting_allocator.hpp"
#include "planner/planner_fixtures.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace gnep;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PlannerSpec small_spec() {
  PlannerSpec spec = planner_spec(paper_scenario(PaperCase::kSimultaneousCrossing, 30, 30)).value();
  spec.max_objects = 8;
  return spec;
}

const PlannerModel& model() {
  static const PlannerModel m = PlannerModel::create(small_spec()).value();
  return m;
}

int route_index(const PlannerModel& m, int arm, Manoeuvre man) {
  for (int r = 0; r < m.num_routes(); ++r)
    if (m.route(r).route.from_arm == arm && m.route(r).route.manoeuvre == man) return r;
  return -1;
}

EgoPose ego_at(double s, double v, double a = 0.0) {
  const PathPoint p = model().ego_path().at(s);
  return EgoPose{true, p.x, p.y, p.yaw, v, a};
}

WorldObject object_on(int route, double s, double v, std::int64_t id = 7, double d = 0.0) {
  const PathPoint p = model().route_path(route).at(s);
  return WorldObject{id, p.x - d * std::sin(p.yaw), p.y + d * std::cos(p.yaw), p.yaw, v, 0.0, Intent::kUnknown};
}

using planner_fixtures::snapshot;

bool finite_trajectory(const PlannedTrajectory& p) {
  for (int q = 0; q < p.num_points; ++q) {
    const TrajectoryPoint& x = p.points[static_cast<std::size_t>(q)];
    if (!std::isfinite(x.t) || !std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.yaw) ||
        !std::isfinite(x.v) || !std::isfinite(x.a) || !std::isfinite(x.kappa) || !std::isfinite(x.s))
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE("planner model: the conflicting routes of every other arm, bad options name their field") {
  const PlannerModel& m = model();
  REQUIRE(m.num_routes() >= 3);
  for (int r = 0; r < m.num_routes(); ++r) {
    CHECK(m.route(r).route.from_arm != m.spec().ego.route.from_arm);
    CHECK(m.route(r).zone.exists);
    CHECK(m.route(r).ego_stop_limit < m.route(r).ego_zone_end);
  }
  CHECK(route_index(m, kArmSouthWest, Manoeuvre::kLeft) >= 0);  // the paper's Opp
  PlannerSpec bad = small_spec();
  bad.max_objects = 0;
  auto e1 = PlannerModel::create(bad);
  REQUIRE_FALSE(e1.ok());
  CHECK(e1.error().message.find("max_objects") != std::string::npos);
  bad = small_spec();
  bad.safety.check_margin = kNaN;
  auto e2 = PlannerModel::create(bad);
  REQUIRE_FALSE(e2.ok());
  CHECK(e2.error().message.find("safety.check_margin") != std::string::npos);
  bad = small_spec();
  bad.fallback.jerk = -1.0;
  auto e3 = PlannerModel::create(bad);
  REQUIRE_FALSE(e3.ok());
  CHECK(e3.error().message.find("fallback.jerk") != std::string::npos);
  bad = small_spec();
  bad.selection.rounds = 0;
  auto e4 = PlannerModel::create(bad);
  REQUIRE_FALSE(e4.ok());
  CHECK(e4.error().message.find("selection.rounds") != std::string::npos);
}

TEST_CASE("planner_spec: the ego as given, every other road user through the human model, two agents only") {
  ScenarioSpec sc = paper_scenario(PaperCase::kEarlyCrossing, 20, 30);
  sc.agents[1].vehicle.limits.a_lat_max = 1.5;  // a scenario's own value for the human: the model's wins
  const PlannerSpec spec = planner_spec(sc).value();
  CHECK(spec.ego.route.from_arm == sc.agents[0].route.from_arm);
  CHECK(spec.ego.vehicle.limits.a_lat_max == sc.agents[0].vehicle.limits.a_lat_max);
  CHECK(spec.ego.grid.size() == 20);
  CHECK(spec.human.grid.size() == 30);
  CHECK(spec.human.vehicle.limits.a_lat_max == kHumanLatAccel);
  CHECK(spec.human.vehicle.limits.d_max == kHumanDecel);
  CHECK(spec.horizon.duration == sc.horizon.duration);
  CHECK(spec.solver.threads == 1);
  ScenarioSpec three = sc;
  three.agents.push_back(sc.agents[1]);
  const auto refused = planner_spec(three);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().code == Errc::kInvalidArgument);
  CHECK(refused.error().message.find("exactly 2 agents") != std::string::npos);
}

TEST_CASE("map matching: every route of the lane when intent is unknown, the indicated one otherwise") {
  const PlannerModel& m = model();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  const EgoPose ego = ego_at(30.0, 6.0);
  std::vector<WorldObject> objs = {object_on(left, 30.0, 6.0)};
  plan(m, ws, snapshot(ego, objs), Clock::time_point::max(), &r);
  CHECK(r.ego_matched);
  CHECK(std::fabs(r.ego_s - 30.0) < 0.05);
  CHECK(std::fabs(r.ego_d) < 0.05);
  CHECK(r.objects_matched == 1);
  CHECK(r.objects_ignored == 0);
  CHECK(r.opponent_id == 7);
  // Unknown intent on the shared approach: the game plays the route whose zone Ego reaches first,
  // and every other route of the arm is a hypothesis (2 per route at most).
  REQUIRE(r.opponent_route >= 0);
  CHECK(m.route(r.opponent_route).route.from_arm == kArmSouthWest);
  int arm_routes = 0;
  for (int q = 0; q < m.num_routes(); ++q) arm_routes += m.route(q).route.from_arm == kArmSouthWest;
  CHECK(r.hypotheses >= arm_routes);
  for (int q = 0; q < m.num_routes(); ++q)
    if (m.route(q).route.from_arm == kArmSouthWest) CHECK(m.route(r.opponent_route).zone.a_enter <= m.route(q).zone.a_enter);
  CHECK(r.has_ego_plan);
  CHECK(r.num_predictions == 1);
  CHECK(r.predictions[0].object_id == 7);
  // The prediction starts at the object, the plan at the ego (world frame).
  CHECK(std::hypot(r.predictions[0].points[0].x - objs[0].x, r.predictions[0].points[0].y - objs[0].y) < 0.1);
  CHECK(std::hypot(r.ego.points[0].x - ego.x, r.ego.points[0].y - ego.y) < 0.1);

  // The indicated manoeuvre only: one route, so fewer hypotheses.
  const int hyp_unknown = r.hypotheses;
  objs[0].intent = Intent::kStraight;
  plan(m, ws, snapshot(ego, objs), Clock::time_point::max(), &r);
  REQUIRE(r.opponent_route >= 0);
  CHECK(m.route(r.opponent_route).route.manoeuvre == Manoeuvre::kStraight);
  CHECK(r.hypotheses < hyp_unknown);
}

TEST_CASE("map matching: off-road, wrong-way, past and far objects are ignored and counted, bad ones too") {
  const PlannerModel& m = model();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  std::vector<WorldObject> objs;
  objs.push_back(WorldObject{1, 500.0, 500.0, 0.0, 5.0, 0.0, Intent::kUnknown});  // far off the map
  WorldObject wrong_way = object_on(left, 30.0, 5.0, 2);
  wrong_way.yaw += 3.14159;
  objs.push_back(wrong_way);
  objs.push_back(object_on(left, m.route_path(left).length() - 1.0, 5.0, 3));  // past its zone
  objs.push_back(object_on(left, 1.0, 0.2, 4));                             // 12 s+ away at 1 m/s
  objs.push_back(WorldObject{5, kNaN, 0.0, 0.0, 5.0, 0.0, Intent::kUnknown});
  WorldObject inf_speed = object_on(left, 30.0, 5.0, 6);
  inf_speed.v = std::numeric_limits<double>::infinity();
  objs.push_back(inf_speed);
  plan(m, ws, snapshot(ego_at(30.0, 6.0), objs), Clock::time_point::max(), &r);
  CHECK(r.objects_bad == 2);
  CHECK(r.objects_ignored == 4);
  CHECK(r.objects_matched == 0);
  CHECK(r.status == PlanStatus::kEgoAlone);
  CHECK(r.has_ego_plan);

  // More objects than the model looks at: counted, not looked at.
  std::vector<WorldObject> many(static_cast<std::size_t>(m.spec().max_objects + 5), object_on(left, 30.0, 5.0));
  for (std::size_t i = 0; i < many.size(); ++i) many[i].id = static_cast<std::int64_t>(i);
  plan(m, ws, snapshot(ego_at(30.0, 6.0), many), Clock::time_point::max(), &r);
  CHECK(r.objects_over_capacity == 5);
  CHECK(r.objects_matched == m.spec().max_objects);
  CHECK(r.num_predictions == m.spec().max_objects);
  // A null object array with a count: nothing looked at.
  WorldSnapshot s = snapshot(ego_at(30.0, 6.0), {});
  s.num_objects = 3;
  plan(m, ws, s, Clock::time_point::max(), &r);
  CHECK(r.objects_matched + r.objects_ignored + r.objects_bad == 0);
}

TEST_CASE("no ego state: ESTOP without a plan, an ego off its lane: a stop on a straight line") {
  const PlannerModel& m = model();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  EgoPose none;
  plan(m, ws, snapshot(none, {}), Clock::time_point::max(), &r);
  CHECK(r.status == PlanStatus::kEstop);
  CHECK(r.reason == PlanReason::kNoEgoState);
  CHECK_FALSE(r.has_ego_plan);
  EgoPose nan = ego_at(30.0, 5.0);
  nan.v = kNaN;
  plan(m, ws, snapshot(nan, {}), Clock::time_point::max(), &r);
  CHECK(r.status == PlanStatus::kEstop);
  EgoPose off{true, 400.0, -300.0, 0.3, 6.0, 0.0};
  plan(m, ws, snapshot(off, {}), Clock::time_point::max(), &r);
  CHECK(r.status == PlanStatus::kFallbackStop);
  CHECK(r.reason == PlanReason::kEgoOffRoute);
  REQUIRE(r.has_ego_plan);
  REQUIRE(r.ego.num_points > 2);
  CHECK(r.ego.points[static_cast<std::size_t>(r.ego.num_points - 1)].v == 0.0);
  CHECK(finite_trajectory(r.ego));
}

TEST_CASE("fallback: a jerk-limited stop before the conflict zone while Ego can still make it") {
  const PlannerModel& m = model();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  for (double ego_v : {2.0, 5.0, 8.0}) {
    auto ws = m.create_workspace(1).value();
    PlanResult r = m.create_result();
    const double ego_s = 40.0;
    std::vector<WorldObject> objs = {object_on(left, 40.0, 6.0)};
    // A deadline already past: the solver has no profile, the workspace no earlier plan.
    plan(m, ws, snapshot(ego_at(ego_s, ego_v), objs), Clock::now() - std::chrono::seconds(1), &r);
    INFO("ego v " << ego_v << " drivability " << to_string(r.drivability.limit) << " at " << r.drivability.sample
                  << ": " << r.drivability.value << " / " << r.drivability.bound);
    // At 8 m/s, 13 m before the turn, no strategy of the grid slows down for it within the jerk
    // and steering-rate limits: no game, the same stop.
    CHECK(r.reason == (ego_v < 8.0 ? PlanReason::kDeadline : PlanReason::kNoEgoStrategy));
    REQUIRE(r.status == PlanStatus::kFallbackStop);
    REQUIRE(r.ego.num_points >= 2);
    double limit = 1e300;
    for (int q = 0; q < m.num_routes(); ++q)
      if (m.route(q).route.from_arm == kArmSouthWest) limit = std::min(limit, m.route(q).ego_stop_limit);
    const TrajectoryPoint& last = r.ego.points[static_cast<std::size_t>(r.ego.num_points - 1)];
    CHECK(last.v == 0.0);
    CHECK(ego_s + last.s <= limit - m.spec().fallback.zone_margin + 1e-9);
    // Comfortable when that stops in time, else at the ego's full braking and the hard jerk.
    const FallbackOptions& f = m.spec().fallback;
    const bool comfortable = ego_s + jerk_limited_stop(&m.ego_path(), ego_at(ego_s, ego_v), ego_s, 0.0, f.decel, f.jerk, 0.1, nullptr, 0, nullptr) <=
                             limit - f.zone_margin;
    const double decel = comfortable ? f.decel : m.spec().ego.vehicle.limits.d_max;
    const double jerk = comfortable ? f.jerk : f.jerk_max;
    CHECK(comfortable == (ego_v < 6.0));
    for (int q = 1; q < r.ego.num_points; ++q) {
      const TrajectoryPoint& a = r.ego.points[static_cast<std::size_t>(q - 1)];
      const TrajectoryPoint& b = r.ego.points[static_cast<std::size_t>(q)];
      CHECK(b.v <= a.v + 1e-12);  // never speeds up
      CHECK(b.a >= -decel - 1e-9);
      CHECK(std::fabs(b.a - a.a) / (b.t - a.t) <= jerk * 1.001);  // the ease-out's first step rounds
    }
  }
}

TEST_CASE("fallback: inside the zone, or too close to stop before it, Ego clears it and never stops in it") {
  const PlannerModel& m = model();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  const PlannerRoute& z = m.route(left);
  for (double ego_s : {z.ego_stop_limit - 1.0, z.ego_stop_limit + 1.0, z.ego_stop_limit + 3.0}) {
    auto ws = m.create_workspace(1).value();
    PlanResult r = m.create_result();
    std::vector<WorldObject> objs = {object_on(left, z.zone.b_enter - 25.0, 6.0)};
    // 3 m/s: at 5 m/s this close to the turn no plan along it keeps the steering rate within
    // 0.4 rad/s (not even a stop), and the planner answers ESTOP.
    plan(m, ws, snapshot(ego_at(ego_s, 3.0), objs), Clock::now() - std::chrono::seconds(1), &r);
    INFO("ego s " << ego_s << " reason " << to_string(r.reason) << " drivability " << to_string(r.drivability.limit) << " at " << r.drivability.sample << ": " << r.drivability.value << " / " << r.drivability.bound);
    REQUIRE(r.status == PlanStatus::kFallbackClear);
    REQUIRE(r.ego.num_points >= 2);
    CHECK(r.ego_strategy >= 0);
    // No point at rest from the zone's edge to its end.
    for (int q = 0; q < r.ego.num_points; ++q) {
      const TrajectoryPoint& p = r.ego.points[static_cast<std::size_t>(q)];
      const double s = r.ego_s + p.s;
      if (s >= z.ego_zone_end) break;
      if (s > z.ego_stop_limit - m.spec().safety.rest_margin) CHECK(p.v >= m.spec().safety.rest_speed);
    }
  }
}

TEST_CASE("a failed cycle re-publishes the last plan for up to reuse_for, shifted in time") {
  const PlannerModel& m = model();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  std::vector<WorldObject> objs = {object_on(left, 40.0, 6.0)};
  plan(m, ws, snapshot(ego_at(40.0, 6.0), objs, 10.0), Clock::time_point::max(), &r);
  REQUIRE(r.has_ego_plan);
  REQUIRE(r.solved);
  const PlannedTrajectory first = r.ego;
  plan(m, ws, snapshot(ego_at(40.6, 6.0), objs, 10.5), Clock::now() - std::chrono::seconds(1), &r);
  CHECK(r.status == PlanStatus::kReused);
  CHECK(r.ego.points[1].t == Approx(first.points[1].t - 0.5));
  CHECK(r.ego.points[1].x == first.points[1].x);
  plan(m, ws, snapshot(ego_at(41.2, 6.0), objs, 12.0), Clock::now() - std::chrono::seconds(1), &r);
  CHECK(r.status == PlanStatus::kFallbackStop);  // 2 s old: the minimum-risk manoeuvre
}

namespace {

// The last plan's command at time t [s] from its start, as the handover reads it.
TrajectoryPoint command_at(const PlannedTrajectory& p, double t, double* slope) {
  int q = 0;
  while (q + 2 < p.num_points && p.points[static_cast<std::size_t>(q + 1)].t <= t) ++q;
  const TrajectoryPoint &a = p.points[static_cast<std::size_t>(q)], &b = p.points[static_cast<std::size_t>(q + 1)];
  const double f = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  *slope = (b.a - a.a) / (b.t - a.t);
  TrajectoryPoint c = a;
  c.x = a.x + f * (b.x - a.x);
  c.y = a.y + f * (b.y - a.y);
  c.yaw = a.yaw + f * wrap_angle(b.yaw - a.yaw);
  c.v = a.v + f * (b.v - a.v);
  c.a = a.a + f * (b.a - a.a);
  c.kappa = a.kappa + f * (b.kappa - a.kappa);
  return c;
}

struct HandoverSteps {
  int continued = 0;
  double v = 0.0, a = 0.0, yaw = 0.0, kappa = 0.0, slope = 0.0;  // largest steps at a handover
  double v_min = 1e300;  // the ego's lowest commanded speed on a strategy plan [m/s]
};

// A closed loop with perfect tracking: each 0.1 s the ego is where the last plan put it, the
// human drives its route at constant speed; the steps of the command at each continued handover.
HandoverSteps perfect_tracking(PaperCase which, bool rates, double heading_min_speed = 0.0) {
  const ScenarioSpec sc = paper_scenario(which, kValidatedGrid, kValidatedGrid);
  PlannerSpec spec = planner_spec(sc).value();
  spec.ego.grid = planner_grid(kValidatedGrid);
  spec.human.grid = planner_grid(kValidatedGrid);
  spec.continuity.jerk = spec.continuity.heading = rates;  // (off by default: docs/planner.md)
  spec.continuity.heading_min_speed = heading_min_speed;
  const PlannerModel m = PlannerModel::create(spec).value();
  auto ws = m.create_workspace(3).value();
  PlanResult r = m.create_result();
  const Intersection map = Intersection::create(sc.intersection).value();
  const ReferencePath opp_path = map.reference_path(sc.agents[1].route).value();
  const AgentState& o0 = sc.agents[1].initial;
  const PathPoint e0 = m.ego_path().at(sc.agents[0].initial.s);
  EgoPose ego{true, e0.x, e0.y, e0.yaw, sc.agents[0].initial.v, 0.0};
  PlannedTrajectory last;
  bool have_last = false;
  HandoverSteps out;
  for (int cycle = 0; cycle < 60; ++cycle) {
    const double t = 0.1 * cycle;
    const PathPoint o = opp_path.at(o0.s + o0.v * t);
    const std::vector<WorldObject> objs = {WorldObject{9, o.x, o.y, o.yaw, o0.v, 0.0, Intent::kUnknown}};
    plan(m, ws, snapshot(ego, objs, t), Clock::time_point::max(), &r);
    REQUIRE(r.has_ego_plan);
    const bool strategy = r.status == PlanStatus::kEquilibrium || r.status == PlanStatus::kChecked ||
                          r.status == PlanStatus::kEgoAlone || r.status == PlanStatus::kEvade;
    if (have_last && strategy && r.continued) {
      double old_slope = 0.0;
      const TrajectoryPoint c = command_at(last, 0.1, &old_slope);
      const TrajectoryPoint& n = r.ego.points[0];
      const double new_slope = (r.ego.points[1].a - n.a) / (r.ego.points[1].t - n.t);
      ++out.continued;
      out.v = std::max(out.v, std::fabs(n.v - c.v));
      out.a = std::max(out.a, std::fabs(n.a - c.a));
      out.yaw = std::max(out.yaw, std::fabs(wrap_angle(n.yaw - c.yaw)));
      out.kappa = std::max(out.kappa, std::fabs(n.kappa - c.kappa));
      out.slope = std::max(out.slope, std::fabs(new_slope - old_slope));
    }
    // Perfect tracking: the pose and command of the published plan 0.1 s on.
    double slope = 0.0;
    const TrajectoryPoint next = command_at(r.ego, 0.1, &slope);
    ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
    if (strategy) out.v_min = std::min(out.v_min, next.v);
    last = r.ego;
    have_last = strategy;
  }
  return out;
}

}  // namespace

TEST_CASE("continuity: a plan starts with the last plan's speed, acceleration, jerk, heading and curvature") {
  for (PaperCase which : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    const HandoverSteps with = perfect_tracking(which, true), without = perfect_tracking(which, false);
    CAPTURE(static_cast<int>(which), with.continued, with.v, with.a, with.yaw, with.kappa, with.slope);
    CAPTURE(without.continued, without.v, without.a, without.yaw, without.kappa, without.slope);
    REQUIRE(with.continued >= 40);
    CHECK(with.v < 1e-9);
    CHECK(with.a < 1e-9);
    // The heading and curvature along the lane: the last plan's offset curve at the measured s
    // (its samples are linear between 0.1 m path-table points, hence not to the bit).
    CHECK(with.yaw < 1e-4);
    CHECK(with.kappa < 1e-3);
    // The acceleration's rate: the new plan's first 0.1 s segment against the last plan's at the
    // handover. Each plan starts with the last plan's jerk and hands it back to its own within
    // jerk_blend / 12 (0.25 s), about 35 % of the gap within the first 0.1 s; without the jerk the
    // segment's slope jumps to the profile's own.
    CHECK(with.slope < 1.0);
    CHECK(with.slope < 0.5 * without.slope);
    CHECK(without.yaw + without.kappa > with.yaw + with.kappa);
    // Below heading_min_speed the heading re-anchors to the lane's. At the default 1.5 m/s the
    // simultaneous case's ego stays above it on every strategy plan (the same steps); above every
    // speed of the early-crossing drive (never handed over) its heading steps as without.
    const double threshold = which == PaperCase::kEarlyCrossing ? 100.0 : 1.5;
    const HandoverSteps slow = perfect_tracking(which, true, threshold);
    CAPTURE(with.v_min, threshold, slow.yaw, slow.kappa);
    CHECK(slow.v < 1e-9);
    CHECK(slow.a < 1e-9);
    if (which == PaperCase::kEarlyCrossing) {
      CHECK(slow.yaw > 5.0 * with.yaw);
      CHECK(slow.kappa > 5.0 * with.kappa);
    } else {
      CHECK(slow.yaw == with.yaw);
    }
  }
}

TEST_CASE("a human arriving at its turn faster than its model can slow down: reuse, its own reason") {
  const PlannerModel& m = model();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  const ArmSpec& arm = m.map().spec().arms[kArmSouthWest];
  const double turn = arm.length - (arm.turn_start > 0.0 ? arm.turn_start : 2.0 * m.map().spec().lane_width);  // its turn begins [m]
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  std::vector<WorldObject> objs = {object_on(left, 30.0, 6.0)};
  plan(m, ws, snapshot(ego_at(30.0, 6.0), objs, 10.0), Clock::time_point::max(), &r);
  REQUIRE(r.solved);
  REQUIRE(r.has_ego_plan);
  // 14 m/s at the start of a left turn: no jerk-limited braking keeps its lateral acceleration
  // within the model's 6 m/s^2.
  objs = {object_on(left, turn, 14.0)};
  plan(m, ws, snapshot(ego_at(30.6, 6.0), objs, 10.1), Clock::time_point::max(), &r);
  INFO(to_string(r.status) << " / " << to_string(r.reason));
  CHECK(r.solve_status == SolveStatus::kInfeasible);
  CHECK(r.reason == PlanReason::kNoOpponentStrategy);
  CHECK(r.status == PlanStatus::kReused);
  CHECK(std::string(to_string(r.reason)) == "no-opponent-strategy");
}

TEST_CASE("seeded random snapshots by the hundred: never a crash, always a status and a finite plan") {
  const PlannerModel& m = model();
  auto ws = m.create_workspace(3).value();
  PlanResult r = m.create_result();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<WorldObject> objs(static_cast<std::size_t>(m.spec().max_objects + 4));
  int statuses[kNumPlanStatuses] = {};
  for (int cycle = 0; cycle < 300; ++cycle) {
    EgoPose ego = u(rng) < 0.8 ? ego_at(5.0 + 80.0 * u(rng), 10.0 * u(rng), -3.0 + 5.0 * u(rng))
                               : EgoPose{u(rng) < 0.9, -80.0 + 160.0 * u(rng), -80.0 + 160.0 * u(rng), 6.3 * u(rng), 8.0 * u(rng), 0.0};
    if (u(rng) < 0.05) ego.x = kNaN;
    const int n = static_cast<int>(u(rng) * static_cast<double>(objs.size() + 1));
    for (int i = 0; i < n; ++i) {
      WorldObject& o = objs[static_cast<std::size_t>(i)];
      if (u(rng) < 0.6) {
        const int route = static_cast<int>(u(rng) * m.num_routes()) % m.num_routes();
        o = object_on(route, m.route_path(route).length() * u(rng), 12.0 * u(rng), i, -1.0 + 2.0 * u(rng));
        o.a = -5.0 + 7.0 * u(rng);
        o.intent = static_cast<Intent>(static_cast<int>(u(rng) * 4.0) % 4);
      } else {
        o = WorldObject{i, -90.0 + 180.0 * u(rng), -90.0 + 180.0 * u(rng), 6.3 * u(rng), 15.0 * u(rng), 0.0, Intent::kUnknown};
      }
      if (u(rng) < 0.03) o.yaw = kNaN;
    }
    const bool past = u(rng) < 0.1;
    WorldSnapshot snap = snapshot(ego, objs, 0.1 * cycle);
    snap.num_objects = n;
    plan(m, ws, snap, past ? Clock::now() - std::chrono::seconds(1) : Clock::time_point::max(), &r);
    const int st = static_cast<int>(r.status);
    REQUIRE(st >= 0);
    REQUIRE(st < kNumPlanStatuses);
    ++statuses[st];
    const int looked = std::min(n, m.spec().max_objects);
    if (r.status != PlanStatus::kEstop && r.ego_matched)
      CHECK(r.objects_matched + r.objects_ignored + r.objects_bad == looked);
    CHECK(r.has_ego_plan == (r.status != PlanStatus::kEstop));
    if (r.has_ego_plan) {
      CHECK(r.ego.num_points > 0);
      CHECK(finite_trajectory(r.ego));
    }
    CHECK(r.num_predictions <= r.objects_matched);
    for (int p = 0; p < r.num_predictions; ++p) CHECK(finite_trajectory(r.predictions[static_cast<std::size_t>(p)]));
  }
  // The draws reach the planner's main outcomes, not just one.
  CHECK(statuses[static_cast<int>(PlanStatus::kEstop)] > 0);
  CHECK(statuses[static_cast<int>(PlanStatus::kEgoAlone)] > 0);
  CHECK(statuses[static_cast<int>(PlanStatus::kEquilibrium)] + statuses[static_cast<int>(PlanStatus::kChecked)] > 0);
}

TEST_CASE("plan() allocates nothing on a warm workspace: solves, hypotheses, bad inputs, fallbacks", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  const PlannerModel& m = model();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  const int east = route_index(m, kArmSouthEast, Manoeuvre::kStraight) >= 0 ? route_index(m, kArmSouthEast, Manoeuvre::kStraight)
                                                                            : left;
  std::vector<WorldObject> objs = {object_on(left, 40.0, 6.0, 1), object_on(east, 35.0, 4.0, 2),
                                   WorldObject{3, 300.0, 0.0, 0.0, 1.0, 0.0, Intent::kUnknown},
                                   WorldObject{4, kNaN, 0.0, 0.0, 1.0, 0.0, Intent::kUnknown}};
  plan(m, ws, snapshot(ego_at(40.0, 6.0), objs), Clock::time_point::max(), &r);  // warm-up
  long allocations = 0;
  int solved = 0, fallbacks = 0;
  {
    gnep_testing::AllocationScope a;
    for (int c = 0; c < 20; ++c) {
      for (WorldObject& o : objs) o.x += 0.05;
      const bool past = c % 5 == 4;
      // 4 m/s: from 6 m/s this close to the turn no strategy is drivable (no solve).
      plan(m, ws, snapshot(ego_at(40.0 + 0.4 * c, 4.0), objs, 0.1 * c + (past ? 5.0 : 0.0)),
           past ? Clock::now() - std::chrono::seconds(1) : Clock::time_point::max(), &r);
      solved += r.solved;
      fallbacks += r.status == PlanStatus::kFallbackStop || r.status == PlanStatus::kFallbackClear;
    }
    EgoPose none;
    plan(m, ws, snapshot(none, objs), Clock::time_point::max(), &r);
    EgoPose off{true, 400.0, -300.0, 0.3, 6.0, 0.0};
    plan(m, ws, snapshot(off, objs), Clock::time_point::max(), &r);
    allocations = a.count();
  }
  CHECK(solved >= 10);
  CHECK(fallbacks >= 1);
  CHECK(allocations == 0);
}
