// The daemon's planning cycle (the library planner behind the LCM adaptation): the most critical
// opponent, the two-player plan with the opponent's prediction, the ego alone, and refusals.
// Map matching itself is the library's (tests/planner/test_planner.cpp).
#include "lcm_test_support.hpp"
#include "planner.hpp"

#include <gnep_lcm/trajectory_t.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;

namespace {

std::unique_ptr<Planner> small_planner() {
  PlannerOptions po;
  po.ego_strategies = po.opp_strategies = 30;
  std::string error;
  auto p = Planner::create(po, &error);
  INFO(error);
  REQUIRE(p);
  return p;
}

InputSnapshot snapshot_of(const gnep_lcm::object_list_t& m) {
  DecodeWorkspace ws{InboundCaps{}};
  InputSnapshot s;
  const auto bytes = encode(m);
  decode_and_check(bytes.data(), static_cast<int>(bytes.size()), ws, s);
  REQUIRE(s.code == S::OK);
  s.received = MonoClock::now();
  return s;
}

const Intersection& paper_map() {
  static const Intersection map = Intersection::create(IntersectionSpec{}).value();
  return map;
}

}  // namespace

TEST_CASE("the ego's left turn conflicts with routes from other arms", "[lcm][planner]") {
  auto planner = small_planner();
  const PlannerModel& model = planner->model();
  REQUIRE(model.num_routes() > 0);
  bool has_paper_opponent = false;
  for (int i = 0; i < model.num_routes(); ++i) {
    const PlannerRoute& r = model.route(i);
    CHECK(r.route.from_arm != 0);
    CHECK(r.zone.exists);
    has_paper_opponent |= r.route.from_arm == kArmSouthWest && r.route.manoeuvre == Manoeuvre::kLeft;
  }
  CHECK(has_paper_opponent);
}

TEST_CASE("paper case 1: a plan for the ego and a prediction of the opponent", "[lcm][planner]") {
  auto planner = small_planner();
  const InputSnapshot in = snapshot_of(paper_list(3, kNow));
  auto out = std::make_unique<PlanOutcome>();
  planner->plan(in, MonoClock::now() + std::chrono::seconds(2), *out);
  INFO(out->message.data());
  CHECK((out->code == S::OK || out->code == S::OK_APPROXIMATE));
  REQUIRE(out->has_ego_plan);
  REQUIRE(out->has_prediction);
  CHECK(out->opponent_id == 2);
  CHECK(out->num_conflicting == 1);
  CHECK(out->ego_plan.object_id == 1);
  CHECK(out->prediction.object_id == 2);
  CHECK(out->ego_plan.source_seq == 3);
  CHECK(out->ego_plan.source_utime == in.utime);
  REQUIRE(out->ego_plan.num_points == 81);  // 8 s at 0.1 s
  // The plan starts at the ego's state.
  CHECK(out->ego_plan.points[0].x == Approx(in.ego.x).margin(0.05));
  CHECK(out->ego_plan.points[0].y == Approx(in.ego.y).margin(0.05));
  CHECK(out->ego_plan.points[0].v == Approx(in.ego.v).margin(1e-6));
  CHECK(out->prediction.points[0].x == Approx(in.objects[0].x).margin(0.05));
  CHECK(out->ego_plan.points[80].t == Approx(8.0));
  CHECK(out->ego_plan.points[80].s > 0.0);

  // The next cycle warm-starts from this one and still plans.
  const InputSnapshot next = snapshot_of(paper_list(4, kNow, 28.7, 7.0, 33.75, 7.5));
  planner->plan(next, MonoClock::now() + std::chrono::seconds(2), *out);
  CHECK(out->has_ego_plan);
}

TEST_CASE("with no conflicting road user the ego plans alone", "[lcm][planner]") {
  auto planner = small_planner();
  SECTION("no objects") {
    const InputSnapshot in = snapshot_of(paper_list(1, kNow, 28.0, 7.0, 0, 0, false));
    auto out = std::make_unique<PlanOutcome>();
    planner->plan(in, MonoClock::now() + std::chrono::seconds(1), *out);
    CHECK(out->code == S::OK_EGO_ALONE);
    CHECK(out->has_ego_plan);
    CHECK_FALSE(out->has_prediction);
    CHECK(out->opponent_id == -1);
  }
  SECTION("an object far off the roads and one following the ego on its own arm") {
    auto m = paper_list(1, kNow, 28.0, 7.0, 0, 0, false);
    m.objects.push_back(make_car(5, 300.0, -300.0, 0.0, 5.0));
    m.objects.push_back(car_on_route(paper_map(), Route{0, Manoeuvre::kLeft}, 6, 15.0, 7.0));
    m.num_objects = 2;
    auto out = std::make_unique<PlanOutcome>();
    planner->plan(snapshot_of(m), MonoClock::now() + std::chrono::seconds(1), *out);
    CHECK(out->code == S::OK_EGO_ALONE);
    CHECK(out->num_conflicting == 0);
  }
  SECTION("an opponent already past the conflict zone") {
    const ReferencePath opp = paper_map().reference_path(Route{kArmSouthWest, Manoeuvre::kLeft}).value();
    auto m = paper_list(1, kNow, 28.0, 7.0, opp.length() - 5.0, 7.0, true);
    auto out = std::make_unique<PlanOutcome>();
    planner->plan(snapshot_of(m), MonoClock::now() + std::chrono::seconds(1), *out);
    CHECK(out->code == S::OK_EGO_ALONE);
  }
}

