// The simulation's parts: the kinematic car respects its limits, the human model is seeded and
// behaves like a driver (slows for the turn, yields when it must, wanders laterally within
// bounds), and the plan follower tracks a plan.
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/human_driver.hpp"
#include "gnep_sim/kinematic_car.hpp"
#include "gnep_sim/plan.hpp"
#include "gnep_sim/scenario.hpp"
#include "gnep_sim/setup_cache.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>

using namespace gnep_sim;

namespace {
struct Paths {
  gnep::Intersection x;
  gnep::ReferencePath ego, opp;
};
Paths paths(const SimScenario& sc) {
  Paths p{gnep::Intersection::create(sc.game.intersection).value(), {}, {}};
  p.ego = p.x.reference_path(sc.game.agents[0].route).value();
  p.opp = p.x.reference_path(sc.game.agents[1].route).value();
  return p;
}
}  // namespace

TEST_CASE("kinematic car: acceleration, speed and steering stay within the limits") {
  const SimScenario sc = paper_case(1);
  const Paths p = paths(sc);
  KinematicCar car(gnep::renault_zoe(), Actuators{});
  car.reset(p.ego, 60.0, 0.0, 5.0);
  const gnep::VehicleLimits lim = car.vehicle().limits;
  double v_prev = car.state().v, steer_prev = car.state().steer;
  for (int k = 0; k < 500; ++k) {
    const double cmd = (k / 50) % 2 == 0 ? 50.0 : -50.0;  // absurd commands
    car.step(cmd, (k % 7) - 3.0, 0.02);
    const CarState& s = car.state();
    REQUIRE(s.v >= 0.0);
    REQUIRE(s.v <= lim.v_max + 1e-9);
    REQUIRE(s.a <= lim.a_max + 1e-9);
    REQUIRE(s.a >= -lim.d_max - 1e-9);
    REQUIRE(std::fabs(s.v - v_prev) <= lim.d_max * 0.02 + 1e-9);  // no jump in speed
    REQUIRE(std::fabs(s.steer - steer_prev) <= Actuators{}.steer_rate_max * 0.02 + 1e-9);
    REQUIRE(std::fabs(s.steer) <= Actuators{}.steer_max + 1e-9);
    v_prev = s.v;
    steer_prev = s.steer;
  }
}

TEST_CASE("map matching recovers arc length and offset") {
  const SimScenario sc = paper_case(1);
  const Paths p = paths(sc);
  for (double s : {10.0, 95.0, 100.0, 104.0, 150.0}) {
    for (double d : {-0.5, 0.0, 0.4}) {
      const gnep::Vec2 w = p.ego.point(s, d);
      const Frenet f = project_local(p.ego, w.x(), w.y(), p.ego.at(s).yaw, s + 1.5);
      CHECK(f.s == Approx(s).margin(1e-3));
      CHECK(f.d == Approx(d).margin(1e-3));
    }
  }
}

namespace {
// Drives the human alone (the other car parked far away or at a given place) and returns its
// minimum speed in the turn, its maximum |lane offset| and whether it ever stopped.
struct HumanRun {
  double min_turn_speed = 1e9, max_offset = 0.0, min_speed = 1e9, final_s = 0.0;
  bool stopped_before_zone = false;
};
HumanRun drive_human(const SimScenario& sc, std::uint64_t seed, double other_s, double other_v) {
  const Paths p = paths(sc);
  const gnep::Vehicle car = gnep::renault_zoe();
  const ConflictIntervals zone = conflict_intervals(p.x, p.opp, car, p.ego, car);
  HumanDriver human(sc.human(1), p.opp, car, car, zone, seed);
  KinematicCar opp(car, Actuators{});
  opp.reset(p.opp, sc.game.agents[1].initial.s, 0.0, sc.game.agents[1].initial.v);
  Frenet f = project_local(p.opp, opp.state().x, opp.state().y, opp.state().yaw, sc.game.agents[1].initial.s);
  HumanRun r;
  double o_s = other_s;
  for (int k = 0; k < 700; ++k) {
    const DriverCommand c = human.step(k * 0.02, f, opp.state().v, o_s, other_v, 0.02);
    opp.step(c.accel, c.kappa, 0.02);
    o_s += other_v * 0.02;
    f = project_local(p.opp, opp.state().x, opp.state().y, opp.state().yaw, f.s);
    if (f.s > p.opp.turn_begin_s && f.s < p.opp.turn_end_s) r.min_turn_speed = std::min(r.min_turn_speed, opp.state().v);
    r.max_offset = std::max(r.max_offset, std::fabs(f.d));
    r.min_speed = std::min(r.min_speed, opp.state().v);
    if (opp.state().v < 0.05 && f.s < occupancy_begin(zone.self_enter, car)) r.stopped_before_zone = true;
  }
  r.final_s = f.s;
  return r;
}
}  // namespace

