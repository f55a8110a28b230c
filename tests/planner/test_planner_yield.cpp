// The safety layer's stop (SafetyOptions::yield, PlanStatus::kYield, docs/planner.md "Yielding
// before the zone"): where no ego strategy keeps the margin to every hypothesis, the ego stops
// with its front before the first conflict zone while it still can, instead of driving the
// strategy of widest gap (which may come to rest in the zone: paper case 1 draws 525 and 743 of
// the car-seeded Monte Carlo). Seeded states by the hundred: the stop is drivable and ends before
// the zone; every other cycle plans bit for bit as without it; a plan that passed the check does
// not crawl into the zone (SafetyOptions::crawl_speed); at rest it holds; no allocation.
#include <gnep/model/scenarios.hpp>
#include <gnep/planner/drivability.hpp>
#include <gnep/planner/planner.hpp>

#include "counting_allocator.hpp"
#include "planner/planner_fixtures.hpp"
#include "support/test_scale.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

using namespace gnep;
using planner_fixtures::snapshot;

namespace {

PlannerSpec yield_spec(bool yield) {
  PlannerSpec spec = planner_spec(paper_scenario(PaperCase::kSimultaneousCrossing, 30, 30)).value();
  spec.max_objects = 8;
  spec.safety.yield = yield;
  return spec;
}

const PlannerModel& model(bool yield) {
  static std::unique_ptr<PlannerModel> models[2];
  std::unique_ptr<PlannerModel>& m = models[yield ? 1 : 0];
  if (!m) m = std::make_unique<PlannerModel>(std::move(PlannerModel::create(yield_spec(yield)).value()));
  return *m;
}

// The paper case 1 human's route (from the arm opposite the ego's, turning left).
int human_route(const PlannerModel& m) {
  const Route want = paper_scenario(PaperCase::kSimultaneousCrossing, 30, 30).agents[1].route;
  for (int r = 0; r < m.num_routes(); ++r)
    if (m.route(r).route.from_arm == want.from_arm && m.route(r).route.manoeuvre == want.manoeuvre) return r;
  FAIL("no route of the paper's human");
  return -1;
}

bool same_plan(const PlanResult& a, const PlanResult& b) {
  if (a.status != b.status || a.ego_strategy != b.ego_strategy || a.ego.num_points != b.ego.num_points) return false;
  for (int q = 0; q < a.ego.num_points; ++q) {
    const TrajectoryPoint &p = a.ego.points[static_cast<std::size_t>(q)], &r = b.ego.points[static_cast<std::size_t>(q)];
    if (p.x != r.x || p.y != r.y || p.v != r.v || p.a != r.a || p.t != r.t) return false;
  }
  return true;
}

double max_jerk(const PlannedTrajectory& p) {
  double j = 0.0;
  for (int q = 1; q < p.num_points; ++q) {
    const TrajectoryPoint &a = p.points[static_cast<std::size_t>(q - 1)], &b = p.points[static_cast<std::size_t>(q)];
    j = std::max(j, std::fabs(b.a - a.a) / (b.t - a.t));
  }
  return j;
}

}  // namespace

TEST_CASE("yield: seeded states near the zone, the stop ends before it and is drivable, all else as without it") {
  const PlannerModel& on = model(true);
  const PlannerModel& off = model(false);
  const int route = human_route(on);
  const PlannerRoute& pr = on.route(route);
  const ReferencePath& human = on.route_path(route);
  auto ws_on = on.create_workspace(1).value();
  auto ws_off = off.create_workspace(1).value();
  PlanResult a = on.create_result(), b = off.create_result();
  const VehicleLimits& lim = on.spec().ego.vehicle.limits;
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = gnep_testing::scaled(400, 100);
  int yields = 0, same = 0, passing = 0;
  for (int i = 0; i < n; ++i) {
    // The ego up to 8 m before its front reaches the zone, the human up to 10 m before its own.
    const double ego_s = pr.ego_stop_limit - 8.0 * u(rng), ego_v = 4.0 * u(rng), ego_a = -1.0 + 2.0 * u(rng);
    const double h_s = pr.zone.b_enter - 2.5 - 10.0 * u(rng), h_v = 4.0 * u(rng), h_a = -0.5 + 2.0 * u(rng);
    const std::vector<WorldObject> objs = {planner_fixtures::object_on(human, h_s, h_v, h_a, 7)};
    const EgoPose ego = planner_fixtures::ego_on(on.ego_path(), ego_s, ego_v, ego_a);
    const double t = 100.0 * i;  // each state a new drive (the workspaces' memory starts over)
    plan(on, ws_on, snapshot(ego, objs, t), Clock::time_point::max(), &a);
    plan(off, ws_off, snapshot(ego, objs, t), Clock::time_point::max(), &b);
    CAPTURE(i, ego_s, ego_v, ego_a, h_s, h_v, h_a, to_string(a.status), to_string(b.status));
    REQUIRE(b.status != PlanStatus::kYield);
    if (a.status != PlanStatus::kYield) {
      REQUIRE(same_plan(a, b));  // the stop replaces only a cycle whose check failed
      ++same;
      // A plan that passed the check does not crawl into the zone: inside it at the end of the
      // check (3 s) only at crawl_speed or faster.
      const SafetyOptions& so = on.spec().safety;
      const int at = static_cast<int>(std::lround(so.check_horizon / on.spec().horizon.dt));
      const bool passed = a.safety_passed;
      if (passed) CHECK(a.safety_gap >= so.check_margin);
      if (passed && at < a.ego.num_points) {
        const TrajectoryPoint& p = a.ego.points[static_cast<std::size_t>(at)];
        const double s_at = a.ego_s + p.s;
        CAPTURE(s_at, pr.ego_stop_limit, pr.ego_zone_end, a.safety_gap);
        if (s_at > pr.ego_stop_limit + 1e-6 && s_at < pr.ego_zone_end) CHECK(p.v >= so.crawl_speed - 1e-9);
        ++passing;
      }
      continue;
    }
    ++yields;
    // What it replaced: a strategy plan of the game below the margin (the widest gap).
    const bool strategy = b.status == PlanStatus::kEquilibrium || b.status == PlanStatus::kChecked ||
                          b.status == PlanStatus::kEvade;
    REQUIRE(strategy);
    CHECK_FALSE(b.safety_passed);
    CHECK_FALSE(a.safety_passed);
    CHECK(a.reason == PlanReason::kUnsafe);
    CHECK(a.ego_strategy == -1);
    CHECK(a.checked);
    // A stop to rest, the front before the zone, within the comfort limits.
    REQUIRE(a.ego.num_points >= 2);
    const TrajectoryPoint& last = a.ego.points[static_cast<std::size_t>(a.ego.num_points - 1)];
    CHECK(last.v == 0.0);
    CHECK(a.ego_s + last.s <= pr.ego_stop_limit + 1e-6);
    CHECK(check_published(on, a).drivable());
    CHECK(max_jerk(a.ego) <= lim.j_lon_max * 1.0001);
    for (int q = 1; q < a.ego.num_points; ++q) REQUIRE(a.ego.points[static_cast<std::size_t>(q)].v <= a.ego.points[static_cast<std::size_t>(q - 1)].v + 1e-9 + 0.1 * std::max(0.0, ego_a));
  }
  INFO("yields " << yields << " of " << n << ", plans that passed the check " << passing);
  CHECK(yields >= n / 40);
  CHECK(same >= n / 2);
  CHECK(passing >= n / 4);
}

