// The planner's N-player games: the most urgent distinct road users played at once (up to
// PlannerSpec::max_players - 1), each on its most relevant route; the answer an equilibrium of the
// played game over every agent's whole grid (exact deviation, an independent exhaustive solve);
// the order of passage as the trajectories say; seeded crowded snapshots by the hundred; no
// allocation; the same answers from two workspaces of one seed.
#include <gnep/model/scenarios.hpp>
#include <gnep/planner/planner.hpp>

#include "counting_allocator.hpp"
#include "planner/planner_fixtures.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace gnep;

namespace {

// The validated ego grid (72), small grids for the road users (exhaustive stays cheap).
PlannerSpec players_spec(int max_players, int n = 16) {
  PlannerSpec spec = planner_spec(paper_scenario(PaperCase::kSimultaneousCrossing, kValidatedGrid, n)).value();
  spec.ego.grid = planner_grid(kValidatedGrid);
  spec.max_objects = 8;
  spec.max_players = max_players;
  return spec;
}

const PlannerModel& model4() {
  static const PlannerModel m = PlannerModel::create(players_spec(4)).value();
  return m;
}

int route_index(const PlannerModel& m, Route r) {
  for (int q = 0; q < m.num_routes(); ++q)
    if (m.route(q).route.from_arm == r.from_arm && m.route(q).route.manoeuvre == r.manoeuvre) return q;
  return -1;
}

Intent intent_of(Manoeuvre man) {
  return man == Manoeuvre::kLeft ? Intent::kLeft : man == Manoeuvre::kStraight ? Intent::kStraight : Intent::kRight;
}

WorldObject object_on(const PlannerModel& m, int route, double s, double v, std::int64_t id, Intent intent) {
  const PathPoint p = m.route_path(route).at(s);
  return WorldObject{id, p.x, p.y, p.yaw, v, 0.0, intent};
}

EgoPose ego_at(const PlannerModel& m, double s, double v) {
  const PathPoint p = m.ego_path().at(s);
  return EgoPose{true, p.x, p.y, p.yaw, v, 0.0};
}

using planner_fixtures::snapshot;

// Three road users on routes that meet the ego's left turn (ids 11, 12, 13): four-cars' other cars
// (the south-west left turn, straight on from the north-west and from the south-east), with
// near-simultaneous arrivals, their intents given, each start moved by ds [m].
struct Car {
  Route route;
  double s, v;  // [m], [m/s]
};
const Car kCrowd[3] = {{{kArmSouthWest, Manoeuvre::kLeft}, 33.0, 7.5},
                       {{kArmNorthWest, Manoeuvre::kStraight}, 30.0, 7.0},
                       {{kArmSouthEast, Manoeuvre::kStraight}, 31.0, 6.5}};
constexpr double kEgoS = 28.0, kEgoV = 7.0;  // paper case 1's ego

std::vector<WorldObject> crowd(const PlannerModel& m, const double* ds = nullptr) {
  std::vector<WorldObject> objs;
  for (int i = 0; i < 3; ++i) {
    const int r = route_index(m, kCrowd[i].route);
    REQUIRE(r >= 0);
    objs.push_back(object_on(m, r, kCrowd[i].s + (ds ? ds[i] : 0.0), kCrowd[i].v, 11 + i, intent_of(kCrowd[i].route.manoeuvre)));
  }
  return objs;
}

double ttc(const PlannerModel& m, const PlayedRoadUser& u, const std::vector<WorldObject>& objs, double s) {
  const WorldObject* o = nullptr;
  for (const WorldObject& x : objs)
    if (x.id == u.id) o = &x;
  REQUIRE(o != nullptr);
  return std::max(0.0, m.route(u.route).zone.b_enter - s) / std::max(o->v, m.spec().match.min_speed_ttc);
}

// The played game as the workspace holds it, for an independent check.
CompositeGame played_game(const PlannerModel& m, const PlannerWorkspace& ws, const PlanResult& r) {
  CompositeGame g;
  REQUIRE(planner_fixtures::played_game(m, ws, r, &g));
  return g;
}

}  // namespace

