// The car ahead on the ego's own path (FollowOptions, docs/planner.md "The car ahead"): which
// object is the leader, every strategy plan keeping the gap to stop behind its prediction (seeded
// random situations by the hundred, and the same draws without the rule breaking it), no leader:
// the plans bit for bit as without the rule, a slow or stopped leader followed in a closed loop,
// a leader turning away no longer constraining, the options' validation and no allocation.
#include <gnep/model/constraints.hpp>
#include <gnep/model/scenarios.hpp>
#include <gnep/planner/planner.hpp>

#include "counting_allocator.hpp"
#include "planner/planner_fixtures.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace gnep;
using planner_fixtures::object_on;
using planner_fixtures::snapshot;

namespace {

PlannerSpec leader_spec(bool follow) {
  PlannerSpec spec = planner_spec(paper_scenario(PaperCase::kSimultaneousCrossing, 30, 30)).value();
  spec.max_objects = 8;
  spec.follow.enabled = follow;
  return spec;
}

// Each built on first use (a test case run alone builds only what it needs).
const PlannerModel& model(bool follow = true) {
  if (follow) {
    static const PlannerModel on = PlannerModel::create(leader_spec(true)).value();
    return on;
  }
  static const PlannerModel off = PlannerModel::create(leader_spec(false)).value();
  return off;
}

EgoPose ego_at(double s, double v, double a = 0.0) { return planner_fixtures::ego_on(model().ego_path(), s, v, a); }

int route_index(const PlannerModel& m, int arm, Manoeuvre man) {
  for (int r = 0; r < m.num_routes(); ++r)
    if (m.route(r).route.from_arm == arm && m.route(r).route.manoeuvre == man) return r;
  return -1;
}

bool strategy_plan(PlanStatus s) {
  return s == PlanStatus::kEquilibrium || s == PlanStatus::kChecked || s == PlanStatus::kEgoAlone ||
         s == PlanStatus::kEvade;
}

// The largest stopping gap the ego's plan misses behind the leader's prediction (LeaderState's
// rule with the model's FollowOptions; the leader at (s_l, v_l), braking a_l <= 0) [m].
double worst_deficit(const PlannerModel& m, const PlanResult& r, double s_l, double v_l, double a_l) {
  const FollowOptions& f = m.spec().follow;
  const double gap = 0.5 * (m.spec().ego.vehicle.length + m.spec().human.vehicle.length) + f.gap;
  double worst = -1e300;
  for (int q = 0; q < r.ego.num_points; ++q) {
    const TrajectoryPoint& p = r.ego.points[static_cast<std::size_t>(q)];
    double s_t = 0.0, v_t = 0.0;
    leader_at(s_l, v_l, std::clamp(a_l, -f.leader_decel, 0.0), p.t, &s_t, &v_t);
    worst = std::max(worst, leader_deficit(r.ego_s + p.s, p.v, s_t, v_t, gap, f.response, f.ego_decel, f.leader_decel));
  }
  return worst;
}

struct Draw {
  double ego_s, ego_v, ego_a, lead_ds, lead_v, lead_a;
  bool crossing;
  double cross_s, cross_v;
};

// The leader seeded draw: the ego on its approach, the car ahead within 45 m, at times a crossing car.
Draw draw(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Draw d{};
  d.ego_s = 5.0 + 35.0 * u(rng);
  d.ego_v = 8.0 * u(rng);
  d.ego_a = -1.0 + 2.0 * u(rng);
  d.lead_ds = 6.0 + 40.0 * u(rng);
  d.lead_v = u(rng) < 0.3 ? 0.0 : 8.0 * u(rng);
  d.lead_a = -3.0 + 4.0 * u(rng);
  d.crossing = u(rng) < 0.3;
  d.cross_s = 20.0 + 25.0 * u(rng);
  d.cross_v = 3.0 + 5.0 * u(rng);
  return d;
}

// Whether the draw's state keeps the gap at t = 0 (else the rule only asks it to recover).
bool starts_safe(const PlannerModel& m, const Draw& d) {
  const FollowOptions& f = m.spec().follow;
  const double gap = 0.5 * (m.spec().ego.vehicle.length + m.spec().human.vehicle.length) + f.gap;
  return leader_deficit(d.ego_s, d.ego_v, d.ego_s + d.lead_ds, d.lead_v, gap, f.response, f.ego_decel, f.leader_decel) <= 0.0;
}

struct Outcome {
  int strategy_plans = 0, broken = 0, leader_gap_stops = 0, safe_draws = 0;
};

// The draws through model m (each from a fresh state: 10 s apart, no continuity, no reuse).
Outcome run_draws(const PlannerModel& m, int n, std::uint64_t seed) {
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  std::mt19937_64 rng(seed);
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  Outcome out;
  for (int i = 0; i < n; ++i) {
    const Draw d = draw(rng);
    if (!starts_safe(model(), d)) continue;
    ++out.safe_draws;
    std::vector<WorldObject> objs = {object_on(m.ego_path(), d.ego_s + d.lead_ds, d.lead_v, d.lead_a, 11)};
    if (d.crossing) objs.push_back(object_on(m.route_path(left), d.cross_s, d.cross_v, 0.0, 12));
    plan(m, ws, snapshot(ego_at(d.ego_s, d.ego_v, d.ego_a), objs, 10.0 * i), Clock::time_point::max(), &r);
    INFO("draw " << i << " status " << to_string(r.status) << " reason " << to_string(r.reason));
    if (m.spec().follow.enabled) {
      REQUIRE(r.leader_id == 11);
      CHECK(r.leader_s == Approx(d.ego_s + d.lead_ds).margin(1e-6));
      if (r.reason == PlanReason::kLeaderGap) {
        ++out.leader_gap_stops;
        CHECK(r.status == PlanStatus::kFallbackStop);  // never a reuse of a plan made against an older leader
      }
    }
    if (!strategy_plan(r.status)) continue;
    ++out.strategy_plans;
    // The world-frame distance driven (chords) is within a few cm of the model's.
    if (worst_deficit(m, r, d.ego_s + d.lead_ds, d.lead_v, d.lead_a) > 0.05) ++out.broken;
  }
  return out;
}

}  // namespace

