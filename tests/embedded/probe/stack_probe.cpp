// Runs one planning cycle's library calls (set_states, then solve with 1 and with 2 threads, both
// paper cases at 160 x 160), and then planner cycles (gnep::plan on paper case 1's approach, the
// validated 72 grid, 1 and 2 solver threads; with one road user, a 2-agent game, and with three on
// three arms, games of up to 4 agents), each on a thread whose stack is a painted buffer, and
// reports the deepest byte each touched. Then runs them all again on a thread whose stack ends at
// the bound plus a margin (a PROT_NONE guard below it: going deeper is a SIGSEGV, reported).
// Exit 0 if every solve certified, every plan() gave a plan, a 4-agent game was played, and the
// stack used stayed within SOLVE_BOUND and PLAN_BOUND bytes (the worst cases tools/stack_bound.py
// computed from the call graph).
// Usage: stack_probe SOLVE_BOUND PLAN_BOUND
#include <gnep/gnep.hpp>
#include <gnep/planner/planner.hpp>

#include <pthread.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <climits>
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
  int road_users = 1;  // 1: the paper's opponent; 3: and a car going straight on from each other arm
  int planned = 0, cycles = 0, max_agents = 0, gave_way = 0;  // gave_way: cycles giving way (GiveWayState not none)
};

// 20 cycles of paper case 1's approach: the ego and the road users 0.6 m further each 0.1 s.
void* planning(void* arg) {
  Planning& p = *static_cast<Planning*>(arg);
  const gnep::PlannerModel& m = *p.model;
  int routes[3] = {-1, -1, -1};
  for (int r = 0; r < m.num_routes(); ++r) {
    const gnep::Route& route = m.route(r).route;
    if (route.from_arm == gnep::kArmSouthWest && route.manoeuvre == gnep::Manoeuvre::kLeft) routes[0] = r;
    else if (route.from_arm != gnep::kArmSouthWest && route.manoeuvre == gnep::Manoeuvre::kStraight) {
      if (routes[1] < 0) routes[1] = r;
      else if (routes[2] < 0 && m.route(routes[1]).route.from_arm != route.from_arm) routes[2] = r;
    }
  }
  for (int q = 0; q < p.road_users; ++q)
    if (routes[q] < 0) return nullptr;
  for (int c = 0; c < 20; ++c, ++p.cycles) {
    const double s = 30.0 + 0.6 * c;
    const gnep::PathPoint e = m.ego_path().at(s);
    gnep::WorldObject objs[3];
    for (int q = 0; q < p.road_users; ++q) {
      const gnep::PathPoint o = m.route_path(routes[q]).at(s - 2.0 * q);
      objs[q] = gnep::WorldObject{7 + q, o.x, o.y, o.yaw, 6.0, 0.0, gnep::Intent::kUnknown};
    }
    gnep::WorldSnapshot snap;
    snap.time = 0.1 * c;
    snap.ego = gnep::EgoPose{true, e.x, e.y, e.yaw, 6.0, 0.0};
    snap.objects = objs;
    snap.num_objects = p.road_users;
    gnep::plan(m, *p.workspace, snap, gnep::Clock::time_point::max(), p.result);
    p.planned += p.result->has_ego_plan && p.result->solved;
    p.gave_way += p.result->give_way != gnep::GiveWayState::kNone;
    if (p.result->solved && p.result->num_players + 1 > p.max_agents) p.max_agents = p.result->num_players + 1;
  }
  return nullptr;
}

// The guarded run's SIGSEGV: the stack went past the bound plus the margin (on the alternate stack).
void overflowed(int) {
  const char msg[] = "stack probe: FAIL, the guarded run touched its guard page: stack beyond the bound plus margin\n";
  if (write(2, msg, sizeof msg - 1) < 0) _exit(3);
  _exit(3);
}

// The guarded thread: its own alternate signal stack (per thread), so that its overflow is reported.
struct Guarded {
  void* (*fn)(void*);
  void* arg;
};
char g_alt_stack[64 * 1024];
void* guarded_entry(void* arg) {
  stack_t ss{};
  ss.ss_sp = g_alt_stack;
  ss.ss_size = sizeof g_alt_stack;
  sigaltstack(&ss, nullptr);
  const Guarded& g = *static_cast<const Guarded*>(arg);
  return g.fn(g.arg);
}

