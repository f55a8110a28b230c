// Giving way (ArmSpec::give_way, IntersectionSpec::right_before_left, GiveWayOptions,
// docs/planner.md "Giving way"): the map's right of way for every pair of routes; in a closed loop
// the ego on a minor arm waits at its line for a car on the priority road (crossing or merging),
// from seeded starts and arrivals, and goes when a gap allows; right before left; the ego with the
// right of way plans as without rules, bit for bit; bad options refused; no allocation.
#include <gnep/model/scenarios.hpp>
#include <gnep/planner/planner.hpp>

#include "counting_allocator.hpp"
#include "planner/planner_fixtures.hpp"
#include "support/test_scale.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace gnep;
using planner_fixtures::snapshot;

namespace {

enum class Rules { kNone, kEgoMinor, kEgoMajor, kRightBeforeLeft };

PlannerSpec rules_spec(Rules rules) {
  PlannerSpec spec = planner_spec(paper_scenario(PaperCase::kSimultaneousCrossing, 30, 30)).value();
  spec.max_objects = 8;
  // The ego arrives on arm 0: minor with arms 0 and 2 giving way, major with arms 1 and 3.
  for (int k = 0; k < 4; ++k)
    spec.map.arms[static_cast<std::size_t>(k)].give_way =
        (rules == Rules::kEgoMinor && k % 2 == 0) || (rules == Rules::kEgoMajor && k % 2 == 1);
  spec.map.right_before_left = rules == Rules::kRightBeforeLeft;
  return spec;
}

// Each built on first use (a test case run alone builds only what it needs).
const PlannerModel& model(Rules rules) {
  static std::unique_ptr<PlannerModel> models[4];
  std::unique_ptr<PlannerModel>& m = models[static_cast<int>(rules)];
  if (!m) m = std::make_unique<PlannerModel>(std::move(PlannerModel::create(rules_spec(rules)).value()));
  return *m;
}

int route_index(const PlannerModel& m, int arm, Manoeuvre man) {
  for (int r = 0; r < m.num_routes(); ++r)
    if (m.route(r).route.from_arm == arm && m.route(r).route.manoeuvre == man) return r;
  FAIL("no route from arm " << arm);
  return -1;
}

double line_s(const PlannerModel& m) {
  const ArmSpec& arm = m.spec().map.arms[static_cast<std::size_t>(m.spec().ego.route.from_arm)];
  return arm.length - arm.stop_line;
}

struct Drive {
  bool front_past_line_in_way = false;  // the front crossed the line while the car was in its way, no gap accepted
  bool both_in_zone = false;            // the two footprints' centres within the zone at once
  bool waited = false;                  // at rest with the front within reach of the line
  bool seen_before_line = false;        // the car was on the map before the ego's front crossed its line
  int yield_cycles = 0, gap_cycles = 0, gap_plans = 0, give_way_plans = 0, fallback = 0, committed = 0;  // fallback: while yielding
  double final_front = 0.0;
  double min_gap_time = 1e300;  // where a gap was accepted: the car's arrival at the zone minus the ego's clearing [s]
  double worst_jerk = 0.0;  // executed, |a_{k+1} - a_k| / dt, on give-way stops and the cycle after one [m/s^3]
};

// The ego driven along its plans (each cycle to the plan's point at 0.1 s) from (s, v), 25 s, and
// a car at constant speed v_car on route `route` from arc length s_car (it does not react).
Drive drive(const PlannerModel& m, double s, double v, int route, double s_car, double v_car) {
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const PlannerRoute& pr = m.route(route);
  const ReferencePath& car_path = m.route_path(route);
  const double half_ego = 0.5 * m.spec().ego.vehicle.length, half_car = 0.5 * m.spec().human.vehicle.length;
  const double car_end = pr.merge ? std::min(pr.zone.b_exit, pr.zone.b_enter + m.spec().give_way.merge_length) : pr.zone.b_exit;
  const double line = line_s(m);
  EgoPose ego = planner_fixtures::ego_on(m.ego_path(), s, v);
  Drive out;
  double gap_accepted_at = -1.0;  // when the front crossed the line on an accepted gap [s]
  bool last_give_way = false;
  for (int c = 0; c < 250; ++c) {
    const double t = 0.1 * c, sc = s_car + v_car * t;
    std::vector<WorldObject> objects;  // the car, from when it enters the map until it leaves it
    if (sc >= 1.0 && sc < car_path.length() - 15.0) objects.push_back(planner_fixtures::object_on(car_path, sc, v_car, 0.0, 5));
    plan(m, ws, snapshot(ego, objects, t), Clock::time_point::max(), &r);
    INFO("cycle " << c << ": " << to_string(r.status) << " / " << to_string(r.reason) << ", give way " << to_string(r.give_way)
                  << ", ego s " << r.ego_s << " v " << ego.v << ", car s " << sc << ", drivability " << static_cast<int>(r.drivability.limit)
                  << " at " << r.drivability.sample << ": " << r.drivability.value << " / " << r.drivability.bound);
    REQUIRE(r.has_ego_plan);
    REQUIRE(r.ego.num_points >= 2);
    const bool car_cleared = sc + v_car * 0.1 - half_car >= car_end;  // by the next cycle
    const bool car_present = !objects.empty();
    out.yield_cycles += r.give_way == GiveWayState::kYield;
    out.gap_cycles += r.give_way == GiveWayState::kGap || r.give_way == GiveWayState::kGapPlan;
    out.gap_plans += r.give_way == GiveWayState::kGapPlan;
    out.give_way_plans += r.status == PlanStatus::kGiveWay;
    out.committed += r.give_way == GiveWayState::kCommitted;
    out.fallback += r.give_way == GiveWayState::kYield &&  // the wait is the planned stop, not a fallback
                    (r.status == PlanStatus::kFallbackStop || r.status == PlanStatus::kFallbackClear);
    const double front = r.ego_s + half_ego;
    if (ego.v < 0.1 && front >= line - m.spec().stop_sign.reach && front <= line) out.waited = true;
    const TrajectoryPoint& next = r.ego.points[1];
    if (r.status == PlanStatus::kGiveWay || last_give_way) out.worst_jerk = std::max(out.worst_jerk, std::fabs(next.a - ego.a) / 0.1);
    last_give_way = r.status == PlanStatus::kGiveWay;
    const double next_front = front + next.s;
    if (front <= line && car_present) out.seen_before_line = true;
    if (front <= line && next_front > line && car_present && !car_cleared) {
      // A gap accepted, the car not in the planner's view yet (too far in time to match), or seen
      // too late to stop at the line (committed): the ego must then clear the zone before the car
      // comes (min_gap_time). Waiting for it: the front must not pass.
      if (r.give_way == GiveWayState::kYield) out.front_past_line_in_way = true;
      if (r.give_way == GiveWayState::kGapPlan) CHECK(r.status == PlanStatus::kChecked);
      else gap_accepted_at = t;
    }
    // The ego's centre between its zone's limits, and the car's.
    const bool ego_in = r.ego_s > pr.ego_stop_limit && r.ego_s < pr.give_way_end;
    const bool car_in = sc + half_car > pr.zone.b_enter && sc - half_car < car_end;
    out.both_in_zone = out.both_in_zone || (ego_in && car_in);
    if (gap_accepted_at >= 0.0 && r.ego_s >= pr.give_way_end) {  // the ego has cleared: how long before the car came
      const double t_car_in = s_car + half_car >= pr.zone.b_enter ? 0.0 : (pr.zone.b_enter - half_car - s_car) / v_car;
      out.min_gap_time = std::min(out.min_gap_time, t_car_in - t);
      gap_accepted_at = -1.0;
    }
    out.final_front = front;
    ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
  }
  return out;
}

}  // namespace