TEST_CASE("leader: the nearest car ahead on the ego's path, not one behind, beside, oncoming or off it") {
  const PlannerModel& m = model();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const ReferencePath& p = m.ego_path();
  const double ego_s = 20.0;
  WorldObject oncoming = object_on(p, ego_s + 8.0, 3.0, 0.0, 4);
  oncoming.yaw += 3.14159;
  std::vector<WorldObject> objs = {object_on(p, ego_s + 30.0, 3.0, 0.0, 1), object_on(p, ego_s + 15.0, 3.0, -1.0, 2, 0.8),
                                   object_on(p, ego_s - 8.0, 3.0, 0.0, 3), oncoming,
                                   object_on(p, ego_s + 10.0, 3.0, 0.0, 5, 3.15)};
  plan(m, ws, snapshot(ego_at(ego_s, 4.0), objs), Clock::time_point::max(), &r);
  CHECK(r.leader_id == 2);
  CHECK(r.leader_s == Approx(ego_s + 15.0).margin(1e-6));
  CHECK(r.leader_gap == Approx(15.0 - 0.5 * (m.spec().ego.vehicle.length + m.spec().human.vehicle.length)).margin(1e-6));
  CHECK(r.leader_v == 3.0);
  // None ahead (only one behind): no leader. The rule off: none either.
  objs = {object_on(p, ego_s - 8.0, 3.0, 0.0, 3)};
  plan(m, ws, snapshot(ego_at(ego_s, 4.0), objs, 10.0), Clock::time_point::max(), &r);
  CHECK(r.leader_id == -1);
  auto ws_off = model(false).create_workspace(1).value();
  objs = {object_on(p, ego_s + 15.0, 3.0, 0.0, 2)};
  plan(model(false), ws_off, snapshot(ego_at(ego_s, 4.0), objs), Clock::time_point::max(), &r);
  CHECK(r.leader_id == -1);
}

