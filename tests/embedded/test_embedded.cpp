// The tests an embedded target runs (tag [embedded]): on x86-64 natively, on aarch64 under qemu
// (scripts/cross-aarch64.sh), against the library of either profile. They need neither FCL nor
// apps/common, and keep emulation short: the paper's cases at 160 x 160, random scenarios with
// small grids, determinism across thread counts, the allocation proof and the deadline property.
// The [fingerprint] case prints every promised-bit-identical number to 17 digits, so that two
// platforms' outputs can be compared line by line.
#include <gnep/gnep.hpp>
#include <gnep/planner/planner.hpp>

#include "counting_allocator.hpp"
#include "solver_fixtures.hpp"

#include <catch2/catch.hpp>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace gnep;

namespace {

struct Game {
  GameModel model;
  GameData data;
};

Game make(const ScenarioSpec& spec) {
  Game g{GameModel::create(spec).value(), GameData{}};
  g.data = g.model.create_data();
  return g;
}

SolveResult solve(const Game& g, SolverKind kind, int threads, std::uint64_t seed = 1, std::int64_t budget = 0) {
  SolverOptions o = kind == SolverKind::kPsoPaper ? SolverOptions::paper() : SolverOptions{};
  o.kind = kind;
  o.threads = threads;
  auto s = Solver::create(g.model, o);
  REQUIRE(s.ok());
  SolveRequest r;
  r.seed = seed;
  r.work_budget = budget;
  return s->solve(g.model, g.data, r);
}

// The planner as gnep-sim validates it (paper case 1's map and cars, 72 strategies each).
PlannerModel paper_planner(int threads) {
  ScenarioSpec paper = paper_scenario(PaperCase::kSimultaneousCrossing);
  for (AgentSpec& a : paper.agents) a.grid = planner_grid(kValidatedGrid);
  PlannerSpec spec = planner_spec(paper).value();
  spec.solver.threads = threads;
  spec.max_objects = 8;
  return PlannerModel::create(spec).value();
}

// Cycle c of paper case 1's approach: the ego and the opponent 0.6 m further each 0.1 s.
WorldSnapshot approach(const PlannerModel& m, int c, WorldObject* object) {
  int opp = 0;
  for (int r = 0; r < m.num_routes(); ++r)
    if (m.route(r).route.from_arm == kArmSouthWest && m.route(r).route.manoeuvre == Manoeuvre::kLeft) opp = r;
  const double s = 30.0 + 0.6 * c;
  const PathPoint e = m.ego_path().at(s), o = m.route_path(opp).at(s);
  *object = WorldObject{7, o.x, o.y, o.yaw, 6.0, 0.0, Intent::kUnknown};
  WorldSnapshot snap;
  snap.time = 0.1 * c;
  snap.ego = EgoPose{true, e.x, e.y, e.yaw, 6.0, 0.0};
  snap.objects = object;
  snap.num_objects = 1;
  return snap;
}

}  // namespace

TEST_CASE("the planner: 20 cycles of paper case 1, the same plans with 1 and 2 solver threads, no allocation",
          "[embedded]") {
  PlannedTrajectory plans[2][20];
  long allocations[2] = {0, 0};
  for (int threads : {1, 2}) {
    const PlannerModel m = paper_planner(threads);
    PlannerWorkspace ws = m.create_workspace(1).value();
    PlanResult r = m.create_result();
    WorldObject object;
    plan(m, ws, approach(m, 0, &object), Clock::time_point::max(), &r);  // warm-up
    int good = 0;  // cycles planned on a certified solve against the car (Catch's checks allocate: after the scope)
    {
      gnep_testing::AllocationScope scope;
      for (int c = 0; c < 20; ++c) {
        plan(m, ws, approach(m, c, &object), Clock::time_point::max(), &r);
        good += r.has_ego_plan && r.solved && r.solve_status == SolveStatus::kCertified && r.opponent_id == 7;
        plans[threads - 1][c] = r.ego;
      }
      allocations[threads - 1] = scope.count();
    }
    CAPTURE(threads, to_string(r.status), to_string(r.reason));
    CHECK(good == 20);
  }
  if (gnep_testing::counting_available()) CHECK(allocations[0] + allocations[1] == 0);
  for (int c = 0; c < 20; ++c) {
    REQUIRE(plans[0][c].num_points == plans[1][c].num_points);
    for (int q = 0; q < plans[0][c].num_points; ++q) {
      const TrajectoryPoint &a = plans[0][c].points[static_cast<std::size_t>(q)], &b = plans[1][c].points[static_cast<std::size_t>(q)];
      CHECK((a.x == b.x && a.y == b.y && a.v == b.v && a.a == b.a && a.kappa == b.kappa));
    }
  }
}

TEST_CASE("paper cases at 160 x 160: certified, the same profile and J with 1 and 2 threads", "[embedded]") {
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing}) {
    const Game g = make(paper_scenario(c, 160, 160));
    const SolveResult one = solve(g, SolverKind::kPso, 1), two = solve(g, SolverKind::kPso, 2);
    CAPTURE(static_cast<int>(c));
    REQUIRE(one.status == SolveStatus::kCertified);
    CHECK(two.status == SolveStatus::kCertified);
    CHECK(one.profile == two.profile);
    CHECK(one.j_exact == two.j_exact);
    CHECK(exact_criterion(g.model, g.data, one.profile) == 0.0);
  }
}