TEST_CASE("N players: three road users are played at once, most urgent first", "[planner][players]") {
  const PlannerModel& m = model4();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const std::vector<WorldObject> objs = crowd(m);
  plan(m, ws, snapshot(ego_at(m, kEgoS, kEgoV), objs), Clock::time_point::max(), &r);
  REQUIRE(r.solved);
  REQUIRE(r.num_players == 3);
  CHECK(ws.num_played() == 3);
  std::set<std::int64_t> ids;
  for (int p = 0; p < r.num_players; ++p) {
    const PlayedRoadUser& u = r.players[static_cast<std::size_t>(p)];
    ids.insert(u.id);
    const Car& a = kCrowd[u.id - 11];
    CHECK(m.route(u.route).route.from_arm == a.route.from_arm);  // its indicated route
    CHECK(m.route(u.route).route.manoeuvre == a.route.manoeuvre);
    CHECK(u.strategy >= 0);
    // Its prediction is its equilibrium strategy, in the players' order.
    CHECK(r.predictions[static_cast<std::size_t>(p)].object_id == u.id);
    CHECK(r.predictions[static_cast<std::size_t>(p)].strategy == u.strategy);
    if (p > 0) {  // most urgent first
      const PlayedRoadUser& prev = r.players[static_cast<std::size_t>(p - 1)];
      CHECK(ttc(m, prev, objs, kCrowd[prev.id - 11].s) <= ttc(m, u, objs, a.s) + 1e-9);
    }
  }
  CHECK(ids.size() == 3);
  CHECK(r.opponent_id == r.players[0].id);
  CHECK(r.num_predictions == 3);

  // The answer is an equilibrium of the played 4-agent game over every agent's whole grid (exact
  // deviation), and exhaustive enumeration of that game lists it.
  REQUIRE(r.solve_status == SolveStatus::kCertified);
  CHECK(r.j_exact <= m.spec().solver.tolerance);
  const CompositeGame g = played_game(m, ws, r);
  REQUIRE(r.status == PlanStatus::kEquilibrium);  // the safety layer kept the equilibrium
  Profile eq{};
  eq[0] = r.ego_strategy;
  for (int p = 0; p < r.num_players; ++p) eq[static_cast<std::size_t>(p + 1)] = r.players[static_cast<std::size_t>(p)].strategy;
  {
    CHECK(exact_criterion(g, CompositeGame::Data{}, eq) <= m.spec().solver.tolerance);
    SolverOptions all = SolverOptions::of(SolverKind::kExhaustive);
    all.threads = 1;
    all.max_equilibria = 4096;
    auto ex = CompositeSolver::create(g, all).value();
    const SolveResult e = ex.solve(g, CompositeGame::Data{}, SolveRequest{});
    REQUIRE(e.status == SolveStatus::kCertified);
    bool listed = false;
    for (int q = 0; q < ex.num_equilibria(); ++q) listed = listed || ex.equilibrium(q) == eq;
    REQUIRE(ex.num_equilibria() < all.max_equilibria);  // the list is complete
    CHECK(listed);
    CHECK(ex.num_equilibria() >= 1);
  }
}