TEST_CASE("the most critical opponent is the one nearest in time to its conflict zone", "[lcm][planner]") {
  auto planner = small_planner();
  auto m = paper_list(1, kNow, 28.0, 7.0, 10.0, 7.5, true);  // id 2 far upstream
  m.objects.push_back(car_on_route(paper_map(), Route{kArmSouthWest, Manoeuvre::kLeft}, 9, 0.0, 1.0));
  // Another car from the north-west arm, close to the centre and fast.
  m.objects.push_back(car_on_route(paper_map(), Route{kArmNorthWest, Manoeuvre::kStraight}, 7, 40.0, 8.0));
  m.num_objects = 3;
  const InputSnapshot in = snapshot_of(m);
  auto out = std::make_unique<PlanOutcome>();
  planner->plan(in, MonoClock::now() + std::chrono::seconds(2), *out);
  INFO(out->message.data());
  CHECK(out->opponent_id == 7);
  CHECK(out->num_conflicting == 2);  // id 9 at 1 m/s is beyond --max-ttc
  CHECK(planner->last_result().objects_ignored == 1);
}

TEST_CASE("an ego off its lane gets its own code and the minimum-risk stop", "[lcm][planner]") {
  auto planner = small_planner();
  auto m = paper_list(1, kNow);
  m.ego = car_on_route(paper_map(), Route{kArmSouthWest, Manoeuvre::kLeft}, 1, 20.0, 5.0);  // another arm
  auto out = std::make_unique<PlanOutcome>();
  planner->plan(snapshot_of(m), MonoClock::now() + std::chrono::seconds(1), *out);
  CHECK(out->code == S::ERR_EGO_OFF_MAP);
  CHECK_FALSE(out->ego_matched);
  REQUIRE(out->has_ego_plan);
  CHECK(out->ego_plan.type == gnep_lcm::trajectory_t::TYPE_FALLBACK);
  CHECK(out->ego_plan.points[static_cast<std::size_t>(out->ego_plan.num_points - 1)].v == 0.0);
}

TEST_CASE("a deadline already past still returns at once", "[lcm][planner]") {
  auto planner = small_planner();
  const InputSnapshot in = snapshot_of(paper_list(3, kNow));
  auto out = std::make_unique<PlanOutcome>();
  planner->plan(in, MonoClock::now() - std::chrono::milliseconds(1), *out);
  INFO(out->message.data());
  // No profile in time and no earlier plan: the minimum-risk stop, coded DEADLINE_MISSED.
  CHECK(out->code == S::DEADLINE_MISSED);
  REQUIRE(out->has_ego_plan);
  CHECK(out->ego_plan.type == gnep_lcm::trajectory_t::TYPE_FALLBACK);
}

TEST_CASE("every solver the daemon offers plans paper case 1", "[lcm][planner]") {
  for (const char* kind : {"pso", "pso-paper", "exhaustive", "ibr"}) {
    DYNAMIC_SECTION(kind) {
      PlannerOptions po;  // the validated grids (kValidatedGrid): paper_grid(n) has no stop
      po.solver = kind;
      std::string error;
      auto planner = Planner::create(po, &error);
      INFO(error);
      REQUIRE(planner);
      auto out = std::make_unique<PlanOutcome>();
      planner->plan(snapshot_of(paper_list(1, kNow)), MonoClock::now() + std::chrono::seconds(5), *out);
      INFO(out->message.data());
      CHECK(out->code < 100);
      CHECK(out->has_ego_plan);
    }
  }
  PlannerOptions bad;
  bad.solver = "simulated-annealing";
  std::string error;
  CHECK_FALSE(Planner::create(bad, &error));
  CHECK_FALSE(error.empty());
}

TEST_CASE("the daemon refuses to publish a plan that breaks a vehicle limit: a status, no trajectory", "[lcm][planner]") {
  auto planner = small_planner();
  const InputSnapshot in = snapshot_of(paper_list(3, kNow));
  auto out = std::make_unique<PlanOutcome>();
  planner->plan(in, MonoClock::now() + std::chrono::seconds(2), *out);
  REQUIRE(out->has_ego_plan);
  const std::int16_t code = out->code;
  // What the library handed out passes, and publishing it again gives the same outcome.
  const gnep::PlanResult good = planner->last_result();
  REQUIRE(check_published(planner->model(), good).drivable());
  planner->publish(good, in, *out);
  CHECK(out->code == code);
  CHECK(out->has_ego_plan);
  struct Breach {
    const char* limit;
    void (*apply)(TrajectoryPoint&);
  };
  const Breach breaches[] = {
      {"a_max", [](TrajectoryPoint& p) { p.a = 9.0; }},
      {"curvature", [](TrajectoryPoint& p) { p.kappa = 0.9; }},  // tighter than the Zoe's turning circle
      {"a_lat", [](TrajectoryPoint& p) { p.kappa = 0.15; p.v = 7.0; }},
  };
  for (const Breach& b : breaches) {
    for (int at : {1, 20, 60}) {
      gnep::PlanResult bad = good;
      b.apply(bad.ego.points[static_cast<std::size_t>(at)]);
      const Drivability d = check_published(planner->model(), bad);
      CAPTURE(b.limit, at, to_string(d.limit), d.sample);
      REQUIRE_FALSE(d.drivable());
      auto refused = std::make_unique<PlanOutcome>();
      refused->has_ego_plan = true;  // stale from a last cycle: must be cleared
      planner->publish(bad, in, *refused);
      INFO(refused->message.data());
      CHECK(refused->code == S::ERR_PLANNER);
      CHECK_FALSE(refused->has_ego_plan);
      CHECK_FALSE(refused->has_prediction);
      const std::string msg = refused->message.data();
      CHECK(msg.find("refused") != std::string::npos);
      CHECK(msg.find(to_string(d.limit)) != std::string::npos);
    }
  }
}
