// gnep-deadline-bench: how late a call returns after the deadline its caller gave — the measured
// bound on the time between two deadline checks plus the wrap-up after the last one (issue 19).
// For each solver and thread count on both paper cases: the undisturbed solve time T (median of 5),
// then N solves with deadlines uniform in [0, 1.1 T] after the call; for every solve the deadline
// cut, the overrun = return time - deadline (steady_clock). The same for the planner's plan()
// (paper case 1's approach, 20 states in turn, the validated grid): its steps before the solve
// (matching, set_states per candidate route) have no deadline check, so its overrun includes them
// when the deadline falls before they end. Last, plan()'s time against the number of road users it
// matches (1 .. 64, spread over every conflicting route): that fixed part grows with them.
#include "bench_support.hpp"
#include "cli.hpp"

#include <gnep/gnep.hpp>
#include <gnep/planner/planner.hpp>

#include <CLI/CLI.hpp>
#include <sys/mman.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double us_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

long g_rest_us = 0;  // --rest-us: untimed sleep after each timed call
int g_pin_cpu = -1;  // --pin: the calling thread's CPU (-1: not pinned)
bench::CpuMask g_unpinned;  // its mask before --pin: every solver is made with it

struct Overruns {
  std::vector<double> late_us;  // return - deadline, over the calls the deadline cut [us]
  int calls = 0, cut = 0;
  double undisturbed_us = 0.0;
};

json row_of(const Overruns& o) {
  const bench::Summary s = bench::summarize(o.late_us);
  return {{"calls", o.calls}, {"cut", o.cut}, {"undisturbed_us", o.undisturbed_us},
          {"overrun_us", {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}}}};
}

// The planner as gnep-sim validates it on paper case 1 (72 strategies each).
gnep::PlannerSpec validated_planner() {
  gnep::ScenarioSpec paper = gnep::paper_scenario(gnep::PaperCase::kSimultaneousCrossing);
  for (gnep::AgentSpec& a : paper.agents) a.grid = gnep::planner_grid(gnep::kValidatedGrid);
  return gnep::planner_spec(paper).value();
}

Overruns solver_overruns(const gnep::GameModel& model, const gnep::GameData& data, gnep::SolverKind kind, int threads,
                         int n, std::mt19937_64& rng) {
  gnep::SolverOptions o = gnep::SolverOptions::of(kind);
  o.threads = threads;
  auto solver = bench::made_unpinned(g_unpinned, g_pin_cpu, [&] { return gnep::Solver::create(model, o); });
  Overruns out;
  if (!solver) return out;
  std::vector<double> t;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = Clock::now();
    solver->solve(model, data, gnep::SolveRequest{});
    t.push_back(us_between(t0, Clock::now()));
  }
  std::sort(t.begin(), t.end());
  out.undisturbed_us = t[2];
  std::uniform_real_distribution<double> frac(0.0, 1.1);
  for (int c = 0; c < n; ++c, ++out.calls) {
    gnep::SolveRequest req;
    req.seed = static_cast<std::uint64_t>(c) + 1;
    const auto t0 = Clock::now();
    req.deadline = t0 + std::chrono::nanoseconds(static_cast<long long>(frac(rng) * out.undisturbed_us * 1e3));
    const gnep::SolveResult r = solver->solve(model, data, req);
    const auto t1 = Clock::now();
    bench::rest_us(g_rest_us);
    if (r.status != gnep::SolveStatus::kDeadline) continue;
    ++out.cut;
    out.late_us.push_back(std::max(0.0, us_between(req.deadline, t1)));
  }
  return out;
}

