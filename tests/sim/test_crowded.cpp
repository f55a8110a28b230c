// gnep-sim with more than two cars: the crowded built-ins, the human model reacting to every car
// (the same decisions when the others do not matter, the right-hand rule between humans at a
// standstill, car following), the rule baselines against every car, the deadlock and order-flip
// counters, and a short seeded Monte Carlo of three-cars and four-cars with every planner.
#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/human_driver.hpp"
#include "gnep_sim/monte_carlo.hpp"
#include "gnep_sim/rule_planners.hpp"
#include "gnep_sim/scenario.hpp"
#include "gnep_sim/scenario_json.hpp"
#include "gnep_sim/traffic.hpp"
#include "gnep_sim/traffic_metrics.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace gnep_sim;

TEST_CASE("crowded built-ins: Ego and Opp as in the paper case, one human per other car") {
  for (int which : {1, 2}) {
    const SimScenario two = paper_case(which, GridSize::kMonteCarlo);
    for (int cars : {3, 4}) {
      const SimScenario sc = crowded_case(which, cars, GridSize::kMonteCarlo);
      CHECK(sc.name == std::string(cars == 3 ? "three-cars" : "four-cars") + (which == 1 ? "" : "-case2"));
      REQUIRE(sc.cars() == cars);
      REQUIRE(sc.humans.size() == static_cast<std::size_t>(cars - 1));
      for (int i : {0, 1}) {
        CHECK(sc.game.agents[i].initial.s == two.game.agents[i].initial.s);
        CHECK(sc.game.agents[i].weights.time == two.game.agents[i].weights.time);
      }
      CHECK(sc.human(1).assertiveness == two.human(1).assertiveness);
      SimScenario named;
      REQUIRE(builtin_scenario(sc.name, GridSize::kMonteCarlo, &named));
      CHECK(named.cars() == cars);
    }
  }
  SimScenario none;
  CHECK_FALSE(builtin_scenario("five-cars", GridSize::kPaper, &none));
  CHECK_THROWS(crowded_case(1, 9));
}

TEST_CASE("perturbed: a crowded draw of Ego, Opp and Opp's human is the two-car draw, every car varies") {
  const SimScenario two = paper_case(1, GridSize::kMonteCarlo), four = crowded_case(1, 4, GridSize::kMonteCarlo);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const SimScenario a = perturbed(two, seed), b = perturbed(four, seed);
    for (int i : {0, 1}) {
      REQUIRE(a.game.agents[i].initial.s == b.game.agents[i].initial.s);
      REQUIRE(a.game.agents[i].initial.v == b.game.agents[i].initial.v);
    }
    REQUIRE(a.human(1).reaction_time == b.human(1).reaction_time);
    for (int i = 2; i < 4; ++i) {
      REQUIRE(std::fabs(b.game.agents[i].initial.s - four.game.agents[i].initial.s) <= four.ranges.opp_s);
      REQUIRE(std::fabs(b.human(i).desired_speed - four.human(i).desired_speed) <= four.ranges.desired_speed + 1e-12);
    }
  }
  CHECK(perturbed(four, 1).human(2).reaction_time != perturbed(four, 1).human(3).reaction_time);
}

TEST_CASE("traffic of four-cars: crossings, a merge ending with the turns, the arm on Ego's right") {
  const SimScenario sc = crowded_case(1, 4, GridSize::kMonteCarlo);
  const Traffic w = make_traffic(sc);
  REQUIRE(w.cars() == 4);
  CHECK(has_conflict(w.zone[0][1]));
  CHECK(has_conflict(w.zone[1][2]));
  // Ego (NE, left) and agent 2 (NW, straight) leave on the same arm: their zone ends with the turns
  // and then they share the lane.
  REQUIRE(has_conflict(w.zone[0][2]));
  CHECK(w.zone[0][2].self_exit <= w.paths[0].turn_end_s + 1e-9);
  CHECK(w.lane[0][2].shared);
  CHECK(w.from_right(0, 2));   // NW is on the right of a car arriving from NE
  CHECK_FALSE(w.from_right(0, 1));
  CHECK(w.from_right(2, 1));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (has_conflict(w.zone[i][j])) {  // each stop line before its zone, and not far before it
        CHECK(w.zone[i][j].self_stop < w.zone[i][j].self_enter);
        CHECK(w.zone[i][j].self_stop > w.zone[i][j].self_enter - 10.0);
      }
}

