// Runs one planning cycle's library calls (set_states, then solve with 1 and with 2 threads, both
// paper cases at 160 x 160) on a thread whose stack is a painted buffer, and reports the deepest
// byte it touched. Exit 0 if every solve certified and the stack used stayed within BOUND bytes
// (the worst case tools/stack_bound.py computed from the call graph).
// Usage: stack_probe BOUND
#include <gnep/gnep.hpp>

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

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: stack_probe BOUND\n");
    return 2;
  }
  const long bound = std::atol(argv[1]);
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
  const long allowed = bound;
  return w.certified == 4 && used <= allowed ? 0 : 1;
}