TEST_CASE("give way: the map's right of way between every pair of routes, by its rules") {
  IntersectionSpec spec;
  const Intersection none = Intersection::create(spec).value();
  CHECK_FALSE(none.has_rules());
  for (int k : {0, 2}) spec.arms[static_cast<std::size_t>(k)].give_way = true;
  const Intersection priority = Intersection::create(spec).value();
  IntersectionSpec rbl_spec;
  rbl_spec.right_before_left = true;
  const Intersection rbl = Intersection::create(rbl_spec).value();
  CHECK(priority.has_rules());
  CHECK(rbl.has_rules());
  const Manoeuvre L = Manoeuvre::kLeft, S = Manoeuvre::kStraight, R = Manoeuvre::kRight;
  // The priority road (arms 1 and 3) over the minor arms, whatever the manoeuvres.
  for (Manoeuvre a : {L, S, R})
    for (Manoeuvre b : {L, S, R}) {
      CHECK(priority.right_of_way(Route{0, a}, Route{1, b}) == RightOfWay::kSecond);
      CHECK(priority.right_of_way(Route{3, a}, Route{2, b}) == RightOfWay::kFirst);
      CHECK(none.right_of_way(Route{0, a}, Route{1, b}) == RightOfWay::kNone);
      // Right before left: arm 1 is on arm 0's right (a right turn from arm 0 leaves by it).
      CHECK(rbl.right_of_way(Route{0, a}, Route{1, b}) == RightOfWay::kSecond);
      CHECK(rbl.right_of_way(Route{0, a}, Route{3, b}) == RightOfWay::kFirst);
    }
  // Equal rank, opposite arms: a left turn gives way to the oncoming straight or right turn.
  for (const Intersection* x : {&priority, &rbl}) {
    CHECK(x->right_of_way(Route{0, L}, Route{2, S}) == RightOfWay::kSecond);
    CHECK(x->right_of_way(Route{0, L}, Route{2, R}) == RightOfWay::kSecond);
    CHECK(x->right_of_way(Route{0, S}, Route{2, L}) == RightOfWay::kFirst);
    CHECK(x->right_of_way(Route{0, L}, Route{2, L}) == RightOfWay::kNone);  // the paper's pair: the game decides
    CHECK(x->right_of_way(Route{0, S}, Route{2, S}) == RightOfWay::kNone);
  }
  CHECK(priority.right_of_way(Route{1, L}, Route{3, S}) == RightOfWay::kSecond);
  // Antisymmetric for all 12 x 12 route pairs on all three maps; the same arm: no rule.
  auto mirror = [](RightOfWay r) {
    return r == RightOfWay::kFirst ? RightOfWay::kSecond : r == RightOfWay::kSecond ? RightOfWay::kFirst : r;
  };
  for (const Intersection* x : {&none, &priority, &rbl})
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const Route a{i / 3, static_cast<Manoeuvre>(i % 3)}, b{j / 3, static_cast<Manoeuvre>(j % 3)};
        CHECK(x->right_of_way(a, b) == mirror(x->right_of_way(b, a)));
        if (a.from_arm == b.from_arm) CHECK(x->right_of_way(a, b) == RightOfWay::kNone);
      }
  CHECK(std::string(to_string(RightOfWay::kSecond)) == "second");
}

