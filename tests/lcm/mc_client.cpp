// gnep-sim's Monte Carlo through the daemon: every draw of gnep-sim's closed loop (its human driver
// model, its kinematic cars, its footprint check) with Ego planned by a running gnep-lcmd over LCM:
// each cycle the sim's state goes out as an object_list_t and the daemon's trajectory comes back
// (lock-step). Reports collisions, FALLBACKs (each with its status message), every status code and
// the latency (list published -> trajectory received).
//   gnep_lcm_mc_client CASE DRAWS SEED   (LCM_DEFAULT_URL: the udpm provider)
#include "lcm_test_support.hpp"
#include "snapshot.hpp"

#include "gnep_sim/closed_loop.hpp"
#include "gnep_sim/scenario.hpp"
#include "gnep_sim/summary.hpp"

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
  LcmPlanner(lcm_t* lcm, const gnep::ReferencePath& path) : lcm_(lcm), path_(&path), seq_(gnep::lcmd::wall_utime()) {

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
    m.objects.push_back(car(1, in.opp));
    m.num_objects = 1;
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
    plan->clear();
    set_ego_samples(t.points.data(), t.num_points, *path_, in.ego_f.s, plan);
    return r;
  }

  std::int64_t time_base_us = 0;  // utime of the draw's t = 0 [us]
  long lists = 0, missing = 0, fallbacks = 0;
  std::map<int, long> codes;
  std::map<std::string, long> err_planner_kinds;  // ERR_PLANNER answers by published status and reason
  std::vector<double> latency_ms;
  std::vector<std::string> fallback_notes;

 private:
  lcm_t* lcm_;
  const gnep::ReferencePath* path_;
  Answers answers_;
  std::int64_t seq_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s CASE DRAWS SEED\n", argv[0]);
    return 2;
  }
  const int which = std::atoi(argv[1]);
  const int draws = std::atoi(argv[2]);
  const std::uint64_t seed0 = std::strtoull(argv[3], nullptr, 10);
  lcm_t* lcm = lcm_create(nullptr);
  if (lcm == nullptr) {
    std::fprintf(stderr, "lcm_create failed (udpm needs a multicast route)\n");
    return 3;
  }
  const SimScenario base = paper_case(which, GridSize::kMonteCarlo);
  const gnep::Intersection map = gnep::Intersection::create(base.game.intersection).value();
  const gnep::ReferencePath ego_path = map.reference_path(base.game.agents[0].route).value();
  LcmPlanner planner(lcm, ego_path);
  RunOptions opt;
  opt.planner = &planner;
  int collisions = 0, stops = 0, incomplete = 0;
  std::vector<double> clearance;
  for (int d = 0; d < draws; ++d) {
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(d);
    const SimScenario sc = draws == 1 && seed == 1 ? base : perturbed(base, seed);
    planner.time_base_us = (static_cast<std::int64_t>(which) * 1000000 + d + 1) * 1000000000LL;
    const RunSummary s = run_closed_loop(sc, PlannerKind::kGnep, seed, opt).summary;
    collisions += s.collision;
    stops += s.ego_stopped;
    incomplete += !std::isfinite(s.ego_completion_s);
    clearance.push_back(s.min_clearance_m);
    if (s.collision) std::printf("collision: draw seed %llu\n", static_cast<unsigned long long>(seed));
  }
  std::printf("paper-case%d through gnep-lcmd: %d draws (seeds %llu..), collisions %d, stops %d, incomplete %d, "
              "clearance p5 %.2f / median %.2f m\n", which, draws, static_cast<unsigned long long>(seed0), collisions,
              stops, incomplete, percentile(clearance, 5.0), percentile(clearance, 50.0));
  std::printf("lists %ld, missing answers %ld, FALLBACK trajectories %ld; status codes (code: lists):", planner.lists,
              planner.missing, planner.fallbacks);
  for (const auto& [code, n] : planner.codes) std::printf(" %d: %ld", code, n);
  const double mx = planner.latency_ms.empty() ? 0.0 : *std::max_element(planner.latency_ms.begin(), planner.latency_ms.end());
  std::printf("\nlatency (list published -> trajectory received) ms: p50 %.2f, p99 %.2f, max %.2f over %zu lists\n",
              percentile(planner.latency_ms, 50.0), percentile(planner.latency_ms, 99.0), mx, planner.latency_ms.size());
  for (const auto& [kind, n] : planner.err_planner_kinds) std::printf("ERR_PLANNER %ld: %s\n", n, kind.c_str());
  for (const std::string& n : planner.fallback_notes) std::printf("FALLBACK: %s\n", n.c_str());
  lcm_destroy(lcm);
  return collisions == 0 && planner.missing == 0 ? 0 : 1;
}