TEST_CASE("leader: 400 seeded random situations, every strategy plan keeps the gap to the leader's prediction") {
  const Outcome on = run_draws(model(true), 400, 16);
  const Outcome off = run_draws(model(false), 400, 16);
  INFO("on: " << on.strategy_plans << " plans, " << on.broken << " broken, " << on.leader_gap_stops
              << " leader-gap stops; off: " << off.strategy_plans << " plans, " << off.broken << " broken");
  CHECK(on.safe_draws >= 150);
  // The others: no grid strategy keeps the gap over the horizon (e.g. a leader predicted braking
  // at up to 3 m/s^2, the strategies' jerk-limited braking later): the leader-gap stop.
  CHECK(on.strategy_plans >= on.safe_draws * 3 / 5);
  CHECK(on.strategy_plans + on.leader_gap_stops + 10 >= off.strategy_plans);
  CHECK(on.broken == 0);
  // The same draws without the rule: many plans drive into the gap (the check above can fail).
  CHECK(off.broken >= 20);
}

TEST_CASE("leader: without a car ahead the plans are bit for bit those of the rule off") {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto ws_on = model(true).create_workspace(2).value();
  auto ws_off = model(false).create_workspace(2).value();
  PlanResult a = model(true).create_result(), b = model(false).create_result();
  const PlannerModel& m = model();
  int compared = 0;
  for (int i = 0; i < 60; ++i) {
    std::vector<WorldObject> objs;
    const int n = static_cast<int>(u(rng) * 4.0);
    for (int k = 0; k < n; ++k) {
      const int route = static_cast<int>(u(rng) * m.num_routes()) % m.num_routes();
      objs.push_back(object_on(m.route_path(route), 10.0 + 40.0 * u(rng), 8.0 * u(rng), 0.0, k));
    }
    if (u(rng) < 0.5) objs.push_back(object_on(m.ego_path(), 2.0, 5.0, 0.0, 9));  // a follower: not modelled
    const EgoPose ego = ego_at(10.0 + 35.0 * u(rng), 7.0 * u(rng));
    // Consecutive cycles 0.1 s apart: continuity and warm starts as in a loop.
    plan(model(true), ws_on, snapshot(ego, objs, 0.1 * i), Clock::time_point::max(), &a);
    plan(model(false), ws_off, snapshot(ego, objs, 0.1 * i), Clock::time_point::max(), &b);
    REQUIRE(a.leader_id == -1);
    REQUIRE(a.status == b.status);
    REQUIRE(a.reason == b.reason);
    REQUIRE(a.ego.num_points == b.ego.num_points);
    for (int q = 0; q < a.ego.num_points; ++q) {
      const TrajectoryPoint &x = a.ego.points[static_cast<std::size_t>(q)], &y = b.ego.points[static_cast<std::size_t>(q)];
      REQUIRE(x.x == y.x);
      REQUIRE(x.y == y.y);
      REQUIRE(x.v == y.v);
      REQUIRE(x.a == y.a);
    }
    compared += a.has_ego_plan;
  }
  CHECK(compared >= 50);
}

namespace {

struct Loop {
  double min_gap = 1e300;  // smallest bumper gap over the run [m]
  double end_gap = 0.0, end_v = 0.0;
  int strategy_plans = 0, leader_gap = 0;
};

// The ego driven along its plans (each cycle to the plan's point at 0.1 s) behind a car on its
// path at lead_v (braking at lead_a to a stop when < 0), 15 s.
Loop follow_loop(const PlannerModel& m, double ego_s, double ego_v, double lead_s, double lead_v, double lead_a) {
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const double half = 0.5 * (m.spec().ego.vehicle.length + m.spec().human.vehicle.length);
  EgoPose ego = ego_at(ego_s, ego_v);
  Loop out;
  for (int c = 0; c < 150; ++c) {
    std::vector<WorldObject> objs = {object_on(m.ego_path(), lead_s, lead_v, lead_v > 0.0 ? lead_a : 0.0, 21)};
    plan(m, ws, snapshot(ego, objs, 0.1 * c), Clock::time_point::max(), &r);
    REQUIRE(r.has_ego_plan);
    REQUIRE(r.ego.num_points >= 2);
    out.strategy_plans += strategy_plan(r.status);
    out.leader_gap += r.reason == PlanReason::kLeaderGap;
    const TrajectoryPoint& next = r.ego.points[1];
    ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
    const double s_now = m.ego_path().project(Vec2(ego.x, ego.y)).s;
    double s1 = 0.0, v1 = 0.0;
    leader_at(lead_s, lead_v, lead_a, 0.1, &s1, &v1);
    lead_s = s1;
    lead_v = v1;
    out.min_gap = std::min(out.min_gap, lead_s - s_now - half);
    out.end_gap = lead_s - s_now - half;
    out.end_v = ego.v;
  }
  return out;
}

}  // namespace