TEST_CASE("give way: the planner's routes carry who has the right of way over the ego") {
  const PlannerModel &minor = model(Rules::kEgoMinor), &major = model(Rules::kEgoMajor), &free = model(Rules::kNone);
  int second = 0, merges = 0;
  for (int r = 0; r < minor.num_routes(); ++r) {
    const PlannerRoute& p = minor.route(r);
    CHECK(free.route(r).right_of_way == RightOfWay::kNone);
    if (p.route.from_arm % 2 == 1) CHECK(p.right_of_way == RightOfWay::kSecond);
    if (p.route.from_arm % 2 == 1) CHECK(major.route(r).right_of_way == RightOfWay::kFirst);
    second += p.right_of_way == RightOfWay::kSecond;
    merges += p.merge;
    CHECK(p.give_way_end <= p.ego_zone_end);
    CHECK(p.give_way_end > p.ego_stop_limit);
  }
  CHECK(second >= 4);
  CHECK(merges >= 1);  // arm 1 straight leaves by the ego's exit arm 3
  CHECK(minor.route(route_index(minor, 1, Manoeuvre::kStraight)).merge);
  CHECK_FALSE(minor.route(route_index(minor, 3, Manoeuvre::kStraight)).merge);
}

TEST_CASE("give way: a car on the priority road arriving with the ego: the ego waits at its line, then goes (40 seeded drives)") {
  const PlannerModel& m = model(Rules::kEgoMinor);
  std::mt19937_64 rng(1616);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int waited = 0, seen = 0;
  const int drives = gnep_testing::scaled(40, 10);  // GNEP_TEST_SCALE: tests/support/test_scale.hpp
  for (int i = 0; i < drives; ++i) {
    // A car crossing (arm 3 straight) or merging into the ego's exit (arm 1 straight), 6-12 m/s,
    // reaching its zone within +-2 s of the ego's unhindered arrival (it enters the map at its arm's end).
    const int route = route_index(m, i % 2 == 0 ? 3 : 1, Manoeuvre::kStraight);
    const double s = 5.0 + 25.0 * u(rng), v = 4.0 + 3.0 * u(rng);
    const double v_car = 6.0 + 6.0 * u(rng);
    const double t_ego = (m.route(route).ego_stop_limit - s) / v;
    const double t_car = std::max(0.5, t_ego + 4.0 * u(rng) - 2.0);
    const double s_car = m.route(route).zone.b_enter - 0.5 * m.spec().human.vehicle.length - v_car * t_car;
    INFO("drive " << i << ": route " << route << ", ego from " << s << " at " << v << ", car from " << s_car << " at " << v_car);
    const Drive d = drive(m, s, v, route, s_car, v_car);  // (it enters the map at arc length 1 m)
    CAPTURE(i, route, s, v, v_car, t_car, d.worst_jerk, d.yield_cycles, d.give_way_plans, d.fallback, d.committed, d.final_front,
            d.min_gap_time);
    CHECK_FALSE(d.front_past_line_in_way);
    if (d.seen_before_line) {  // (a car that appears when the ego is in the junction: no rule to keep)
      CHECK_FALSE(d.both_in_zone);
      CHECK(d.committed == 0);  // never too late to wait at the line
      if (d.min_gap_time < 1e300) CHECK(d.min_gap_time >= m.spec().give_way.clear_margin - 0.3);
      CHECK(d.worst_jerk <= m.spec().ego.vehicle.limits.j_lon_max * 1.01);  // the stop, and the handover out of it
      ++seen;
    }
    CHECK(d.fallback == 0);
    CHECK(d.final_front > line_s(m) + 10.0);  // then through the junction and on
    waited += d.waited;
  }
  CHECK(seen * 4 >= drives * 3);
  CHECK(waited * 4 >= drives);
}

