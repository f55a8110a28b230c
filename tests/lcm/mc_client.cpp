// gnep-sim's Monte Carlo through the daemon: every draw of gnep-sim's closed loop (its human driver
// model, its kinematic cars, its footprint check) with Ego planned by a running gnep-lcmd over LCM:
// each cycle the sim's state goes out as an object_list_t and the daemon's trajectory comes back
// (lock-step). Reports collisions, FALLBACKs (each with its status message), every status code,
// the latency (list published -> trajectory received), every received plan checked against the
// ego's limits (gnep::check_drivable: the vehicle's for a normal plan, the emergency limits for a
// FALLBACK) and the executed motion (p95 over draws of each draw's largest jerk, steering rate).
// Fails on a collision of Ego, a missing answer, an undrivable plan, more than 10 % of the lists
// answered with a FALLBACK, or (paper cases) an executed-jerk p95 over the limit.
// CASE: 1 or 2 (the paper cases), or a built-in of gnep-sim (three-cars, four-cars, ...: every car
// in the list; the executed-jerk bound is then reported, not asserted: it is the paper cases' claim).
// --compare: each draw also in gnep-sim's own closed loop with its planner seeded as gnep-lcmd's
// (gnep::drive_seed(kCar), as gnep-sim's Monte Carlo seeds it by default since 2026-12-17):
// reports its Ego collisions and stops and how many draws executed identically, step for step
// (a draw differs where the daemon's deadline cut a solve short; not asserted: timing).
// One draw: DRAWS 1, SEED its seed (seed 1 alone is the nominal scenario, as gnep-sim's --runs 1).
//   gnep_lcm_mc_client CASE DRAWS SEED [--compare]   (LCM_DEFAULT_URL: the udpm provider)
#include "lcm_test_support.hpp"
#include "snapshot.hpp"

#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/scenario.hpp"
#include "gnep_sim/summary.hpp"

#include <gnep/planner/drivability.hpp>
#include <gnep/planner/planner.hpp>

#include <gnep_lcm/object_list_t.hpp>
#include <gnep_lcm/planner_status_t.hpp>
#include <gnep_lcm/trajectory_t.hpp>
#include <lcm/lcm.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

using namespace gnep_sim;
using Clock = std::chrono::steady_clock;