TEST_CASE("N players: max_players bounds the game (2: the paper's duel, the others hypotheses), bad values refused",
          "[planner][players]") {
  std::vector<std::int64_t> order4;
  for (int players = 4; players >= 2; --players) {
    const PlannerModel m = PlannerModel::create(players_spec(players)).value();
    auto ws = m.create_workspace(1).value();
    PlanResult r = m.create_result();
    const std::vector<WorldObject> objs = crowd(m);
    plan(m, ws, snapshot(ego_at(m, kEgoS, kEgoV), objs), Clock::time_point::max(), &r);
    REQUIRE(r.num_players == players - 1);
    CHECK(r.num_predictions == 3);  // every road user predicted, played or not
    CHECK(r.hypotheses >= 3);       // every road user's constant-speed hypothesis at least
    for (int p = 0; p < r.num_players; ++p) {
      if (players == 4) order4.push_back(r.players[static_cast<std::size_t>(p)].id);
      else CHECK(r.players[static_cast<std::size_t>(p)].id == order4[static_cast<std::size_t>(p)]);  // the same order, cut
    }
  }
  for (int bad : {1, 0, -3, kMaxPlayers + 1}) {
    auto e = PlannerModel::create(players_spec(bad));
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().message.find("max_players") != std::string::npos);
  }
}

TEST_CASE("N players: two cars on one route each have their own game, both predictions start at their car",
          "[planner][players]") {
  const PlannerModel& m = model4();
  auto ws = m.create_workspace(1).value();
  PlanResult r = m.create_result();
  const int left = route_index(m, Route{kArmSouthWest, Manoeuvre::kLeft});
  const std::vector<WorldObject> objs = {object_on(m, left, 33.0, 7.0, 1, Intent::kLeft),
                                         object_on(m, left, 18.0, 7.0, 2, Intent::kLeft)};
  plan(m, ws, snapshot(ego_at(m, 28.0, 7.0), objs), Clock::time_point::max(), &r);
  REQUIRE(r.num_players == 2);
  CHECK(r.players[0].id == 1);  // the leader is more urgent
  CHECK(r.players[1].id == 2);
  CHECK(r.players[0].route == left);
  CHECK(r.players[1].route == left);
  for (int p = 0; p < 2; ++p) {
    const PlannedTrajectory& pr = r.predictions[static_cast<std::size_t>(p)];
    const WorldObject& o = objs[static_cast<std::size_t>(p)];
    CHECK(std::hypot(pr.points[0].x - o.x, pr.points[0].y - o.y) < 0.1);
  }
  CHECK(ws.played_data(0).state(1).s == Approx(33.0).margin(0.05));
  CHECK(ws.played_data(1).state(1).s == Approx(18.0).margin(0.05));
}

TEST_CASE("N players: the order of passage is what the plan and the predictions say, undecided without a strategy",
          "[planner][players]") {
  const PlannerModel& m = model4();
  auto ws = m.create_workspace(3).value();
  PlanResult r = m.create_result();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-12.0, 12.0);
  int firsts = 0, seconds = 0, checked = 0, unsolved = 0;
  for (int run = 0; run < 60; ++run) {
    const double ds[3] = {U(rng), U(rng), U(rng)};
    const std::vector<WorldObject> objs = crowd(m, ds);
    const double ego_s = kEgoS + U(rng) * 0.5;
    plan(m, ws, snapshot(ego_at(m, ego_s, kEgoV), objs, 10.0 * run), Clock::time_point::max(), &r);  // no continuity
    if (r.status != PlanStatus::kEquilibrium && r.status != PlanStatus::kChecked && r.status != PlanStatus::kEvade) {
      for (int p = 0; p < r.num_players; ++p) {  // no strategy chosen: no order either
        CHECK(r.players[static_cast<std::size_t>(p)].strategy < 0);
        CHECK(r.players[static_cast<std::size_t>(p)].order == PassageOrder::kUndecided);
        ++unsolved;
      }
      continue;
    }
    for (int p = 0; p < r.num_players; ++p) {
      const PlayedRoadUser& u = r.players[static_cast<std::size_t>(p)];
      const ConflictZone& zone = m.route(u.route).zone;
      const PlannedTrajectory& pr = r.predictions[static_cast<std::size_t>(p)];
      const double start = ws.played_data(p).state(1).s;
      // Times from the published samples: each centre at the middle of their conflict zone.
      auto reach = [](const PlannedTrajectory& t, double distance) {
        if (distance <= 0.0) return 0.0;
        for (int q = 0; q < t.num_points; ++q)
          if (t.points[static_cast<std::size_t>(q)].s >= distance) return t.points[static_cast<std::size_t>(q)].t;
        return 1e300;
      };
      const double ego_t = reach(r.ego, 0.5 * (zone.a_enter + zone.a_exit) - r.ego_s);
      const double road_user_t = reach(pr, 0.5 * (zone.b_enter + zone.b_exit) - start);
      if (ego_t > 1e299 && road_user_t > 1e299) {
        CHECK(u.order == PassageOrder::kUndecided);
        continue;
      }
      if (std::fabs(ego_t - road_user_t) < 0.3) continue;  // too close to call from samples
      CAPTURE(run, p, ego_t, road_user_t, to_string(u.order));
      CHECK(u.order == (ego_t < road_user_t ? PassageOrder::kEgoFirst : PassageOrder::kRoadUserFirst));
      ++checked;
      (u.order == PassageOrder::kEgoFirst ? firsts : seconds) += 1;
    }
  }
  CHECK(checked >= 30);
  CHECK(firsts > 0);
  CHECK(seconds > 0);
  CHECK(unsolved >= 0);
}