Overruns planner_overruns(int threads, int n, std::mt19937_64& rng) {
  gnep::PlannerSpec spec = validated_planner();
  spec.solver.threads = threads;
  Overruns out;
  auto model = gnep::PlannerModel::create(spec);
  if (!model) return out;
  auto ws = bench::made_unpinned(g_unpinned, g_pin_cpu, [&] { return model->create_workspace(1); });
  gnep::PlanResult result = model->create_result();
  int opp = 0;
  for (int r = 0; r < model->num_routes(); ++r)
    if (model->route(r).route.from_arm == gnep::kArmSouthWest && model->route(r).route.manoeuvre == gnep::Manoeuvre::kLeft) opp = r;
  gnep::WorldObject object;
  auto snapshot = [&](int c) {
    const double s = 30.0 + 0.6 * (c % 20);
    const gnep::PathPoint e = model->ego_path().at(s), o = model->route_path(opp).at(s);
    object = gnep::WorldObject{7, o.x, o.y, o.yaw, 6.0, 0.0, gnep::Intent::kUnknown};
    gnep::WorldSnapshot snap;
    snap.time = 0.1 * c;
    snap.ego = gnep::EgoPose{true, e.x, e.y, e.yaw, 6.0, 0.0};
    snap.objects = &object;
    snap.num_objects = 1;
    return snap;
  };
  std::vector<double> t;
  for (int c = 0; c < 20; ++c) {
    const auto t0 = Clock::now();
    gnep::plan(*model, *ws, snapshot(c), Clock::time_point::max(), &result);
    t.push_back(us_between(t0, Clock::now()));
  }
  std::sort(t.begin(), t.end());
  out.undisturbed_us = t[10];
  std::uniform_real_distribution<double> frac(0.0, 1.1);
  for (int c = 0; c < n; ++c, ++out.calls) {
    const gnep::WorldSnapshot snap = snapshot(c);
    const auto t0 = Clock::now();
    const auto deadline = t0 + std::chrono::nanoseconds(static_cast<long long>(frac(rng) * out.undisturbed_us * 1e3));
    gnep::plan(*model, *ws, snap, deadline, &result);
    const auto t1 = Clock::now();
    bench::rest_us(g_rest_us);
    if (!result.solved || result.solve_status != gnep::SolveStatus::kDeadline) continue;
    ++out.cut;
    out.late_us.push_back(std::max(0.0, us_between(deadline, t1)));
  }
  return out;
}