namespace {
// Human `agent` of `sc` driven with every other car scripted at constant speed from (s, v);
// returns its arc lengths over 14 s.
std::vector<double> drive(const SimScenario& sc, int agent, const std::vector<double>& s0, const std::vector<double>& v0,
                          std::uint64_t seed) {
  const Traffic w = make_traffic(sc);
  const gnep::AgentSpec& a = sc.game.agents[agent];
  HumanDriver human(sc.human(agent), w.paths[agent], a.vehicle, w.others_of(agent, sc), seed);
  KinematicCar car(a.vehicle, Actuators{});
  car.reset(w.paths[agent], a.initial.s, 0.0, a.initial.v);
  Frenet f = project_local(w.paths[agent], car.state().x, car.state().y, car.state().yaw, a.initial.s);
  std::vector<double> s = s0, out;
  for (int k = 0; k < 700; ++k) {
    const DriverCommand c = human.step(k * 0.02, f, car.state().v, s.data(), v0.data(), 0.02);
    car.step(c.accel, c.kappa, 0.02);
    for (std::size_t j = 0; j < s.size(); ++j) s[j] += v0[j] * 0.02;
    f = project_local(w.paths[agent], car.state().x, car.state().y, car.state().yaw, f.s);
    out.push_back(f.s);
  }
  return out;
}
}  // namespace

TEST_CASE("human driver: another car that meets it nowhere changes none of its decisions") {
  const SimScenario sc = paper_case(1, GridSize::kMonteCarlo);
  const Traffic w = make_traffic(sc);
  const gnep::Vehicle& v = sc.game.agents[1].vehicle;
  for (std::uint64_t seed : {1, 2, 3}) {
    HumanDriver one(sc.human(1), w.paths[1], v, v, w.zone[1][0], seed);
    std::vector<OtherCar> others = w.others_of(1, sc);
    others.push_back(OtherCar{v, swapped(w.zone[1][1]), SharedLane{}, true});  // no zone, no lane
    HumanDriver two(sc.human(1), w.paths[1], v, others, seed);
    KinematicCar car(v, Actuators{});
    car.reset(w.paths[1], 75.0, 0.0, 6.5);
    Frenet f = project_local(w.paths[1], car.state().x, car.state().y, car.state().yaw, 75.0);
    double ego_s = 72.0;
    for (int k = 0; k < 600; ++k) {
      const double s[2] = {ego_s, 50.0}, vv[2] = {6.0, 0.0};
      const DriverCommand a = one.step(k * 0.02, f, car.state().v, ego_s, 6.0, 0.02);
      const DriverCommand b = two.step(k * 0.02, f, car.state().v, s, vv, 0.02);
      REQUIRE(a.accel == b.accel);
      REQUIRE(a.kappa == b.kappa);
      REQUIRE(one.yielding() == two.yielding());
      car.step(a.accel, a.kappa, 0.02);
      ego_s += 6.0 * 0.02;
      f = project_local(w.paths[1], car.state().x, car.state().y, car.state().yaw, f.s);
    }
  }
}