TEST_CASE("give way: a car on the priority road arriving later: a gap taken where the ego clears by the margin (20 seeded drives)") {
  const PlannerModel& m = model(Rules::kEgoMinor);
  std::mt19937_64 rng(1617);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int gaps = 0, gap_plans = 0;
  for (int i = 0; i < 20; ++i) {
    const int route = route_index(m, 3, Manoeuvre::kStraight);
    const double s = 15.0 + 15.0 * u(rng), v = 5.0 + 2.0 * u(rng), v_car = 4.0 + 4.0 * u(rng);
    const double t_car = (m.route(route).ego_stop_limit - s) / v + 5.0 + 6.0 * u(rng);
    const double s_car = m.route(route).zone.b_enter - 0.5 * m.spec().human.vehicle.length - v_car * t_car;
    const Drive d = drive(m, s, v, route, s_car, v_car);
    CAPTURE(i, s, v, v_car, t_car, d.gap_cycles, d.yield_cycles, d.committed, d.min_gap_time, d.seen_before_line);
    CHECK_FALSE(d.front_past_line_in_way);
    CHECK_FALSE(d.both_in_zone);
    // A gap taken keeps the margin; a car seen too late to stop for (committed) is still cleared.
    if (d.min_gap_time < 1e300) CHECK(d.min_gap_time >= (d.committed > 0 ? 0.0 : m.spec().give_way.clear_margin - 0.3));
    gaps += d.min_gap_time < 1e300;
    gap_plans += d.gap_plans > 0;
  }
  CHECK(gaps >= 5);
  CHECK(gap_plans >= 1);  // where the game's plan was too slow for the gap, another of its strategies took it
}

TEST_CASE("give way: a car far away on the priority road is a gap: no stop") {
  const PlannerModel& m = model(Rules::kEgoMinor);
  const int route = route_index(m, 3, Manoeuvre::kStraight);
  const Drive d = drive(m, 20.0, 7.0, route, 1.0, 3.0);  // 60+ m away at 3 m/s: 19 s from its zone
  CAPTURE(d.min_gap_time, d.yield_cycles, d.gap_cycles);
  CHECK(d.gap_cycles > 0);
  CHECK(d.min_gap_time >= m.spec().give_way.clear_margin - 0.3);  // it cleared the zone that long before the car came
  CHECK_FALSE(d.waited);
  CHECK(d.give_way_plans == 0);
  CHECK_FALSE(d.both_in_zone);
  CHECK(d.final_front > line_s(m) + 10.0);
}

TEST_CASE("give way: right before left: the car from the right is waited for, the car from the left is not") {
  const PlannerModel& m = model(Rules::kRightBeforeLeft);
  // Both reach their zone 0.5 s after the ego would, at 8 m/s: from arm 1 (the ego's right) and arm 3.
  for (int arm : {1, 3}) {
    const int route = route_index(m, arm, Manoeuvre::kStraight);
    const double s = 15.0, v = 6.0, v_car = 8.0;
    const double t_car = (m.route(route).ego_stop_limit - s) / v + 0.5;
    const double s_car = m.route(route).zone.b_enter - 0.5 * m.spec().human.vehicle.length - v_car * t_car;
    const Drive d = drive(m, s, v, route, std::max(s_car, 1.0), v_car);
    CAPTURE(arm, d.yield_cycles, d.give_way_plans, d.waited);
    if (arm == 1) {
      CHECK(d.give_way_plans > 0);
      CHECK_FALSE(d.front_past_line_in_way);
    } else {
      CHECK(d.yield_cycles == 0);  // the ego has the right of way: the game decides
    }
    CHECK_FALSE(d.both_in_zone);
  }
}