TEST_CASE("yield: at rest just before the zone with the human starting, the ego holds, without the rule it moves in") {
  const PlannerModel& on = model(true);
  const int route = human_route(on);
  const PlannerRoute& pr = on.route(route);
  const ReferencePath& human = on.route_path(route);
  auto ws = on.create_workspace(1).value();
  PlanResult r = on.create_result();
  // Paper case 1 draw 196 (car-seeded): both at rest, the ego 0.2 m past where it meant to stop.
  const std::vector<WorldObject> objs = {planner_fixtures::object_on(human, pr.zone.b_enter - 4.0, 0.3, 1.0, 7)};
  const EgoPose ego = planner_fixtures::ego_on(on.ego_path(), pr.ego_stop_limit - 0.3, 0.0, 0.0);
  plan(on, ws, snapshot(ego, objs, 0.0), Clock::time_point::max(), &r);
  CAPTURE(to_string(r.status), r.safety_gap);
  REQUIRE(r.status == PlanStatus::kYield);
  const TrajectoryPoint& last = r.ego.points[static_cast<std::size_t>(r.ego.num_points - 1)];
  CHECK(last.s < 1e-6);  // it stays where it is
  CHECK(last.v == 0.0);
  // Without the rule, the widest-gap strategy of this state moves into the zone.
  const PlannerModel& off = model(false);
  auto ws_off = off.create_workspace(1).value();
  PlanResult b = off.create_result();
  plan(off, ws_off, snapshot(ego, objs, 0.0), Clock::time_point::max(), &b);
  CAPTURE(to_string(b.status));
  CHECK(b.status != PlanStatus::kYield);
  CHECK(b.ego.points[static_cast<std::size_t>(b.ego.num_points - 1)].s > 0.3);
  CHECK(std::string(to_string(PlanStatus::kYield)) == "yield");
}

TEST_CASE("plan() allocates nothing while yielding before the zone", "[alloc]") {
#ifdef GNEP_SANITIZED
  WARN("skipped under sanitizers: they replace the allocator");
  return;
#endif
  const PlannerModel& m = model(true);
  const int route = human_route(m);
  const PlannerRoute& pr = m.route(route);
  const ReferencePath& human = m.route_path(route);
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  std::vector<WorldObject> objs = {planner_fixtures::object_on(human, pr.zone.b_enter - 4.0, 0.3, 1.0, 7)};
  EgoPose ego = planner_fixtures::ego_on(m.ego_path(), pr.ego_stop_limit - 3.0, 2.2, 0.4);
  plan(m, ws, snapshot(ego, objs, 0.0), Clock::time_point::max(), &r);  // warm-up
  long allocations = 0;
  int yields = 0;
  {
    gnep_testing::AllocationScope scope;
    for (int c = 1; c < 40; ++c) {
      const TrajectoryPoint& next = r.ego.points[std::min(1, r.ego.num_points - 1)];
      ego = EgoPose{true, next.x, next.y, next.yaw, next.v, next.a};
      objs[0] = planner_fixtures::object_on(human, pr.zone.b_enter - 4.0 + 0.03 * c, 0.3 + 0.1 * c, 1.0, 7);
      plan(m, ws, snapshot(ego, objs, 0.1 * c), Clock::time_point::max(), &r);
      yields += r.status == PlanStatus::kYield;
    }
    allocations = scope.count();
  }
  CHECK(yields >= 3);
  CHECK(allocations == 0);
}