TEST_CASE("human driver: between humans at a standstill the one from the right goes first") {
  SimScenario sc = crowded_case(1, 4, GridSize::kMonteCarlo);
  const Traffic w = make_traffic(sc);
  REQUIRE(w.from_right(2, 1));  // agent 1 (SW) is on agent 2's (NW) right
  for (int i = 1; i < 4; ++i) sc.human(i).accel_noise = 0.0;
  // Ego parked upstream, agent 3 far away: agent 2 meets agent 1 waiting at its line.
  const double line1 = w.zone[1][2].self_stop, line2 = w.zone[2][1].self_stop;
  const std::vector<double> s2 = drive(sc, 2, {0.0, line1, 0.0}, {0.0, 0.0, 0.0}, 5);
  CHECK(*std::max_element(s2.begin(), s2.end()) < occupancy_begin(w.zone[2][1].self_enter, sc.game.agents[2].vehicle));
  // Agent 1 meets agent 2 waiting at its line (from its left): it goes through.
  const std::vector<double> s1 = drive(sc, 1, {0.0, line2, 0.0}, {0.0, 0.0, 0.0}, 5);
  CHECK(s1.back() > occupancy_end(w.zone[1][2].self_exit, sc.game.agents[1].vehicle));
}

TEST_CASE("human driver: follows a car stopped ahead in its lane without touching it") {
  SimScenario sc = crowded_case(1, 6, GridSize::kMonteCarlo);  // agent 5: a second car on Opp's arm
  REQUIRE(sc.game.agents[5].route.from_arm == sc.game.agents[1].route.from_arm);
  const double leader = sc.game.agents[5].initial.s + 25.0;  // agent 1 parked there
  std::vector<double> s0(5, 0.0), v0(5, 0.0);
  s0[1] = leader;  // others of agent 5: agents 0, 1, 2, 3, 4
  const std::vector<double> s = drive(sc, 5, s0, v0, 9);
  const double bumpers = 0.5 * (sc.game.agents[5].vehicle.length + sc.game.agents[1].vehicle.length);
  const double closest = leader - *std::max_element(s.begin(), s.end()) - bumpers;
  CHECK(closest > 0.5);
  CHECK(closest < 6.0);  // it drove up to it
}

TEST_CASE("rule baselines: right-before-left yields to a car from the right that gap-acceptance goes ahead of") {
  const SimScenario sc = crowded_case(1, 3, GridSize::kMonteCarlo);
  const Traffic w = make_traffic(sc);
  RuleParams rp;
  rp.yield_horizon = 10.0;  // [s]
  std::vector<RuleOther> others;
  for (int j = 1; j < 3; ++j) others.push_back(RuleOther{sc.game.agents[j].vehicle, w.zone[0][j], w.from_right(0, j)});
  REQUIRE(others[1].from_right);
  auto input = [&](double right_s) {
    PlannerInput in;
    KinematicCar ego(sc.game.agents[0].vehicle, Actuators{}), a1(ego), a2(ego);
    ego.reset(w.paths[0], 80.0, 0.0, 6.0);
    a1.reset(w.paths[1], 150.0, 0.0, 6.0);  // Opp long gone
    a2.reset(w.paths[2], right_s, 0.0, 7.0);
    in.ego = ego.state();
    in.ego_f = {80.0, 0.0};
    in.num_others = 2;
    in.others[0] = a1.state();
    in.others_f[0] = {150.0, 0.0};
    in.others[1] = a2.state();
    in.others_f[1] = {right_s, 0.0};
    return in;
  };
  const PlannerInput in = input(35.0);  // at the zone in ~8.8 s: within the yield horizon, a gap for Ego
  Plan plan;
  RulePlanner gap(RuleKind::kGapAcceptance, rp, w.paths[0], sc.game.agents[0].vehicle, others);
  RulePlanner rbl(RuleKind::kRightBeforeLeft, rp, w.paths[0], sc.game.agents[0].vehicle, others);
  RulePlanner yield(RuleKind::kAlwaysYield, rp, w.paths[0], sc.game.agents[0].vehicle, others);
  CHECK(gap.plan(in, &plan).status == "go");
  CHECK(rbl.plan(in, &plan).status == "yield");
  CHECK(yield.plan(in, &plan).status == "yield");
  // The same car on the left side (not from the right): right-before-left accepts the gap.
  std::vector<RuleOther> left = others;
  left[1].from_right = false;
  RulePlanner rbl_left(RuleKind::kRightBeforeLeft, rp, w.paths[0], sc.game.agents[0].vehicle, left);
  CHECK(rbl_left.plan(in, &plan).status == "go");
}

