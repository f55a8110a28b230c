// The proof that car = simulator: the object lists of gnep-sim closed-loop runs (both paper cases
// and one Monte Carlo draw), encoded as object_list_t and fed through gnep-lcmd's planning path
// (decode_and_check, then the daemon's Planner on the same PlannerSpec), give the plans and
// predictions gnep-sim's planner made in the loop, bit for bit.
#include "config.hpp"
#include "inbound.hpp"
#include "lcm_test_support.hpp"
#include "planner.hpp"

#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

using namespace gnep::lcmd;
using namespace gnep::lcmd::test;

namespace {

gnep_lcm::object_t car(std::int64_t id, const gnep_sim::CarState& c) {
  gnep_lcm::object_t o = make_car(id, c.x, c.y, c.yaw, c.v);
  o.a = c.a;
  return o;
}

// Points of the car's plan and prediction that differ from gnep-sim's plan p (bit for bit); the
// counts and presence must agree (REQUIREd).
int plan_mismatches(const PlanOutcome& out, const gnep_sim::Plan& p) {
  REQUIRE(out.ego_plan.num_points == p.size());
  int mismatches = 0;
  for (int q = 0; q < p.size(); ++q) {
    const PlanPoint& e = out.ego_plan.points[static_cast<std::size_t>(q)];
    const auto k = static_cast<std::size_t>(q);
    mismatches += e.t != p.t[k] || e.x != p.x[k] || e.y != p.y[k] || e.yaw != p.yaw[k] || e.v != p.v[k] || e.a != p.a[k];
  }
  REQUIRE(out.has_prediction == !p.opp_x.empty());
  if (out.has_prediction) {
    REQUIRE(out.prediction.num_points == static_cast<int>(p.opp_x.size()));
    for (std::size_t q = 0; q < p.opp_x.size(); ++q) {
      const PlanPoint& o = out.prediction.points[q];
      mismatches += o.x != p.opp_x[q] || o.y != p.opp_y[q] || o.yaw != p.opp_yaw[q] || o.v != p.opp_v[q];
    }
  }
  return mismatches;
}

// Replays run `rec` of scenario sc through the daemon's planner, seeded as the car seeds it (as
// gnep-sim seeds every run by default: gnep::drive_seed); returns the cycles compared.
int replay(const gnep_sim::SimScenario& sc, const gnep_sim::RunRecord& rec) {
  std::string error;
  auto planner = Planner::create(gnep_sim::planner_spec(sc, gnep_sim::GameSolverKind::kPso), "pso", &error);
  INFO(error);
  REQUIRE(planner);
  InboundCaps caps;
  caps.max_abs_coord = 1e5;
  DecodeWorkspace ws{caps};
  auto in = std::make_unique<InputSnapshot>();
  auto out = std::make_unique<PlanOutcome>();
  REQUIRE(rec.rows.size() == rec.plans.size());
  int mismatches = 0, fallbacks = 0;
  for (std::size_t c = 0; c < rec.rows.size(); ++c) {
    const gnep_sim::TraceRow& row = rec.rows[c];
    gnep_lcm::object_list_t m;
    m.utime = std::llround(row.t * 1e6);
    m.seq = static_cast<std::int64_t>(c) + 1;
    m.frame_id = "map";
    m.has_ego = 1;
    m.ego = car(0, row.cars[0]);
    m.objects.push_back(car(1, row.cars[1]));
    m.num_objects = 1;
    const auto bytes = encode(m);
    decode_and_check(bytes.data(), static_cast<int>(bytes.size()), ws, *in);
    REQUIRE(in->code == gnep_lcm::planner_status_t::OK);
    planner->plan(*in, MonoClock::time_point::max(), *out);
    const gnep_sim::Plan& p = rec.plans[c];
    INFO("cycle " << c << " t " << row.t << " sim status " << row.result.status << "; car: " << out->message.data());
    REQUIRE(out->has_ego_plan);
    fallbacks += out->ego_plan.type != 0;
    mismatches += plan_mismatches(*out, p);
    REQUIRE(mismatches == 0);
  }
  return static_cast<int>(rec.rows.size());
}

}  // namespace

TEST_CASE("car = simulator: gnep-sim's object lists through gnep-lcmd's planning path give the same plans, bit for bit",
          "[lcm][planner]") {
  gnep_sim::RunOptions opt;
  opt.keep_trace = true;
  struct Draw {
    gnep_sim::SimScenario sc;
    std::uint64_t seed;
  };
  const Draw draws[] = {{gnep_sim::paper_case(1), 1},
                        {gnep_sim::paper_case(2), 1},
                        {gnep_sim::perturbed(gnep_sim::paper_case(1, gnep_sim::GridSize::kMonteCarlo), 228), 228}};
  for (const Draw& d : draws) {
    const gnep_sim::RunRecord rec = gnep_sim::run_closed_loop(d.sc, gnep_sim::PlannerKind::kGnep, d.seed, opt);
    INFO(d.sc.name << " seed " << d.seed);
    CHECK(replay(d.sc, rec) > 50);
  }
}