// plan() time [us] (p50, p99, max over `reps` cycles) with `objects` road users spread over the
// conflicting routes (each 2 m behind the previous one on its route, 10 to 40 m along it, 6 m/s).
json planner_scaling(int objects, int reps, int* matched) {
  gnep::PlannerSpec spec = validated_planner();
  spec.solver.threads = 1;
  auto model = gnep::PlannerModel::create(spec);
  if (!model) return {};
  auto ws = model->create_workspace(1);
  gnep::PlanResult result = model->create_result();
  std::vector<gnep::WorldObject> objs;
  for (int i = 0; i < objects; ++i) {
    const int r = i % model->num_routes();
    const double s = 10.0 + 2.0 * (i / model->num_routes()) + 3.0 * r;
    const gnep::PathPoint p = model->route_path(r).at(s);
    objs.push_back(gnep::WorldObject{100 + i, p.x, p.y, p.yaw, 6.0, 0.0, gnep::Intent::kUnknown});
  }
  std::vector<double> t;
  for (int c = 0; c < reps + 3; ++c) {
    const gnep::PathPoint e = model->ego_path().at(30.0 + 0.1 * (c % 5));
    gnep::WorldSnapshot snap;
    snap.time = 0.1 * c;
    snap.ego = gnep::EgoPose{true, e.x, e.y, e.yaw, 6.0, 0.0};
    snap.objects = objs.data();
    snap.num_objects = objects;
    const auto t0 = Clock::now();
    gnep::plan(*model, *ws, snap, Clock::time_point::max(), &result);
    if (c >= 3) t.push_back(us_between(t0, Clock::now()));
    bench::rest_us(g_rest_us);
  }
  *matched = result.objects_matched;
  const bench::Summary s = bench::summarize(t);
  return {{"kind", "plan_objects"}, {"objects", objects}, {"matched", result.objects_matched},
          {"hypotheses", result.hypotheses}, {"time_us", {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}}}};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::cli;
  CLI::App app{"gnep-deadline-bench: how late solve() and plan() return after their deadline", "gnep-deadline-bench"};
  int calls = 2000, grid = 160;
  std::uint64_t seed = 1;
  JsonTarget json_out;
  app.add_option("--calls", calls, "calls with a random deadline per configuration")->capture_default_str()->check(integer_in(1, 10000000));
  app.add_option("--grid", grid, "strategies per agent of the solver rows (N x N)")->capture_default_str()->check(integer_in(2, 1024));
  app.add_option("--seed", seed, "seed of the deadlines")->capture_default_str()->check(seed_value());
  int pin_cpu = -1, rt_priority = 0;
  app.add_option("--pin", pin_cpu, "pin the calling thread to this CPU (sched_setaffinity; the solvers are made "
                 "unpinned, so a 2-thread solver's worker keeps the process's CPUs)")->check(integer_in(0, 1023));
  app.add_option("--rt", rt_priority, "the calling thread and the 2-thread solvers' workers at SCHED_FIFO this priority, "
                 "memory locked (mlockall); 0: SCHED_OTHER")->capture_default_str()->check(integer_in(0, 99));
  app.add_option("--rest-us", g_rest_us, "untimed sleep after each call [us] (keeps an --rt run under the kernel's RT "
                 "throttling)")->capture_default_str()->check(CLI::Range(0L, 1000000L));
  add_json(app, &json_out, "the rows as JSON");
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  g_unpinned = bench::current_mask();
  g_pin_cpu = pin_cpu;
  if (pin_cpu >= 0 && !bench::pin_to(pin_cpu))
    return fail(app, kExitUsage, "--pin " + std::to_string(pin_cpu) + ": sched_setaffinity: " + std::strerror(errno));
  if (rt_priority > 0 && (mlockall(MCL_CURRENT | MCL_FUTURE) != 0 || !bench::set_fifo_self(rt_priority)))
    return fail(app, kExitUsage, "--rt " + std::to_string(rt_priority) + ": " + std::strerror(errno));
  std::FILE* text = json_out.to_stdout() ? stderr : stdout;
  std::string error;
  if (json_out.to_file() && !check_output_file(json_out.path, &error)) return fail(app, kExitIo, error);
  std::mt19937_64 rng(seed);
  json out;
  out["machine"] = {{"cores", bench::cores()}, {"cpu", bench::cpu_model()}};
  out["clock"] = "std::chrono::steady_clock";
  out["sched"] = rt_priority > 0 ? "SCHED_FIFO " + std::to_string(rt_priority) + ", mlockall" : std::string("SCHED_OTHER");
  out["pinned_cpu"] = pin_cpu;
  out["rest_us"] = g_rest_us;
  std::fprintf(text, "gnep-deadline-bench on %s (%d cores): %d calls per row, deadlines uniform in [0, 1.1 T]\n",
               bench::cpu_model().c_str(), bench::cores(), calls);
  std::fprintf(text, "%-12s %-6s %-8s %3s %12s %6s %10s %10s %10s\n", "what", "case", "solver", "thr", "T [us]", "cut",
               "late p50", "p99", "max [us]");
  auto print = [&](const char* what, int c, const char* solver, int threads, const Overruns& o) {
    const bench::Summary s = bench::summarize(o.late_us);
    std::fprintf(text, "%-12s %-6d %-8s %3d %12.1f %6d %10.1f %10.1f %10.1f\n", what, c, solver, threads, o.undisturbed_us,
                 o.cut, s.p50, s.p99, s.max);
  };
  for (gnep::PaperCase c : {gnep::PaperCase::kSimultaneousCrossing, gnep::PaperCase::kEarlyCrossing}) {
    auto model = gnep::GameModel::create(gnep::paper_scenario(c, grid, grid));
    if (!model) return fail(app, kExitUsage, model.error().message);
    const gnep::GameData data = model->create_data();
    for (gnep::SolverKind kind : {gnep::SolverKind::kPso, gnep::SolverKind::kIbr, gnep::SolverKind::kExhaustive})
      for (int threads : {1, 2}) {
        const Overruns o = solver_overruns(*model, data, kind, threads, calls, rng);
        print("solve", static_cast<int>(c), gnep::to_string(kind), threads, o);
        json row = row_of(o);
        row["kind"] = "solve";
        row["case"] = static_cast<int>(c);
        row["solver"] = gnep::to_string(kind);
        row["threads"] = threads;
        row["grid"] = {grid, grid};
        out["rows"].push_back(row);
      }
  }
  for (int threads : {1, 2}) {
    const Overruns o = planner_overruns(threads, calls, rng);
    print("plan", 1, "pso", threads, o);
    json row = row_of(o);
    row["kind"] = "plan";
    row["case"] = 1;
    row["threads"] = threads;
    row["grid"] = {gnep::kValidatedGrid, gnep::kValidatedGrid};
    out["rows"].push_back(row);
  }
  std::fprintf(text, "\nplan() time against the road users it matches (validated grid, 1 solver thread, 50 cycles each)\n");
  for (int objects : {1, 2, 4, 8, 16, 32, 64}) {
    int matched = 0;
    json row = planner_scaling(objects, 50, &matched);
    std::fprintf(text, "  %2d objects, %2d matched, %3d hypotheses: p50 %8.1f  p99 %8.1f  max %8.1f us\n", objects, matched,
                 row.value("hypotheses", 0), row["time_us"].value("p50", 0.0), row["time_us"].value("p99", 0.0),
                 row["time_us"].value("max", 0.0));
    out["rows"].push_back(row);
  }
  if (json_out.to_file() && !write_text_file(json_out.path, out.dump(2) + "\n", &error)) return fail(app, kExitIo, error);
  if (json_out.to_stdout()) std::cout << out.dump() << "\n";
  return kExitOk;
}