TEST_CASE("random scenarios: PSO certifies exactly where exhaustive enumeration finds an equilibrium", "[embedded]") {
  int with_eq = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const Game g = make(fixtures::random_scenario(seed, 2, seed % 2 == 1, 8));
    const SolveResult ex = solve(g, SolverKind::kExhaustive, 1), ps = solve(g, SolverKind::kPso, 2, seed + 1);
    CAPTURE(seed, to_string(ex.status), to_string(ps.status));
    if (ex.status == SolveStatus::kCertified) {
      ++with_eq;
      CHECK(ps.status == SolveStatus::kCertified);
    } else {
      CHECK(ps.status != SolveStatus::kCertified);
    }
    if (ps.status == SolveStatus::kCertified) CHECK(exact_criterion(g.model, g.data, ps.profile) == 0.0);
  }
  CHECK(with_eq >= 30);
}

TEST_CASE("a work budget cuts a solve the same way every time and never certifies falsely", "[embedded]") {
  const Game g = make(paper_scenario(PaperCase::kEarlyCrossing, 60, 60));
  const SolveResult full = solve(g, SolverKind::kPso, 1);
  REQUIRE(full.work > 0);
  for (std::int64_t budget = 1; budget < full.work; budget += full.work / 37 + 1) {
    const SolveResult a = solve(g, SolverKind::kPso, 1, 1, budget), b = solve(g, SolverKind::kPso, 1, 1, budget);
    CAPTURE(budget);
    CHECK(a.status == b.status);
    CHECK(a.profile == b.profile);
    CHECK(a.work == b.work);
    if (a.status == SolveStatus::kCertified) CHECK(exact_criterion(g.model, g.data, a.profile) == 0.0);
    if (std::isfinite(a.j_exact)) CHECK(a.j_exact == exact_criterion(g.model, g.data, a.profile));
  }
}

TEST_CASE("set_states and solve allocate nothing on a warm workspace", "[embedded]") {
  if (!gnep_testing::counting_available()) {
    WARN("skipped: the counting allocator is not in charge (sanitizers)");
    return;
  }
  Game g = make(paper_scenario(PaperCase::kSimultaneousCrossing, 160, 160));
  for (int threads : {1, 2}) {
    SolverOptions o;
    o.threads = threads;
    auto s = Solver::create(g.model, o);
    REQUIRE(s.ok());
    s->solve(g.model, g.data, SolveRequest{});
    AgentState st[2] = {g.data.state(0), g.data.state(1)};
    long allocations = 0;
    int certified = 0;
    {
      gnep_testing::AllocationScope scope;
      for (int cycle = 0; cycle < 5; ++cycle) {
        for (AgentState& a : st) a.s += 0.2;
        if (set_states(g.model, g.data, st, 2) != Errc::kOk) break;
        certified += s->solve(g.model, g.data, SolveRequest{}).status == SolveStatus::kCertified;
      }
      allocations = scope.count();
    }
    CAPTURE(threads);
    CHECK(certified == 5);
    CHECK(allocations == 0);
  }
}

TEST_CASE("fingerprint: the numbers two platforms must agree on, to 17 digits", "[embedded][fingerprint]") {
  const char* path = std::getenv("GNEP_FINGERPRINT");
  std::FILE* out = path != nullptr ? std::fopen(path, "w") : nullptr;
  for (PaperCase c : {PaperCase::kSimultaneousCrossing, PaperCase::kEarlyCrossing})
    for (SolverKind kind : {SolverKind::kPso, SolverKind::kExhaustive}) {
      const Game g = make(paper_scenario(c, 160, 160));
      const SolveResult r = solve(g, kind, 1);
      REQUIRE(r.status == SolveStatus::kCertified);
      if (out == nullptr) continue;
      std::fprintf(out, "case %d %s: profile %d %d j_exact %.17g cost %.17g %.17g evaluations %" PRId64 "\n",
                   static_cast<int>(c), to_string(kind), r.profile[0], r.profile[1], r.j_exact, r.cost[0],
                   r.cost[1], r.evaluations);
      // A sample of the sampled trajectories and unary costs, where libm (sin, cos, atan2) enters.
      for (int k = 0; k < 160; k += 53) {
        const TrajectoryView tr = g.data.trajectory(0, k);
        std::fprintf(out, "  ego %d: U %.17g x[40] %.17g y[40] %.17g kappa[40] %.17g\n", k, g.data.unary_cost(0, k),
                     tr.x[40], tr.y[40], tr.kappa[40]);
      }
    }
  // The planner's published plans (20 cycles of paper case 1): every tenth point of each.
  const PlannerModel m = paper_planner(1);
  PlannerWorkspace ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  WorldObject object;
  for (int c = 0; c < 20; ++c) {
    plan(m, ws, approach(m, c, &object), Clock::time_point::max(), &r);
    REQUIRE(r.has_ego_plan);
    if (out == nullptr) continue;
    std::fprintf(out, "plan %d: %s profile %d %d j_exact %.17g\n", c, to_string(r.status), r.ego_strategy,
                 r.opponent_strategy, r.j_exact);
    for (int q = 0; q < r.ego.num_points; q += 10) {
      const TrajectoryPoint& p = r.ego.points[static_cast<std::size_t>(q)];
      std::fprintf(out, "  %d: x %.17g y %.17g yaw %.17g v %.17g a %.17g kappa %.17g\n", q, p.x, p.y, p.yaw, p.v, p.a,
                   p.kappa);
    }
  }
  if (out != nullptr) std::fclose(out);
}