TEST_CASE("human driver: slows for the turn, wanders within bounds, and is reproducible by seed") {
  SimScenario sc = paper_case(2);
  sc.human(1).attentive = false;
  const HumanRun a = drive_human(sc, 7, 0.0, 0.0), b = drive_human(sc, 7, 0.0, 0.0), c = drive_human(sc, 8, 0.0, 0.0);
  CHECK(a.min_turn_speed == b.min_turn_speed);  // same seed, same run
  CHECK(a.final_s == b.final_s);
  CHECK(a.final_s != c.final_s);                // another seed, another run
  // Curve speed for 2 m/s^2 on the 6.7 m apex radius is 3.7 m/s; it never stops.
  CHECK(a.min_turn_speed < sc.human(1).desired_speed - 2.0);
  CHECK(a.min_turn_speed > 2.5);
  CHECK(a.min_speed > 2.5);
  CHECK(a.max_offset < 0.7);  // stays in its lane: (3.15 - 1.73) / 2 = 0.71 m of room
  CHECK(a.max_offset > 0.02);  // it does wander
}

TEST_CASE("human driver: a cautious human yields to a car that occupies the zone first") {
  SimScenario sc = paper_case(2);
  sc.human(1).assertiveness = 0.0;
  sc.human(1).critical_gap = 2.0;
  // The other car creeps through the zone for a long time: the human must wait for it.
  const HumanRun wait = drive_human(sc, 3, 94.0, 0.5);
  CHECK(wait.stopped_before_zone);
  sc.human(1).attentive = false;
  const HumanRun ignore = drive_human(sc, 3, 94.0, 0.5);
  CHECK_FALSE(ignore.stopped_before_zone);
}

TEST_CASE("plan follower tracks a constant-speed lane plan") {
  const SimScenario sc = paper_case(1);
  const Paths p = paths(sc);
  KinematicCar ego(gnep::renault_zoe(), Actuators{});
  ego.reset(p.ego, 20.0, 0.3, 4.0);  // starts 0.3 m off the lane centre and slower than the plan
  PlanFollower follower(p.ego);
  Frenet f = project_local(p.ego, ego.state().x, ego.state().y, ego.state().yaw, 20.0);
  Plan plan;
  for (int cycle = 0; cycle < 80; ++cycle) {
    speed_plan(p.ego, f.s, 6.0, 81, 0.1, [](double, double, double) { return 0.0; }, &plan);
    for (int k = 0; k < 5; ++k) {
      const DriverCommand c = follower.command(plan, k * 0.02, f, ego.state().v);
      ego.step(c.accel, c.kappa, 0.02);
      f = project_local(p.ego, ego.state().x, ego.state().y, ego.state().yaw, f.s);
    }
  }
  CHECK(ego.state().v == Approx(6.0).margin(0.1));
  CHECK(std::fabs(f.d) < 0.05);
}

TEST_CASE("planner cache key: every option the planner reads changes it (no stale model shared)") {
  // The Monte Carlo shares one PlannerModel per key (setup_cache.cpp): an option left out of the
  // key would let two specs differing in it share the first one's model.
  const gnep::PlannerSpec base = planner_spec(paper_case(1, GridSize::kMonteCarlo), GameSolverKind::kPso);
  const std::vector<std::function<void(gnep::PlannerSpec&)>> changes = {
      [](gnep::PlannerSpec& s) { s.safety.crawl_speed += 0.5; },
      [](gnep::PlannerSpec& s) { s.safety.yield = !s.safety.yield; },
      [](gnep::PlannerSpec& s) { s.safety.check_margin += 0.5; },
      [](gnep::PlannerSpec& s) { s.follow.enabled = !s.follow.enabled; },
      [](gnep::PlannerSpec& s) { s.follow.gap += 1.0; },
      [](gnep::PlannerSpec& s) { s.follow.recover_time += 1.0; },
      [](gnep::PlannerSpec& s) { s.stop_sign.obey = !s.stop_sign.obey; },
      [](gnep::PlannerSpec& s) { s.stop_sign.decel += 0.5; },
      [](gnep::PlannerSpec& s) { s.stop_sign.response += 0.1; },
      [](gnep::PlannerSpec& s) { s.give_way.obey = !s.give_way.obey; },
      [](gnep::PlannerSpec& s) { s.give_way.merge_length += 1.0; },
      [](gnep::PlannerSpec& s) { s.continuity.jerk = !s.continuity.jerk; },
      [](gnep::PlannerSpec& s) { s.selection.keep_order = !s.selection.keep_order; },
      [](gnep::PlannerSpec& s) { s.solver.threads = 3 - s.solver.threads; },
  };
  std::set<std::string> keys{planner_key(base)};
  for (std::size_t c = 0; c < changes.size(); ++c) {
    gnep::PlannerSpec s = base;
    changes[c](s);
    CAPTURE(c);
    CHECK(keys.insert(planner_key(s)).second);
  }
  CHECK(planner_key(base) == planner_key(gnep::PlannerSpec(base)));
}
