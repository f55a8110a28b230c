// Runs one planning cycle's library calls (set_states, then solve with 1 and with 2 threads, both
// paper cases at 160 x 160), and then planner cycles (gnep::plan on paper case 1's approach, the
// validated 72 grid, 1 and 2 solver threads), each on a thread whose stack is a painted buffer,
// and reports the deepest byte each touched. Exit 0 if every solve certified, every plan() gave a
// plan, and the stack used stayed within SOLVE_BOUND and PLAN_BOUND bytes (the worst cases
// tools/stack_bound.py computed from the call graph).
// Usage: stack_probe SOLVE_BOUND PLAN_BOUND
#include <gnep/gnep.hpp>
#include <gnep/planner/planner.hpp>

#include <pthread.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

constexpr std::size_t kStackBytes = 256 * 1024;  // the probe thread's whole stack
constexpr unsigned char kPaint = 0xA5;

struct Work {
  const gnep::GameModel* model[2];
  gnep::GameData* data[2];
  gnep::Solver* solver[2][2];  // [case][threads - 1]
  int certified = 0;
};

void* nothing(void*) { return nullptr; }

void* cycle(void* arg) {
  Work& w = *static_cast<Work*>(arg);
  for (int c = 0; c < 2; ++c) {
    gnep::AgentState st[2] = {w.data[c]->state(0), w.data[c]->state(1)};
    for (gnep::AgentState& s : st) s.s += 0.3;
    if (gnep::set_states(*w.model[c], *w.data[c], st, 2) != gnep::Errc::kOk) return nullptr;
    for (int t = 0; t < 2; ++t) {
      const gnep::SolveResult r = w.solver[c][t]->solve(*w.model[c], *w.data[c], gnep::SolveRequest{});
      w.certified += r.status == gnep::SolveStatus::kCertified;
    }
  }
  return nullptr;
}

struct Planning {
  const gnep::PlannerModel* model;
  gnep::PlannerWorkspace* workspace;
  gnep::PlanResult* result;
  int planned = 0, cycles = 0;
};

// 20 cycles of paper case 1's approach: the ego and the opponent 0.6 m further each 0.1 s.
void* planning(void* arg) {
  Planning& p = *static_cast<Planning*>(arg);
  const gnep::PlannerModel& m = *p.model;
  int opp = -1;
  for (int r = 0; r < m.num_routes(); ++r)
    if (m.route(r).route.from_arm == gnep::kArmSouthWest && m.route(r).route.manoeuvre == gnep::Manoeuvre::kLeft) opp = r;
  if (opp < 0) return nullptr;
  for (int c = 0; c < 20; ++c, ++p.cycles) {
    const double s = 30.0 + 0.6 * c;
    const gnep::PathPoint e = m.ego_path().at(s), o = m.route_path(opp).at(s);
    const gnep::WorldObject obj{7, o.x, o.y, o.yaw, 6.0, 0.0, gnep::Intent::kUnknown};
    gnep::WorldSnapshot snap;
    snap.time = 0.1 * c;
    snap.ego = gnep::EgoPose{true, e.x, e.y, e.yaw, 6.0, 0.0};
    snap.objects = &obj;
    snap.num_objects = 1;
    gnep::plan(m, *p.workspace, snap, gnep::Clock::time_point::max(), p.result);
    p.planned += p.result->has_ego_plan && p.result->solved;
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: stack_probe SOLVE_BOUND PLAN_BOUND\n");
    return 2;
  }
  const long bound = std::atol(argv[1]), plan_bound = std::atol(argv[2]);
  Work w{};
  std::vector<gnep::GameModel> models;
  std::vector<gnep::GameData> datas;
  std::vector<gnep::Solver> solvers;
  models.reserve(2);
  datas.reserve(2);
  solvers.reserve(4);
  for (gnep::PaperCase c : {gnep::PaperCase::kSimultaneousCrossing, gnep::PaperCase::kEarlyCrossing}) {
    models.push_back(gnep::GameModel::create(gnep::paper_scenario(c, 160, 160)).value());
    datas.push_back(models.back().create_data());
    for (int threads : {1, 2}) {
      gnep::SolverOptions o;
      o.threads = threads;
      solvers.push_back(gnep::Solver::create(models.back(), o).value());
    }
  }
  for (int c = 0; c < 2; ++c) {
    w.model[c] = &models[c];
    w.data[c] = &datas[c];
    w.solver[c][0] = &solvers[2 * c];
    w.solver[c][1] = &solvers[2 * c + 1];
  }
  // The deepest byte a thread running fn touches on a painted stack of its own (glibc also puts
  // the thread's descriptor and TLS at the top of a user-given stack: an empty thread's use is the
  // baseline, subtracted).
  auto stack_use = [](void* (*fn)(void*), void* arg) -> long {
    void* stack = std::aligned_alloc(4096, kStackBytes);
    std::memset(stack, kPaint, kStackBytes);
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstack(&attr, stack, kStackBytes);
    pthread_t th;
    if (pthread_create(&th, &attr, fn, arg) != 0) std::abort();
    pthread_join(th, nullptr);
    const unsigned char* p = static_cast<const unsigned char*>(stack);
    std::size_t untouched = 0;  // the stack grows down: painted bytes from the bottom
    while (untouched < kStackBytes && p[untouched] == kPaint) ++untouched;
    std::free(stack);
    return static_cast<long>(kStackBytes - untouched);
  };
  const long baseline = stack_use(nothing, nullptr);
  const long used = stack_use(cycle, &w) - baseline;
  std::printf("stack probe: %d of 4 solves certified; deepest stack use %ld bytes beyond an empty thread's %ld, "
              "computed bound %ld bytes\n", w.certified, used, baseline, bound);
  // The planner: the paper's case 1 as gnep-sim validates it (72 strategies each, with a stop).
  gnep::ScenarioSpec paper = gnep::paper_scenario(gnep::PaperCase::kSimultaneousCrossing);
  for (gnep::AgentSpec& a : paper.agents) a.grid = gnep::planner_grid(gnep::kValidatedGrid);
  long plan_used = 0;
  int planned = 0, cycles = 0;
  for (int threads : {1, 2}) {
    gnep::PlannerSpec spec = gnep::planner_spec(paper).value();
    spec.solver.threads = threads;
    gnep::PlannerModel model = gnep::PlannerModel::create(spec).value();
    gnep::PlannerWorkspace ws = model.create_workspace(1).value();
    gnep::PlanResult result = model.create_result();
    Planning p{&model, &ws, &result};
    const long u = stack_use(planning, &p) - baseline;
    plan_used = u > plan_used ? u : plan_used;
    planned += p.planned;
    cycles += p.cycles;
  }
  std::printf("stack probe: %d of %d plan() cycles planned after a solve; deepest stack use %ld bytes, "
              "computed bound %ld bytes\n", planned, cycles, plan_used, plan_bound);
  return w.certified == 4 && used <= bound && cycles == 40 && planned == cycles && plan_used <= plan_bound ? 0 : 1;
}