TEST_CASE("deadlock and order-flip counters") {
  StandstillMeter m(0.1);
  for (int k = 0; k < 240; ++k) m.step(0.02, 2, false);  // 4.8 s: not yet
  CHECK(m.deadlocks() == 0);
  for (int k = 0; k < 20; ++k) m.step(0.02, 2, false);   // 5.2 s
  CHECK(m.deadlocks() == 1);
  for (int k = 0; k < 500; ++k) m.step(0.02, 2, false);  // the same episode
  CHECK(m.deadlocks() == 1);
  m.step(0.02, 2, true);
  for (int k = 0; k < 300; ++k) m.step(0.02, 1, false);  // a second one
  CHECK(m.deadlocks() == 2);
  for (int k = 0; k < 600; ++k) m.step(0.02, 0, false);  // everyone done: never a deadlock
  CHECK(m.deadlocks() == 2);
  CHECK(m.longest_s() == Approx(15.2).margin(0.05));

  OrderFlipCounter f;
  PlanResult r;
  r.num_players = 2;
  r.players[0] = {1, 1};   // the ego first
  r.players[1] = {2, -1};  // the road user first
  f.cycle(r);
  f.cycle(r);
  CHECK(f.flips() == 0);
  r.num_players = 1;
  r.players[0] = {2, 1};  // 2 flips (its last decided play said the road user first); 1 is not played
  f.cycle(r);
  CHECK(f.flips() == 1);
  r.players[0] = {2, 0};  // undecided: no flip, and the last decided order stays
  f.cycle(r);
  CHECK(f.flips() == 1);
  r.players[0] = {2, -1};  // a flip against its last decided order (1, two cycles ago)
  f.cycle(r);
  CHECK(f.flips() == 2);
  r.players[0] = {1, -1};  // 1 flips against the last cycle it was played in
  f.cycle(r);
  CHECK(f.flips() == 3);
}

TEST_CASE("scenario JSON: crowded bases, per-car overrides, and a bad cars list named") {
  const SimScenario a = crowded_case(1, 4);
  nlohmann::json j = scenario_to_json(a);
  REQUIRE(j.contains("cars"));
  REQUIRE(j["cars"].size() == 2);
  j.erase("grid_sizes");
  j["base"] = "four-cars";
  j["cars"][1]["initial"]["s"] = 70.0;
  j["cars"][0]["human"]["critical_gap"] = 2.5;
  const SimScenario b = scenario_from_json(j);
  CHECK(b.cars() == 4);
  CHECK(b.game.agents[3].initial.s == 70.0);
  CHECK(b.human(2).critical_gap == 2.5);
  CHECK(b.human(3).critical_gap == a.human(3).critical_gap);
  CHECK_FALSE(scenario_to_json(paper_case(1)).contains("cars"));  // two cars: as before
  nlohmann::json bad = {{"base", "three-cars"}, {"cars", {{{"initial", {{"s", 50.0}}}}, {{"initial", {{"s", 50.0}}}}}}};
  try {
    scenario_from_json(bad);
    FAIL("two entries for one extra car accepted");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("cars") != std::string::npos);
  }
  nlohmann::json typo = {{"base", "three-cars"}, {"cars", {{{"initail", {{"s", 50.0}}}}}}};
  CHECK_THROWS_WITH(scenario_from_json(typo), Catch::Contains("cars[0]"));
  nlohmann::json human = {{"base", "three-cars"}, {"cars", {{{"human", {{"critical_gap", -1.0}}}}}}};
  CHECK_THROWS_WITH(scenario_from_json(human), Catch::Contains("cars[0].human.critical_gap"));
}