TEST_CASE("N players: seeded crowded snapshots by the hundred, deterministic and allocation-free", "[planner][players][alloc]") {
  const PlannerModel& m = model4();
  auto a = m.create_workspace(5).value();
  auto b = m.create_workspace(5).value();
  PlanResult ra = m.create_result(), rb = m.create_result();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<std::vector<WorldObject>> snaps;
  std::vector<EgoPose> egos;
  for (int q = 0; q < 200; ++q) {
    double ds[3];
    for (double& x : ds) x = -20.0 + 30.0 * U(rng);
    std::vector<WorldObject> objs = crowd(m, ds);
    for (WorldObject& o : objs) {
      o.v = 8.0 * U(rng);
      if (U(rng) < 0.3) o.intent = Intent::kUnknown;
    }
    if (U(rng) < 0.2) objs.pop_back();
    snaps.push_back(objs);
    egos.push_back(ego_at(m, 15.0 + 20.0 * U(rng), 3.0 + 5.0 * U(rng)));
  }
  int three = 0, solved = 0;
  long allocations = -1;
  plan(m, a, snapshot(egos[0], snaps[0]), Clock::time_point::max(), &ra);  // warm-up
  {
    gnep_testing::AllocationScope scope;
    for (std::size_t q = 0; q < snaps.size(); ++q) plan(m, a, snapshot(egos[q], snaps[q], 0.1 * static_cast<double>(q)), Clock::time_point::max(), &ra);
    allocations = scope.count();
  }
#ifndef GNEP_SANITIZED
  CHECK(allocations == 0);
#else
  (void)allocations;  // the sanitizers replace the allocator
#endif
  plan(m, b, snapshot(egos[0], snaps[0]), Clock::time_point::max(), &rb);
  a = m.create_workspace(5).value();
  plan(m, a, snapshot(egos[0], snaps[0]), Clock::time_point::max(), &ra);
  for (std::size_t q = 0; q < snaps.size(); ++q) {
    plan(m, a, snapshot(egos[q], snaps[q], 0.1 * static_cast<double>(q)), Clock::time_point::max(), &ra);
    plan(m, b, snapshot(egos[q], snaps[q], 0.1 * static_cast<double>(q)), Clock::time_point::max(), &rb);
    CAPTURE(q);
    REQUIRE(ra.status == rb.status);
    CHECK(ra.num_players == rb.num_players);
    CHECK(ra.ego_strategy == rb.ego_strategy);
    CHECK(std::memcmp(&ra.j_exact, &rb.j_exact, sizeof(double)) == 0);
    CHECK(ra.num_players <= 3);
    CHECK(ra.num_players <= ra.objects_matched);
    std::set<std::int64_t> ids;
    for (int p = 0; p < ra.num_players; ++p) {
      const PlayedRoadUser& u = ra.players[static_cast<std::size_t>(p)];
      CHECK(u.id == rb.players[static_cast<std::size_t>(p)].id);
      CHECK(u.strategy == rb.players[static_cast<std::size_t>(p)].strategy);
      ids.insert(u.id);
      if (ra.status == PlanStatus::kEquilibrium || ra.status == PlanStatus::kChecked || ra.status == PlanStatus::kEvade) {
        CHECK(u.strategy >= 0);
        CHECK(u.strategy < m.route_game(u.route).num_strategies(1));
      }
    }
    CHECK(static_cast<int>(ids.size()) == ra.num_players);
    CHECK((ra.has_ego_plan || ra.status == PlanStatus::kEstop));
    three += ra.num_players == 3;
    solved += ra.solved;
  }
  CHECK(three >= 50);
  CHECK(solved >= 150);
}