TEST_CASE("leader: closed loop, the ego follows a slow car and stops behind a stopping one at the gap") {
  const FollowOptions& f = model().spec().follow;
  SECTION("a car at 2 m/s 20 m ahead of the ego at 6 m/s") {
    const Loop on = follow_loop(model(true), 5.0, 6.0, 25.0, 2.0, 0.0);
    INFO("min gap " << on.min_gap << " end gap " << on.end_gap << " end v " << on.end_v);
    CHECK(on.min_gap >= f.gap);
    CHECK(on.end_v <= 2.5);  // slowed to the leader's speed
    CHECK(on.strategy_plans >= 140);
    const Loop off = follow_loop(model(false), 5.0, 6.0, 25.0, 2.0, 0.0);
    CHECK(off.min_gap < 0.0);  // without the rule it drives into it
  }
  SECTION("a car at 5 m/s braking at 2 m/s^2 to a stop, 15 m ahead of the ego at 5 m/s") {
    const Loop on = follow_loop(model(true), 5.0, 5.0, 20.0, 5.0, -2.0);
    INFO("min gap " << on.min_gap << " end gap " << on.end_gap << " end v " << on.end_v);
    CHECK(on.min_gap >= f.gap);
    CHECK(on.end_v <= 0.2);               // at rest behind it
    CHECK(on.end_gap <= f.gap + 6.0);     // not far behind
    const Loop off = follow_loop(model(false), 5.0, 5.0, 20.0, 5.0, -2.0);
    CHECK(off.min_gap < 0.0);
  }
}

TEST_CASE("leader: a car ahead turning away leaves the ego's path and stops constraining it") {
  const PlannerModel& m = model();
  // The ego turns left (paper case 1); the car ahead goes straight on from the ego's arm.
  const Route straight{m.spec().ego.route.from_arm, Manoeuvre::kStraight};
  REQUIRE(m.spec().ego.route.manoeuvre != Manoeuvre::kStraight);
  const ReferencePath other = m.map().reference_path(straight).value();
  auto ws = m.create_workspace(1).value();
  auto ws_alone = m.create_workspace(1).value();
  PlanResult r = m.create_result(), alone = m.create_result();
  const double ego_s = 30.0;
  // On the shared approach, 15 m ahead, slow: the leader, and it slows the plan.
  std::vector<WorldObject> objs = {object_on(other, ego_s + 15.0, 2.0, 0.0, 31)};
  plan(m, ws, snapshot(ego_at(ego_s, 4.0), objs, 0.0), Clock::time_point::max(), &r);
  std::vector<WorldObject> none;
  plan(m, ws_alone, snapshot(ego_at(ego_s, 4.0), none, 0.0), Clock::time_point::max(), &alone);
  CHECK(r.leader_id == 31);
  CHECK(strategy_plan(r.status));
  REQUIRE(r.ego.num_points > 30);
  CHECK(r.ego.points[30].s < alone.ego.points[30].s - 1.0);
  // Well past the junction on its own exit: no longer on the ego's path, the plan as with no car.
  const double beyond = m.map().reference_path(straight).value().length() - 5.0;
  objs = {object_on(other, beyond, 1.0, 0.0, 31)};
  plan(m, ws, snapshot(ego_at(ego_s, 4.0), objs, 10.0), Clock::time_point::max(), &r);
  plan(m, ws_alone, snapshot(ego_at(ego_s, 4.0), none, 10.0), Clock::time_point::max(), &alone);
  CHECK(r.leader_id == -1);
  REQUIRE(r.ego.num_points == alone.ego.num_points);
  for (int q = 0; q < r.ego.num_points; ++q) CHECK(r.ego.points[static_cast<std::size_t>(q)].x == alone.ego.points[static_cast<std::size_t>(q)].x);
}