TEST_CASE("closed loop with 3 and 4 cars: every car traced and in the snapshot, summaries consistent") {
  const SimScenario sc = crowded_case(1, 4, GridSize::kMonteCarlo);
  RunOptions ro;
  ro.keep_trace = true;
  ro.keep_snapshots = true;
  const RunRecord rec = run_closed_loop(sc, PlannerKind::kGnep, 1, ro);
  REQUIRE(!rec.rows.empty());
  for (const TraceRow& r : rec.rows) {
    REQUIRE(r.cars.size() == 4);
    REQUIRE(r.frenet.size() == 4);
    REQUIRE(r.result.num_players <= 3);
  }
  for (const RecordedCycle& c : rec.snapshots) REQUIRE(c.objects.size() == 3);
  CHECK(rec.map.path_x.size() == 4);
  CHECK(rec.summary.cars == 4);
  CHECK(rec.summary.completion_s.size() == 4);
  CHECK(rec.summary.completion_s[0] == rec.summary.ego_completion_s);
}

TEST_CASE("Monte Carlo smoke, three-cars and four-cars: every planner, reproducible on two threads, invariants") {
  for (int cars : {3, 4}) {
    const SimScenario base = crowded_case(1, cars, GridSize::kMonteCarlo);
    for (PlannerKind k : kAllPlanners) {
      McOptions opt;
      opt.runs = 6;
      opt.seed = 1;
      opt.threads = 2;
      const McRuns a = run_monte_carlo(base, k, opt);
      opt.threads = 1;
      opt.runs = 2;
      const McRuns b = run_monte_carlo(base, k, opt);
      INFO(base.name << " / " << to_string(k));
      for (std::size_t i = 0; i < b.summaries.size(); ++i) {  // the thread count does not change any run
        REQUIRE(a.summaries[i].min_clearance_m == b.summaries[i].min_clearance_m);
        REQUIRE(a.summaries[i].completion_s == b.summaries[i].completion_s);
        REQUIRE(a.summaries[i].order_flips == b.summaries[i].order_flips);
      }
      for (const RunSummary& s : a.summaries) {
        REQUIRE(s.cars == cars);
        REQUIRE(s.completion_s.size() == static_cast<std::size_t>(cars));
        REQUIRE(s.collision == !s.collision_pairs.empty());
        REQUIRE(s.deadlocks >= 0);
        REQUIRE(s.deadlocks <= static_cast<int>(s.duration_s / kDeadlockTime));
        REQUIRE(s.order_flips <= s.cycles);
        if (k != PlannerKind::kGnep) REQUIRE(s.order_flips == 0);
        REQUIRE(s.plans_undrivable == 0);
        if (s.deadlocks > 0) REQUIRE(s.longest_standstill_s > kDeadlockTime);
        const nlohmann::json j = to_json(s);
        const RunSummary back = summary_from_json(j);
        REQUIRE(back.cars == cars);
        REQUIRE(back.collision_pairs == s.collision_pairs);
        REQUIRE(back.deadlocks == s.deadlocks);
      }
      const McTable t = tabulate(a);
      CHECK(t.cars == cars);
      CHECK(t.completion_by_car.size() == static_cast<std::size_t>(cars));
      CHECK(t.ego_collisions <= t.collisions);
      const nlohmann::json j = to_json(t);
      CHECK(j.contains("deadlocks"));
      CHECK(j.contains("order_flips"));
      CHECK(j["completion_s_by_car"].size() == static_cast<std::size_t>(cars));
    }
  }
}

TEST_CASE("gnep, three-cars draw 357: Ego waits for the straight car from its right that starts from its line") {
  // Seed 1's 1000-draw Monte Carlo before 2026-12-17 (docs/sim.md, "N cars"): Ego crept at 0.2 m/s
  // inside the first zone ahead (the NW car as a left-turner), the NW straight car waiting at its
  // line for it started (Ego seen at rest), and the safety layer, which checked the "starts now"
  // hypothesis only while Ego could stop before the first zone, checked Ego against its standstill
  // only: both went, and collided in the merge into the south-east exit. A road user seen starting
  // is checked wherever Ego is (SafetyOptions::starting_above).
  const SimScenario draw = perturbed(crowded_case(1, 3, GridSize::kMonteCarlo), 357);
  const RunSummary s = run_closed_loop(draw, PlannerKind::kGnep, 357, {}).summary;
  INFO("pairs " << s.collision_pairs.size() << " clearance " << s.min_clearance_m);
  CHECK_FALSE(s.collision);
  CHECK(s.min_clearance_m > 0.5);
  REQUIRE(s.completion_s.size() == 3);
  CHECK(s.completion_s[2] < s.completion_s[0]);  // the car from the right went first
  CHECK(s.deadlocks == 0);
}

