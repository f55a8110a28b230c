// The proof that car = simulator: the object lists of gnep-sim closed-loop runs (both paper cases
// and one Monte Carlo draw), encoded as object_list_t and fed through gnep-lcmd's planning path
// (decode_and_check, then the daemon's Planner on the same PlannerSpec), give the plans and
// predictions gnep-sim's planner made in the loop, bit for bit.
#include "inbound.hpp"
#include "lcm_test_support.hpp"
#include "planner.hpp"

#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

using namespace gnep::lcmd;
using namespace gnep::lcmd::test;

namespace {

gnep_lcm::object_t car(std::int64_t id, const gnep_sim::CarState& c) {
  gnep_lcm::object_t o = make_car(id, c.x, c.y, c.yaw, c.v);
  o.a = c.a;
  return o;
}

// Replays run `rec` of scenario sc (seed) through the daemon's planner; returns the cycles compared.
int replay(const gnep_sim::SimScenario& sc, std::uint64_t seed, const gnep_sim::RunRecord& rec) {
  std::string error;
  auto planner = Planner::create(gnep_sim::planner_spec(sc, gnep_sim::GameSolverKind::kPso), "pso", &error, seed);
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
    REQUIRE(out->ego_plan.num_points == p.size());
    fallbacks += out->ego_plan.type != 0;
    for (int q = 0; q < p.size(); ++q) {
      const PlanPoint& e = out->ego_plan.points[static_cast<std::size_t>(q)];
      const auto k = static_cast<std::size_t>(q);
      mismatches += e.t != p.t[k] || e.x != p.x[k] || e.y != p.y[k] || e.yaw != p.yaw[k] || e.v != p.v[k] || e.a != p.a[k];
    }
    REQUIRE(out->has_prediction == !p.opp_x.empty());
    if (out->has_prediction) {
      REQUIRE(out->prediction.num_points == static_cast<int>(p.opp_x.size()));
      for (std::size_t q = 0; q < p.opp_x.size(); ++q) {
        const PlanPoint& o = out->prediction.points[q];
        mismatches += o.x != p.opp_x[q] || o.y != p.opp_y[q] || o.yaw != p.opp_yaw[q] || o.v != p.opp_v[q];
      }
    }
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
    CHECK(replay(d.sc, d.seed, rec) > 50);
  }
}