namespace {

struct Answers {
  std::int64_t want = -1;
  bool have_traj = false, have_status = false;
  gnep_lcm::trajectory_t traj;
  gnep_lcm::planner_status_t status;
};

void on_traj(const lcm_recv_buf_t* rb, const char*, void* user) {
  auto* a = static_cast<Answers*>(user);
  gnep_lcm::trajectory_t m;
  if (m.decode(rb->data, 0, static_cast<int>(rb->data_size)) <= 0 || m.source_seq != a->want) return;
  a->traj = m;
  a->have_traj = true;
}
void on_status(const lcm_recv_buf_t* rb, const char*, void* user) {
  auto* a = static_cast<Answers*>(user);
  gnep_lcm::planner_status_t m;
  if (m.decode(rb->data, 0, static_cast<int>(rb->data_size)) <= 0 || m.source_seq != a->want) return;
  a->status = m;
  a->have_status = true;
}

gnep_lcm::object_t car(std::int64_t id, const CarState& c) {
  gnep_lcm::object_t o = gnep::lcmd::test::make_car(id, c.x, c.y, c.yaw, c.v);
  o.a = c.a;
  return o;
}

// Ego planned by the daemon, one list per cycle.
class LcmPlanner final : public Planner {
 public:
  // seq from the wall clock: increasing across client processes talking to one daemon.
  LcmPlanner(lcm_t* lcm, const gnep::ReferencePath& path, const gnep::PlannerSpec& spec)
      : lcm_(lcm), path_(&path), spec_(spec), seq_(gnep::lcmd::wall_utime()) {

    lcm_subscribe(lcm_, "GNEP_TRAJECTORY", &on_traj, &answers_);
    lcm_subscribe(lcm_, "GNEP_STATUS", &on_status, &answers_);
  }
  const char* name() const noexcept override { return "gnep-lcmd"; }
  PlanResult plan(const PlannerInput& in, Plan* plan) override {
    gnep_lcm::object_list_t m;
    m.seq = ++seq_;
    m.frame_id = "map";
    m.has_ego = 1;
    m.ego = car(0, in.ego);
    for (int j = 0; j < in.num_others; ++j) m.objects.push_back(car(j + 1, in.others[static_cast<std::size_t>(j)]));
    m.num_objects = in.num_others;
    // The sim's clock at the car's resolution, each draw 1000 s after the last: the daemon's last
    // plan ages in sim time (its reuse window), as in gnep-sim (the daemon runs with its time gate
    // open: run_mc_closed_loop.sh).
    m.utime = time_base_us + std::llround(in.time * 1e6);
    answers_ = Answers{};
    answers_.want = m.seq;
    const auto bytes = gnep::lcmd::test::encode(m);
    const auto t0 = Clock::now();
    lcm_publish(lcm_, "GNEP_OBJECT_LIST", bytes.data(), static_cast<unsigned>(bytes.size()));
    double latency = -1.0;
    while (!(answers_.have_status && (answers_.have_traj || answers_.status.trajectory_type < 0))) {
      if (Clock::now() - t0 > std::chrono::seconds(3)) break;
      lcm_handle_timeout(lcm_, 10);
      if (answers_.have_traj && latency < 0.0)
        latency = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    PlanResult r;
    ++lists;
    if (!answers_.have_status) {
      ++missing;
      r.status = "missing";
      return r;  // the last plan stays (its times age with the follower)
    }
    ++codes[answers_.status.code];
    r.status = "code " + std::to_string(answers_.status.code);
    if (answers_.status.code == gnep_lcm::planner_status_t::ERR_PLANNER) {
      // "<what was published> (<reason>; solve <status>): ...": tallied by that head.
      const std::string& msg = answers_.status.message;
      ++err_planner_kinds[msg.substr(0, msg.find("):") == std::string::npos ? msg.size() : msg.find("):") + 1)];
    }
    if (!answers_.have_traj) return r;
    latency_ms.push_back(latency);
    r.solver_ms = latency;
    const gnep_lcm::trajectory_t& t = answers_.traj;
    if (t.type != gnep_lcm::trajectory_t::TYPE_NORMAL) {
      ++fallbacks;
      if (fallback_notes.size() < 20) fallback_notes.push_back(answers_.status.message);
    }
    check(t);
    plan->clear();
    // From the library's map matching of the ego (its nearest point on the path), as gnep-sim's
    // planner (the planner's ego_s): a projection started elsewhere ends up to 1e-6 m away.
    set_ego_samples(t.points.data(), t.num_points, *path_, path_->project(gnep::Vec2(in.ego.x, in.ego.y)).s, plan);
    return r;
  }

  std::int64_t time_base_us = 0;  // utime of the draw's t = 0 [us]
  long lists = 0, missing = 0, fallbacks = 0;
  std::map<int, long> codes;
  std::map<std::string, long> err_planner_kinds;  // ERR_PLANNER answers by published status and reason
  std::vector<double> latency_ms;
  std::vector<std::string> fallback_notes;
  long plans_checked = 0, plans_undrivable = 0;
  std::vector<std::string> undrivable_notes;

 private:
  // The received plan against the limits the library publishes it within.
  void check(const gnep_lcm::trajectory_t& t) {
    gnep::PlannedTrajectory p;
    p.num_points = std::min(t.num_points, gnep::kMaxPlanPoints);
    for (int q = 0; q < p.num_points; ++q) {
      const auto& x = t.points[static_cast<std::size_t>(q)];
      p.points[static_cast<std::size_t>(q)] = gnep::TrajectoryPoint{x.t, x.x, x.y, x.yaw, x.v, x.a, x.kappa, x.s};
    }
    const bool fallback = t.type != gnep_lcm::trajectory_t::TYPE_NORMAL;
    const gnep::Drivability d = gnep::check_published(
        spec_, fallback ? gnep::PlanStatus::kFallbackStop : gnep::PlanStatus::kEquilibrium, p);
    ++plans_checked;
    if (d.drivable()) return;
    ++plans_undrivable;
    if (undrivable_notes.size() < 20)
      undrivable_notes.push_back(std::string(gnep::to_string(d.limit)) + " at point " + std::to_string(d.sample) +
                                 ": " + std::to_string(d.value) + " > " + std::to_string(d.bound));
  }

  lcm_t* lcm_;
  const gnep::ReferencePath* path_;
  gnep::PlannerSpec spec_;
  Answers answers_;
  std::int64_t seq_;
};

}  // namespace

int main(int argc, char** argv) {
  const bool compare = argc == 5 && std::string(argv[4]) == "--compare";
  if (argc != 4 && !compare) {
    std::fprintf(stderr, "usage: %s CASE DRAWS SEED [--compare] (CASE: 1, 2 or a gnep-sim built-in, e.g. four-cars)\n",
                 argv[0]);
    return 2;
  }
  const std::string name = argv[1];
  const bool paper = name == "1" || name == "2";
  const int which = paper ? std::atoi(argv[1]) : 2;  // the built-ins' clock: after case 2's (offset below)
  SimScenario base;
  if (paper) base = paper_case(which, GridSize::kMonteCarlo);
  else if (!builtin_scenario(name, GridSize::kMonteCarlo, &base)) {
    std::fprintf(stderr, "unknown scenario '%s'\n", name.c_str());
    return 2;
  }
  const int draws = std::atoi(argv[2]);
  const std::uint64_t seed0 = std::strtoull(argv[3], nullptr, 10);
  lcm_t* lcm = lcm_create(nullptr);
  if (lcm == nullptr) {
    std::fprintf(stderr, "lcm_create failed (udpm needs a multicast route)\n");
    return 3;
  }
  const gnep::Intersection map = gnep::Intersection::create(base.game.intersection).value();
  const gnep::ReferencePath ego_path = map.reference_path(base.game.agents[0].route).value();
  // The daemon's spec as gnep-sim validates it (gnep-lcmd's defaults: the same vehicle and limits).
  gnep::ScenarioSpec duel = base.game;  // the ego and the model of every other road user (agent 1's)
  duel.agents.resize(2);
  const gnep::PlannerSpec spec = gnep::planner_spec(duel).value();
  LcmPlanner planner(lcm, ego_path, spec);
  RunOptions opt;
  opt.planner = &planner;
  opt.keep_trace = compare;
  // --compare: every draw also in gnep-sim's own closed loop, its planner seeded as gnep-lcmd's
  // (gnep::drive_seed(kCar), gnep-sim's default): the same draw must give the same executed motion
  // of every car, step for step.
  int same_draws = 0, sim_collisions = 0, sim_stops = 0;
  std::vector<std::string> differing;
  int collisions = 0, human_collisions = 0, stops = 0, incomplete = 0;
  std::vector<double> clearance, jerk_lon, jerk_lat, steer, steer_rate;
  for (int d = 0; d < draws; ++d) {
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(d);
    const SimScenario sc = draws == 1 && seed == 1 ? base : perturbed(base, seed);
    // Each scenario its own span of the clock (within --stale-ms of the wall clock: a built-in after case 2's).
    const std::int64_t offset = paper ? 0 : 100000 + 1000 * static_cast<std::int64_t>(name.size());
    planner.time_base_us = (static_cast<std::int64_t>(which) * 1000000 + offset + d + 1) * 1000000000LL;
    const RunRecord rec = run_closed_loop(sc, PlannerKind::kGnep, seed, opt);
    const RunSummary& s = rec.summary;
    if (compare) {
      GnepPlanner own(sc, GameSolverKind::kPso, gnep::drive_seed(gnep::DriveSeeding::kCar));
      RunOptions o;
      o.planner = &own;
      o.keep_trace = true;
      const RunRecord ref = run_closed_loop(sc, PlannerKind::kGnep, seed, o);
      bool same = ref.rows.size() == rec.rows.size();
      std::size_t first = 0;
      for (; same && first < ref.rows.size(); ++first)
        for (std::size_t i = 0; same && i < ref.rows[first].cars.size(); ++i) {
          const CarState &a = ref.rows[first].cars[i], &b = rec.rows[first].cars[i];
          same = a.x == b.x && a.y == b.y && a.yaw == b.yaw && a.v == b.v && a.a == b.a;
        }
      same_draws += same;
      if (!same && differing.size() < 20)
        differing.push_back(std::to_string(seed) + " (from cycle " + std::to_string(first == 0 ? 0 : first - 1) + ")");
      bool hit = false;
      for (const std::string& pair : ref.summary.collision_pairs) hit = hit || pair.rfind("0-", 0) == 0;
      sim_collisions += hit;
      sim_stops += ref.summary.ego_stopped;
      if (hit) std::printf("gnep-sim (planner seed 1): Ego collision, draw seed %llu\n", static_cast<unsigned long long>(seed));
    }
    // Ego's collisions fail the run; two humans colliding is the human model's (reported).
    bool ego_hit = false;
    for (const std::string& pair : s.collision_pairs) ego_hit = ego_hit || pair.rfind("0-", 0) == 0;
    collisions += ego_hit;
    human_collisions += s.collision && !ego_hit;
    stops += s.ego_stopped;
    incomplete += !std::isfinite(s.ego_completion_s);
    clearance.push_back(s.min_clearance_m);
    jerk_lon.push_back(s.ego_max_jerk_long);
    jerk_lat.push_back(s.ego_max_jerk_lat);
    steer.push_back(s.ego_max_steer);
    steer_rate.push_back(s.ego_max_steer_rate);
    if (s.collision) std::printf("collision (%s): draw seed %llu\n", ego_hit ? "Ego" : "two humans",
                                 static_cast<unsigned long long>(seed));
  }
  std::printf("%s through gnep-lcmd: %d cars, %d draws (seeds %llu..), Ego collisions %d (humans alone %d), stops %d, incomplete %d, "
              "clearance p5 %.2f / median %.2f m\n", base.name.c_str(), static_cast<int>(base.game.agents.size()), draws, static_cast<unsigned long long>(seed0), collisions,
              human_collisions, stops, incomplete, percentile(clearance, 5.0), percentile(clearance, 50.0));
  if (compare) {
    std::printf("gnep-sim's own loop, planner seeded as gnep-lcmd's: Ego collisions %d, stops %d; draws identical "
                "step for step (every car's state) %d of %d", sim_collisions, sim_stops, same_draws, draws);
    for (const std::string& d : differing) std::printf("%s %s", &d == &differing.front() ? "; differing:" : ",", d.c_str());
    std::printf("\n");
  }
  std::printf("lists %ld, missing answers %ld, FALLBACK trajectories %ld; status codes (code: lists):", planner.lists,
              planner.missing, planner.fallbacks);
  for (const auto& [code, n] : planner.codes) std::printf(" %d: %ld", code, n);
  const double mx = planner.latency_ms.empty() ? 0.0 : *std::max_element(planner.latency_ms.begin(), planner.latency_ms.end());
  std::printf("\nlatency (list published -> trajectory received) ms: p50 %.2f, p99 %.2f, max %.2f over %zu lists\n",
              percentile(planner.latency_ms, 50.0), percentile(planner.latency_ms, 99.0), mx, planner.latency_ms.size());
  for (const auto& [kind, n] : planner.err_planner_kinds) std::printf("ERR_PLANNER %ld: %s\n", n, kind.c_str());
  for (const std::string& n : planner.fallback_notes) std::printf("FALLBACK: %s\n", n.c_str());
  const gnep::VehicleLimits& car = spec.ego.vehicle.limits;
  const double p95_lon = percentile(jerk_lon, 95.0), p95_lat = percentile(jerk_lat, 95.0);
  std::printf("executed motion, p95 / max over draws of each draw's largest: jerk lon %.2f / %.2f, lat %.2f / %.2f "
              "m/s^3 (limits %.2f, %.2f); steer %.3f / %.3f rad; steer rate %.3f / %.3f rad/s (limit %.2f)\n",
              p95_lon, *std::max_element(jerk_lon.begin(), jerk_lon.end()), p95_lat,
              *std::max_element(jerk_lat.begin(), jerk_lat.end()), car.j_lon_max, car.j_lat_max, percentile(steer, 95.0),
              *std::max_element(steer.begin(), steer.end()), percentile(steer_rate, 95.0),
              *std::max_element(steer_rate.begin(), steer_rate.end()), car.steer_rate_max);
  std::printf("received plans checked against the ego's limits: %ld, undrivable %ld\n", planner.plans_checked,
              planner.plans_undrivable);
  for (const std::string& n : planner.undrivable_notes) std::printf("UNDRIVABLE: %s\n", n.c_str());
  lcm_destroy(lcm);
  const bool motion_ok = !paper || (p95_lon <= car.j_lon_max && p95_lat <= car.j_lat_max);
  if (!motion_ok) std::printf("FAILED: executed jerk p95 over the vehicle's limit\n");
  // Most lists answered with a plan of the game (a FALLBACK is the exception, not the answer).
  const bool planned = planner.fallbacks * 10 <= planner.lists;
  if (!planned) std::printf("FAILED: more than 10 %% of the lists answered with a FALLBACK\n");
  return collisions == 0 && planner.missing == 0 && planner.plans_undrivable == 0 && motion_ok && planned ? 0 : 1;
}