TEST_CASE("give way: the ego with the right of way plans as without rules, bit for bit") {
  const PlannerModel &major = model(Rules::kEgoMajor), &free = model(Rules::kNone);
  auto ws_a = major.create_workspace(1).value(), ws_b = free.create_workspace(1).value();
  PlanResult a = major.create_result(), b = free.create_result();
  const ReferencePath& car = major.route_path(route_index(major, 2, Manoeuvre::kStraight));
  EgoPose ego = planner_fixtures::ego_on(major.ego_path(), 15.0, 6.0);
  for (int c = 0; c < 60; ++c) {
    const std::vector<WorldObject> objects = {planner_fixtures::object_on(car, 20.0 + 0.7 * c, 7.0, 0.0, 3)};
    plan(major, ws_a, snapshot(ego, objects, 0.1 * c), Clock::time_point::max(), &a);
    plan(free, ws_b, snapshot(ego, objects, 0.1 * c), Clock::time_point::max(), &b);
    REQUIRE(a.status == b.status);
    CHECK(a.give_way == GiveWayState::kNone);
    REQUIRE(a.ego.num_points == b.ego.num_points);
    for (int q = 0; q < a.ego.num_points; ++q) {
      REQUIRE(a.ego.points[static_cast<std::size_t>(q)].x == b.ego.points[static_cast<std::size_t>(q)].x);
      REQUIRE(a.ego.points[static_cast<std::size_t>(q)].v == b.ego.points[static_cast<std::size_t>(q)].v);
    }
    const TrajectoryPoint& next = a.ego.points[1];
    ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
  }
  CHECK(std::string(to_string(GiveWayState::kYield)) == "yield");
  CHECK(std::string(to_string(PlanStatus::kGiveWay)) == "give-way");
}

TEST_CASE("give way: bad options and maps are refused, naming the field") {
  auto refused = [](auto edit) {
    PlannerSpec s = rules_spec(Rules::kEgoMinor);
    edit(s);
    const auto m = PlannerModel::create(s);
    return m ? std::string() : m.error().message;
  };
  CHECK(refused([](PlannerSpec& s) { s.give_way.clear_margin = -1.0; }).find("give_way.clear_margin") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.give_way.min_speed = 0.0; }).find("give_way.min_speed") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.give_way.merge_length = std::nan(""); }).find("give_way.merge_length") != std::string::npos);
  CHECK(refused([](PlannerSpec& s) { s.map.arms[0].stop_line = 2.0; }).find("arms[0].stop_line") != std::string::npos);
  CHECK(refused([](PlannerSpec&) {}).empty());
}

TEST_CASE("plan() allocates nothing while giving way: approaching, waiting, going", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  const PlannerModel& m = model(Rules::kEgoMinor);
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const int route = route_index(m, 3, Manoeuvre::kStraight);
  const ReferencePath& car = m.route_path(route);
  // The car reaches the crossing with the ego (a drive of the seeded test that waits at the line).
  const double s_car = 10.27, v_car = 8.59;
  std::vector<WorldObject> objs = {planner_fixtures::object_on(car, s_car, v_car, 0.0, 4)};
  EgoPose ego = planner_fixtures::ego_on(m.ego_path(), 28.25, 5.58);
  plan(m, ws, snapshot(ego, objs, 0.0), Clock::time_point::max(), &r);  // warm-up
  long allocations = 0;
  int yield = 0, plans = 0;
  {
    gnep_testing::AllocationScope a;
    for (int c = 1; c < 150; ++c) {
      const TrajectoryPoint& next = r.ego.points[1];
      ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
      objs[0] = planner_fixtures::object_on(car, std::min(s_car + 0.1 * v_car * c, car.length() - 16.0), v_car, 0.0, 4);
      plan(m, ws, snapshot(ego, objs, 0.1 * c), Clock::time_point::max(), &r);
      yield += r.give_way == GiveWayState::kYield;
      plans += r.status == PlanStatus::kGiveWay;
    }
    allocations = a.count();
  }
  CHECK(yield >= 5);
  CHECK(plans >= 5);
  CHECK(allocations == 0);
}