TEST_CASE("N players: a repeated cycle keeps its equilibrium (the warm start), whatever the order of the list",
          "[planner][players]") {
  const PlannerModel& m = model4();
  auto ws = m.create_workspace(9).value();
  PlanResult r = m.create_result();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-10.0, 10.0);
  int kept = 0;
  for (int run = 0; run < 80; ++run) {
    const double ds[3] = {U(rng), U(rng), U(rng)};
    std::vector<WorldObject> objs = crowd(m, ds);
    const EgoPose ego = ego_at(m, kEgoS + 0.3 * U(rng), kEgoV);
    const double t = 10.0 * run;  // a fresh start each run (no continuity from the run before)
    plan(m, ws, snapshot(ego, objs, t), Clock::time_point::max(), &r);
    if (r.status != PlanStatus::kEquilibrium || r.solve_status != SolveStatus::kCertified) continue;
    const PlanResult first = r;
    std::reverse(objs.begin(), objs.end());  // the same road users, listed the other way round
    plan(m, ws, snapshot(ego, objs, t), Clock::time_point::max(), &r);
    CAPTURE(run);
    REQUIRE(r.status == PlanStatus::kEquilibrium);
    REQUIRE(r.num_players == first.num_players);
    CHECK(r.ego_strategy == first.ego_strategy);
    for (int p = 0; p < r.num_players; ++p) {
      CHECK(r.players[static_cast<std::size_t>(p)].id == first.players[static_cast<std::size_t>(p)].id);
      CHECK(r.players[static_cast<std::size_t>(p)].strategy == first.players[static_cast<std::size_t>(p)].strategy);
      CHECK(r.players[static_cast<std::size_t>(p)].order == first.players[static_cast<std::size_t>(p)].order);
    }
    ++kept;
  }
  CHECK(kept >= 40);
}

namespace {
// A drive of `cycles` cycles of 0.1 s: the road users at constant speed along their routes, the
// ego along its published plan (the plan's sample 0.1 s ahead; a plan-less cycle keeps its pose).
struct Drive {
  std::vector<WorldObject> objs;
  std::vector<int> routes;
  std::vector<double> s, v;
  EgoPose ego;
};
Drive drive_start(const PlannerModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Drive d;
  for (int i = 0; i < 3; ++i) {
    d.routes.push_back(route_index(m, kCrowd[i].route));
    d.s.push_back(kCrowd[i].s - 10.0 + 8.0 * U(rng));
    d.v.push_back(kCrowd[i].v + 2.0 * U(rng));
  }
  d.ego = ego_at(m, kEgoS - 10.0 + 4.0 * U(rng), kEgoV + U(rng));
  return d;
}
void drive_objects(const PlannerModel& m, Drive& d) {
  d.objs.clear();
  for (int i = 0; i < 3; ++i)
    d.objs.push_back(object_on(m, d.routes[static_cast<std::size_t>(i)], d.s[static_cast<std::size_t>(i)],
                               d.v[static_cast<std::size_t>(i)], 11 + i, intent_of(kCrowd[i].route.manoeuvre)));
}
void drive_step(Drive& d, const PlanResult& r) {
  for (int i = 0; i < 3; ++i) d.s[static_cast<std::size_t>(i)] += 0.1 * d.v[static_cast<std::size_t>(i)];
  if (!r.has_ego_plan) return;
  for (int q = 0; q < r.ego.num_points; ++q) {
    const TrajectoryPoint& p = r.ego.points[static_cast<std::size_t>(q)];
    if (p.t >= 0.1 - 1e-9) {
      d.ego = EgoPose{true, p.x, p.y, p.yaw, p.v, p.a};
      return;
    }
  }
}
}  // namespace