TEST_CASE("leader: too close to stop behind it, the minimum-risk stop with reason leader-gap") {
  const PlannerModel& m = model();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  // 6 m/s, a stopped car 5 m ahead (bumper gap ~0.5 m): no strategy keeps the gap, nor recovers it.
  std::vector<WorldObject> objs = {object_on(m.ego_path(), 25.0, 0.0, 0.0, 41)};
  plan(m, ws, snapshot(ego_at(20.0, 6.0), objs, 0.0), Clock::time_point::max(), &r);
  CHECK(r.leader_id == 41);
  CHECK(r.reason == PlanReason::kLeaderGap);
  CHECK(r.status == PlanStatus::kFallbackStop);
  CHECK(std::string(to_string(PlanReason::kLeaderGap)) == "leader-gap");
}

TEST_CASE("leader: bad follow options name their field") {
  auto refused = [](auto edit) {
    PlannerSpec s = leader_spec(true);
    edit(s.follow);
    const auto m = PlannerModel::create(s);
    return m ? std::string() : m.error().message;
  };
  CHECK(refused([](FollowOptions& f) { f.gap = -1.0; }).find("follow.gap") != std::string::npos);
  CHECK(refused([](FollowOptions& f) { f.ego_decel = 100.0; }).find("follow.ego_decel") != std::string::npos);
  CHECK(refused([](FollowOptions& f) { f.leader_decel = 0.0; }).find("follow.leader_decel") != std::string::npos);
  CHECK(refused([](FollowOptions& f) { f.response = std::nan(""); }).find("follow.response") != std::string::npos);
  CHECK(refused([](FollowOptions& f) { f.range = 0.0; }).find("follow.range") != std::string::npos);
  CHECK(refused([](FollowOptions& f) { f.max_lateral = -1.0; }).find("follow.max_lateral") != std::string::npos);
  CHECK(refused([](FollowOptions& f) { f.recover_time = -1.0; }).find("follow.recover_time") != std::string::npos);
  CHECK(refused([](FollowOptions&) {}).empty());
}

TEST_CASE("plan() allocates nothing with a leader: followed, too close, with a crossing car", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  const PlannerModel& m = model();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const int left = route_index(m, kArmSouthWest, Manoeuvre::kLeft);
  std::vector<WorldObject> objs = {object_on(m.ego_path(), 40.0, 2.0, 0.0, 1), object_on(m.route_path(left), 35.0, 6.0, 0.0, 2)};
  plan(m, ws, snapshot(ego_at(20.0, 5.0), objs), Clock::time_point::max(), &r);  // warm-up
  long allocations = 0;
  int followed = 0, too_close = 0;
  {
    gnep_testing::AllocationScope a;
    for (int c = 0; c < 20; ++c) {
      const bool close = c % 4 == 3;
      objs[0] = object_on(m.ego_path(), close ? 25.0 : 40.0 + 0.2 * c, close ? 0.0 : 2.0, 0.0, 1);
      plan(m, ws, snapshot(ego_at(20.0 + 0.3 * c, close ? 6.0 : 5.0), objs, 0.1 * c), Clock::time_point::max(), &r);
      followed += r.leader_id == 1 && strategy_plan(r.status);
      too_close += r.reason == PlanReason::kLeaderGap;
    }
    allocations = a.count();
  }
  CHECK(followed >= 10);
  CHECK(too_close >= 3);
  CHECK(allocations == 0);
}