// Runs fn on a thread whose stack ends `allowed` bytes below its top: the bytes under that
// (page-aligned down) are PROT_NONE. The stack is PTHREAD_STACK_MIN at least (128 KiB on aarch64).
void guarded_run(void* (*fn)(void*), void* arg, long allowed) {
  const long page = sysconf(_SC_PAGESIZE);
  std::size_t size = static_cast<std::size_t>((allowed / page + 2) * page);
  if (size < static_cast<std::size_t>(PTHREAD_STACK_MIN)) size = static_cast<std::size_t>(PTHREAD_STACK_MIN);
  size = (size + static_cast<std::size_t>(page) - 1) / static_cast<std::size_t>(page) * static_cast<std::size_t>(page);
  void* stack = std::aligned_alloc(static_cast<std::size_t>(page), size);
  if (stack == nullptr) std::abort();
  const std::size_t guard = (size - static_cast<std::size_t>(allowed)) / static_cast<std::size_t>(page) * static_cast<std::size_t>(page);
  if (guard > 0 && mprotect(stack, guard, PROT_NONE) != 0) std::abort();
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstack(&attr, stack, size);
  pthread_t th;
  Guarded g{fn, arg};
  if (pthread_create(&th, &attr, guarded_entry, &g) != 0) std::abort();
  pthread_join(th, nullptr);
  if (guard > 0) mprotect(stack, guard, PROT_READ | PROT_WRITE);
  std::free(stack);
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
  int planned = 0, cycles = 0, max_agents = 0, gave_way = 0;
  std::vector<gnep::PlannerModel> planners;
  planners.reserve(3);
  for (int threads : {1, 2}) {
    gnep::PlannerSpec spec = gnep::planner_spec(paper).value();
    spec.solver.threads = threads;
    planners.push_back(gnep::PlannerModel::create(spec).value());
  }
  {  // and the ego giving way: its arm and the opposite one minor (give-way signs), the straight cars on the priority road
    gnep::PlannerSpec spec = gnep::planner_spec(paper).value();
    spec.solver.threads = 2;
    spec.map.arms[gnep::kArmSouthWest].give_way = true;
    spec.map.arms[(gnep::kArmSouthWest + 2) % 4].give_way = true;
    planners.push_back(gnep::PlannerModel::create(spec).value());
  }
  auto plan_cycles = [&](bool painted, long allowed) {
    for (const gnep::PlannerModel& model : planners)
      for (int users : {1, 3}) {
        gnep::PlannerWorkspace ws = model.create_workspace(1).value();
        gnep::PlanResult result = model.create_result();
        Planning p{&model, &ws, &result, users};
        if (painted) {
          const long u = stack_use(planning, &p) - baseline;
          plan_used = u > plan_used ? u : plan_used;
        } else {
          guarded_run(planning, &p, allowed);
        }
        planned += p.planned;
        cycles += p.cycles;
        gave_way += p.gave_way;
        max_agents = p.max_agents > max_agents ? p.max_agents : max_agents;
      }
  };
  plan_cycles(true, 0);
  std::printf("stack probe: %d of %d plan() cycles planned after a solve (games of up to %d agents; %d giving way); "
              "deepest stack use %ld bytes, computed bound %ld bytes\n", planned, cycles, max_agents, gave_way, plan_used,
              plan_bound);
  const bool painted_ok = w.certified == 4 && used <= bound && cycles == 120 && planned == cycles && max_agents == 4 &&
                          gave_way > 0 &&
                          plan_used <= plan_bound;
  std::fflush(stdout);  // the guarded runs' overflow ends the process with _exit
  // Again, on stacks that end at the bound plus a margin (the empty thread's own use on top).
  constexpr long kMargin = 1024;
  struct sigaction sa{};
  sa.sa_handler = overflowed;
  sa.sa_flags = SA_ONSTACK;
  sigaction(SIGSEGV, &sa, nullptr);
  Work g = w;
  g.certified = 0;
  guarded_run(cycle, &g, baseline + bound + kMargin);
  planned = cycles = max_agents = 0;
  plan_cycles(false, baseline + plan_bound + kMargin);
  std::printf("stack probe: on stacks of the bound + %ld bytes (+ the empty thread's %ld) with a guard page below: "
              "%d of 4 solves certified, %d of %d plan() cycles planned, no overflow\n", kMargin, baseline, g.certified,
              planned, cycles);
  const bool guarded_ok = g.certified == 4 && cycles == 120 && planned == cycles && max_agents == 4;
  return painted_ok && guarded_ok ? 0 : 1;
}