TEST_CASE("N players: drives with keep_order: deterministic and allocation-free, any kept equilibrium certified, off: "
          "never kept",
          "[planner][players][alloc]") {
  PlannerSpec spec_on = players_spec(4);
  spec_on.selection.keep_order = true;
  const PlannerModel on = PlannerModel::create(spec_on).value();
  const PlannerModel& off = model4();  // the default: off
  REQUIRE_FALSE(off.spec().selection.keep_order);
  int kept = 0, certified_kept = 0, cycles = 0;
  long allocations = 0;
  std::mt19937_64 rng(21);
  for (int run = 0; run < 16; ++run) {
    const bool compare = run < 8;  // a second workspace of the seed, and the model without keep_order
    const Drive start = drive_start(on, rng);
    auto a = on.create_workspace(40 + run).value();
    auto b = on.create_workspace(40 + run).value();
    auto c = off.create_workspace(40 + run).value();
    PlanResult ra = on.create_result(), rb = on.create_result(), rc = off.create_result();
    Drive da = start, dc = start;
    for (int cycle = 0; cycle < 45; ++cycle) {
      const double t = 0.1 * cycle;
      drive_objects(on, da);
      const WorldSnapshot sa = snapshot(da.ego, da.objs, t);
      {
        gnep_testing::AllocationScope scope;
        plan(on, a, sa, Clock::time_point::max(), &ra);
        allocations += scope.count();
      }
      CAPTURE(run, cycle);
      if (compare) {
        plan(on, b, sa, Clock::time_point::max(), &rb);
        REQUIRE(ra.status == rb.status);  // the same cycle twice: the same answer
        REQUIRE(ra.ego_strategy == rb.ego_strategy);
        REQUIRE(ra.order_kept == rb.order_kept);
        drive_objects(off, dc);
        plan(off, c, snapshot(dc.ego, dc.objs, t), Clock::time_point::max(), &rc);
        CHECK_FALSE(rc.order_kept);
        drive_step(dc, rc);
      }
      ++cycles;
      if (ra.order_kept) {
        ++kept;
        CHECK(ra.solve_status == SolveStatus::kCertified);
        {
          Profile eq{};  // the kept equilibrium (the published ego strategy may be the safety layer's)
          eq[0] = ra.equilibrium_strategy;
          for (int p = 0; p < ra.num_players; ++p) eq[static_cast<std::size_t>(p + 1)] = ra.players[static_cast<std::size_t>(p)].strategy;
          const CompositeGame g = played_game(on, a, ra);
          const double j = exact_criterion(g, CompositeGame::Data{}, eq);
          CHECK(j <= on.spec().solver.tolerance);
          certified_kept += j <= on.spec().solver.tolerance ? 1 : 0;
        }
      }
      drive_step(da, ra);
    }
  }
  CAPTURE(cycles, kept, certified_kept);
#ifndef GNEP_SANITIZED
  CHECK(allocations == 0);
#else
  (void)allocations;
#endif
  CHECK(certified_kept == kept);  // kept cycles are rare in open-loop drives: test_sim replays closed loops
}