TEST_CASE("human drivers: in a merge of two humans exactly one goes first, never a merge rule towards Ego") {
  for (int cars : {3, 4, 8}) {
    const SimScenario sc = crowded_case(1, cars, GridSize::kMonteCarlo);
    const Traffic w = make_traffic(sc);
    int merges = 0;
    for (int i = 0; i < cars; ++i) {
      const std::vector<OtherCar> others = w.others_of(i, sc);
      for (int j = 0, k = 0; j < cars; ++j) {
        if (j == i) continue;
        const OtherCar& o = others[static_cast<std::size_t>(k++)];
        INFO("cars " << cars << " i " << i << " j " << j);
        CHECK(o.merge_watch == (i != 0 && j != 0 && has_conflict(w.zone[i][j]) && w.lane[i][j].shared));
        if (!o.merge_watch) continue;
        ++merges;
        CHECK(w.merge_first(i, j, sc) == !w.merge_first(j, i, sc));
        CHECK(o.merge_first == w.merge_first(i, j, sc));
      }
    }
    // three-cars: none (its only merge is Ego's with agent 2); four-cars: Opp and agent 3 into the
    // north-west exit, seen from each.
    if (cars < 8) CHECK(merges == (cars == 3 ? 0 : 2));
  }
  const SimScenario four = crowded_case(1, 4, GridSize::kMonteCarlo);
  const Traffic w = make_traffic(four);
  CHECK(w.merge_first(1, 3, four));  // agent 3 (SE) is on Opp's (SW) right
}

TEST_CASE("human drivers: two humans merging into one exit do not meet side by side, four-cars replays") {
  // Seed 1's 1000-draw Monte Carlo of four-cars on main 9564ada (docs/sim.md, "N cars"): Opp (left
  // turn from the SW) and agent 3 (straight on from the SE, from Opp's right) collided in their
  // merge into the north-west exit, each committed (each had judged it went first on the other
  // seen reaction_time late) and neither reacting to the other before the end of the turns: 16
  // draws with the gnep ego, 12 with the gap-acceptance ego. A human now settles the merge with
  // the other human (HumanDriver::merge_accel): draws of both kinds replayed.
  // The draws as that Monte Carlo ran them: the gnep planner seeded per run (gnep-sim's default
  // before it seeded as the car, gnep::drive_seed).
  const SimScenario base = crowded_case(1, 4, GridSize::kMonteCarlo);
  RunOptions as_recorded;
  as_recorded.seeding = gnep::DriveSeeding::kPerRun;
  const auto check = [&](PlannerKind k, std::uint64_t seed) {
    const RunSummary s = run_closed_loop(perturbed(base, seed), k, seed, as_recorded).summary;
    INFO("seed " << seed << " planner " << static_cast<int>(k));
    CHECK(std::find(s.collision_pairs.begin(), s.collision_pairs.end(), "1-3") == s.collision_pairs.end());
    REQUIRE(s.completion_s.size() == 4);
    CHECK(std::isfinite(s.completion_s[1]));
    CHECK(std::isfinite(s.completion_s[3]));
  };
  for (std::uint64_t seed : {7, 72, 621}) check(PlannerKind::kGnep, seed);
  for (std::uint64_t seed : {40, 70, 266, 451, 570, 621, 654, 764, 836, 977, 981}) check(PlannerKind::kGapAcceptance, seed);
}