namespace {

// gnep-lcmd's planner as the daemon makes it from its command line (defaults, gnep-sim's map).
std::unique_ptr<Planner> daemon_planner() {
  const std::string map = (std::filesystem::temp_directory_path() / "gnep_car_sim_map_100m.json").string();
  {
    std::ofstream f(map);
    f << R"({"lane_width": 3.15, "path_ds": 0.05, "arms": [)";
    for (int k = 0; k < 4; ++k) f << (k ? ", " : "") << R"({"heading_deg": )" << 45.0 + 90.0 * k << R"(, "length": 100.0, "turn_start": 0.0})";
    f << "]}";
  }
  const char* argv[] = {"gnep-lcmd", "--map", map.c_str()};
  DaemonConfig cfg;
  std::string error;
  REQUIRE(parse_daemon_config(3, argv, cfg, error) == 0);
  REQUIRE(finalize_daemon_config(cfg, error));
  std::remove(map.c_str());
  auto planner = Planner::create(daemon_planner_options(cfg), &error);
  INFO(error);
  REQUIRE(planner);
  return planner;
}

// Every cycle of `rec` (every car of the scenario in the list, ids 1.., the list's utime
// time_base_us + t) through `planner`; returns the cycles compared.
int replay_all(Planner& planner, const gnep_sim::RunRecord& rec, std::int64_t time_base_us, std::int64_t seq0) {
  InboundCaps caps;
  caps.max_abs_coord = 1e5;
  DecodeWorkspace ws{caps};
  auto in = std::make_unique<InputSnapshot>();
  auto out = std::make_unique<PlanOutcome>();
  REQUIRE(rec.rows.size() == rec.plans.size());
  for (std::size_t c = 0; c < rec.rows.size(); ++c) {
    const gnep_sim::TraceRow& row = rec.rows[c];
    gnep_lcm::object_list_t m;
    m.utime = time_base_us + std::llround(row.t * 1e6);
    m.seq = seq0 + static_cast<std::int64_t>(c);
    m.frame_id = "map";
    m.has_ego = 1;
    m.ego = car(0, row.cars[0]);
    for (std::size_t i = 1; i < row.cars.size(); ++i) m.objects.push_back(car(static_cast<std::int64_t>(i), row.cars[i]));
    m.num_objects = static_cast<std::int32_t>(m.objects.size());
    const auto bytes = encode(m);
    decode_and_check(bytes.data(), static_cast<int>(bytes.size()), ws, *in);
    REQUIRE(in->code == gnep_lcm::planner_status_t::OK);
    planner.plan(*in, MonoClock::time_point::max(), *out);
    const gnep_sim::Plan& p = rec.plans[c];
    INFO("cycle " << c << " t " << row.t << " sim status " << row.result.status << "; car: " << out->message.data());
    REQUIRE(out->has_ego_plan == (p.size() > 0));
    int mismatches = plan_mismatches(*out, p);
    // The road users it played, in its order.
    const gnep::PlanResult& lr = planner.last_result();
    REQUIRE(std::min(lr.num_players, gnep_sim::kMaxOtherCars) == row.result.num_players);
    for (int q = 0; q < row.result.num_players; ++q)
      mismatches += lr.players[static_cast<std::size_t>(q)].id != row.result.players[static_cast<std::size_t>(q)].id;
    REQUIRE(mismatches == 0);
  }
  return static_cast<int>(rec.rows.size());
}

}  // namespace

// The daemon as it runs (its own configuration, one planner for every list, the lists' clock in
// microseconds since 1970) against gnep-sim's loop with its planner seeded as the daemon's (1):
// three-cars then four-cars, one draw each (four-cars draw 153: the daemon's udpm Monte Carlo
// collided there while gnep-sim's, its planner seeded 153, did not), every car in every list.
// The second draw starts 1000 s after the first: the daemon's memory of the first (its cycle count,
// which seeds the solver, its warm start) must not change the plans of the second.
TEST_CASE("car = simulator, N cars: gnep-lcmd as configured plans every list of three-cars and four-cars draws as gnep-sim",
          "[lcm][planner]") {
  auto planner = daemon_planner();
  struct Draw {
    const char* scenario;
    std::uint64_t seed;
  };
  const Draw draws[] = {{"three-cars", 91}, {"four-cars", 153}};
  std::int64_t base_us = 1800000000LL * 1000000LL;  // 2027-01-15: a car's clock
  std::int64_t seq = 1;
  for (const Draw& d : draws) {
    gnep_sim::SimScenario base;
    REQUIRE(gnep_sim::builtin_scenario(d.scenario, gnep_sim::GridSize::kMonteCarlo, &base));
    const gnep_sim::SimScenario sc = gnep_sim::perturbed(base, d.seed);
    gnep_sim::GnepPlanner own(sc, gnep_sim::GameSolverKind::kPso, gnep::drive_seed(gnep::DriveSeeding::kCar));
    gnep_sim::RunOptions opt;
    opt.keep_trace = true;
    opt.planner = &own;
    const gnep_sim::RunRecord rec = gnep_sim::run_closed_loop(sc, gnep_sim::PlannerKind::kGnep, d.seed, opt);
    INFO(d.scenario << " draw seed " << d.seed);
    const int cycles = replay_all(*planner, rec, base_us, seq);
    CHECK(cycles > 100);
    base_us += 1000LL * 1000000LL;
    seq += cycles;
  }
}
