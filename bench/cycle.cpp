#include "cycle.hpp"

#include "bench_support.hpp"
#include "counting_allocator.hpp"
#include "gnep_sim/gnep_planner.hpp"
#include "gnep_sim/scenario_json.hpp"
#include "gnep_sim/snapshot_log.hpp"

#include <gnep/gnep.hpp>
#include <gnep/planner/planner.hpp>

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>

namespace bench {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// One recorded run, planned again: its planner (built from the recording's scenario at the
// bench's grid) and, for the parts alone, its own game data per route and a solver.
struct Replay {
  const gnep_sim::SnapshotRun* run = nullptr;
  std::unique_ptr<gnep::PlannerModel> model;
  gnep::PlannerWorkspace workspace;
  gnep::PlanResult result;
  std::vector<gnep::GameData> alone;  // per route
  std::unique_ptr<gnep::Solver> solver;
  std::unique_ptr<gnep::Solver> by_threads[2];  // --compare-threads: 1 and 2 threads
  std::vector<gnep::WorldSnapshot> snapshots;
};

std::string make_replay(const gnep_sim::SnapshotRun& run, int grid, const CycleOptions& o, Replay* out) {
  gnep_sim::SimScenario sc = gnep_sim::scenario_from_json(run.scenario);
  for (gnep::AgentSpec& a : sc.game.agents) a.grid = gnep::planner_grid(grid);
  const auto kind = run.solver == "exhaustive" ? gnep_sim::GameSolverKind::kExhaustive : gnep_sim::GameSolverKind::kPso;
  gnep::PlannerSpec spec = gnep_sim::planner_spec(sc, kind);
  spec.solver.threads = o.threads;
  if (o.threads > 1) spec.solver.worker_priority = o.rt_priority;  // the worker as the planning thread
  auto model = gnep::PlannerModel::create(spec);
  if (!model) return "planner: " + model.error().message;
  out->run = &run;
  out->model = std::make_unique<gnep::PlannerModel>(std::move(model.value()));
  auto ws = out->model->create_workspace(run.planner_seed);
  if (!ws) return "planner workspace: " + ws.error().message;
  out->workspace = std::move(ws.value());
  out->result = out->model->create_result();
  for (int r = 0; r < out->model->num_routes(); ++r) out->alone.push_back(out->model->route_game(r).create_data());
  if (out->model->num_routes() > 0) {
    auto s = gnep::Solver::create(out->model->route_game(0), spec.solver);
    if (!s) return "solver: " + s.error().message;
    out->solver = std::make_unique<gnep::Solver>(std::move(s.value()));
    for (int t = 0; t < 2 && o.compare_threads; ++t) {
      gnep::SolverOptions so = spec.solver;
      so.threads = t + 1;
      auto st = gnep::Solver::create(out->model->route_game(0), so);
      if (!st) return "solver: " + st.error().message;
      out->by_threads[t] = std::make_unique<gnep::Solver>(std::move(st.value()));
    }
  }
  for (const gnep_sim::RecordedCycle& c : run.cycles) out->snapshots.push_back(c.snapshot());
  return {};
}

int recording_grid(const gnep_sim::SnapshotRun& run) {
  return run.scenario.value("grid", std::string("paper")) == "paper" ? gnep::kPaperExperimentGrid : gnep::kValidatedGrid;
}

json summary_json(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  json j;
  for (const auto& [name, q] : {std::pair{"p50", 50.0}, {"p99", 99.0}, {"p99.9", 99.9}, {"p99.99", 99.99}, {"p99.999", 99.999}})
    j[name] = gnep_stats::percentile(v, q);
  j["max"] = gnep_stats::max_of(v);
  j["n"] = v.size();
  return j;
}

// One timed cycle's plan() by step, and where it came from (for the worst cycles' breakdown).
struct CycleSteps {
  gnep::PlanStepTimes ms;
  double total_ms = 0.0;
  long n = 0;                  // the cycle's number in the timed loop (warm-up included)
  std::size_t run = 0, at = 0; // the recording's run and cycle
  gnep::PlanStatus status = gnep::PlanStatus::kEstop;
  double on_cpu_ms = 0.0;      // the planning thread's CPU time over the cycle (CLOCK_THREAD_CPUTIME_ID):
                               // total - on_cpu is time it was not running (preempted, or the vCPU stolen)
};

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Times {
  std::vector<double> cycle, set_states, solve, full_sampling, solve_by_threads[2];
  std::vector<CycleSteps> steps;
  long thread_mismatches = 0;
  std::array<long, gnep::kNumPlanStatuses> statuses{};
  std::array<long, gnep::kMaxAgents + 1> agents{};  // timed cycles by the played game's agents (0: no game)
  long mismatches = 0, checked = 0, no_plan = 0;
};


// The timed loop: the recording's cycles in order (runs one after the other), again from the start
// until `timed` cycles after `warmup` untimed ones. The first pass checks Ego's strategies against
// the recording when `check`.
void replay(std::vector<Replay>& replays, const CycleOptions& o, long timed, bool check, Times* t, long* allocations) {
  const long warmup = o.warmup;
  long pass_len = 0;
  for (const Replay& r : replays) pass_len += static_cast<long>(r.snapshots.size());
  t->cycle.reserve(static_cast<std::size_t>(timed));
  t->set_states.reserve(static_cast<std::size_t>(timed));
  t->solve.reserve(static_cast<std::size_t>(timed));
  t->full_sampling.reserve(static_cast<std::size_t>(timed));
  t->steps.reserve(static_cast<std::size_t>(timed));
  for (auto& v : t->solve_by_threads) v.reserve(static_cast<std::size_t>(timed));
  std::size_t ri = 0, ci = 0;
  for (long n = 0; n < warmup + timed; ++n) {
    if (n == warmup) gnep_testing::arm_allocation_counter();
    Replay& r = replays[ri];
    const gnep::WorldSnapshot& snap = r.snapshots[ci];
    const double c0 = thread_cpu_ms();
    const auto t0 = Clock::now();
    gnep::plan(*r.model, r.workspace, snap, gnep::Clock::time_point::max(), &r.result);
    const auto t1 = Clock::now();
    const double c1 = thread_cpu_ms();
    const gnep::PlanResult& res = r.result;
    if (!o.plan_only && res.solved && res.opponent_route >= 0 && res.num_players == 1) {  // the played game's parts alone
      const int route = res.opponent_route;
      const gnep::GameData& played = r.workspace.played_data(0);
      const gnep::AgentState st[2] = {played.state(0), played.state(1)};
      const gnep::GameModel& game = r.model->route_game(route);
      gnep::GameData& mine = r.alone[static_cast<std::size_t>(route)];
      const auto t2 = Clock::now();
      gnep::set_states(game, mine, st, 2);
      const auto t3 = Clock::now();
      gnep::SolveRequest req;
      req.seed = static_cast<std::uint64_t>(n) + 1;
      r.solver->solve(game, mine, req);
      const auto t4 = Clock::now();
      // The previous design's sampling (every strategy's rows each cycle), for comparison.
      gnep::set_states(game, mine, st, 2);
      for (int i = 0; i < 2; ++i)
        for (int k = 0; k < game.num_strategies(i); ++k) mine.sample_row(i, k);
      const auto t5 = Clock::now();
      if (n >= warmup) {
        t->set_states.push_back(ms(t2, t3));
        t->solve.push_back(ms(t3, t4));
        t->full_sampling.push_back(ms(t4, t5));
      }
      if (r.by_threads[0]) {  // 1 and 2 threads on the same game and seed, in alternating order
        gnep::SolveResult out[2];
        for (int q = 0; q < 2; ++q) {
          const int th = (q + static_cast<int>(n & 1)) % 2;
          const auto a = Clock::now();
          out[th] = r.by_threads[th]->solve(game, mine, req);
          const auto b = Clock::now();
          if (n >= warmup) t->solve_by_threads[th].push_back(ms(a, b));
        }
        t->thread_mismatches += out[0].status != out[1].status || out[0].profile != out[1].profile ||
                                std::memcmp(&out[0].j_exact, &out[1].j_exact, sizeof(double)) != 0;
      }
    }
    if (n >= warmup) {
      t->cycle.push_back(ms(t0, t1));
      t->steps.push_back(CycleSteps{res.step_ms, ms(t0, t1), n, ri, ci, res.status, c1 - c0});
      ++t->statuses[std::min<std::size_t>(static_cast<std::size_t>(res.status), gnep::kNumPlanStatuses - 1)];
      t->no_plan += !res.has_ego_plan;
      ++t->agents[res.solved ? static_cast<std::size_t>(std::min(res.num_players + 1, gnep::kMaxAgents)) : 0u];
    }
    if (check && n < pass_len) {
      ++t->checked;
      t->mismatches += res.ego_strategy != r.run->cycles[ci].ego_strategy;
    }
    rest_us(o.rest_us);
    if (++ci == r.snapshots.size()) {
      ci = 0;
      ri = (ri + 1) % replays.size();
    }
  }
  *allocations = gnep_testing::disarm_allocation_counter();
}

// plan()'s steps, named as in PlanStepTimes.
constexpr const char* kStepNames[] = {"matching", "hypotheses", "game_states", "solve", "safety", "output"};
std::array<double, 6> step_values(const gnep::PlanStepTimes& s) {
  return {s.matching, s.hypotheses, s.game_states, s.solve, s.safety, s.output};
}

// Each step's p50/p99/max over the run, and the worst `count` cycles by step (after the run: the
// timed loop only appends to reserved vectors).
json steps_json(const std::vector<CycleSteps>& steps, const std::vector<Replay>& replays, int count, std::FILE* text) {
  json out;
  std::vector<double> v(steps.size());
  for (std::size_t q = 0; q < 6; ++q) {
    for (std::size_t c = 0; c < steps.size(); ++c) v[c] = step_values(steps[c].ms)[q];
    out["steps_ms"][kStepNames[q]] = summary_json(v);
  }
  std::vector<std::size_t> order(steps.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  const std::size_t n = std::min(order.size(), static_cast<std::size_t>(std::max(count, 0)));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(),
                    [&](std::size_t a, std::size_t b) { return steps[a].total_ms > steps[b].total_ms; });
  out["worst_cycles"] = json::array();
  // Time off CPU over the timed cycles (wall - thread CPU time, where it exceeds 0.1 ms: preemption, a stolen vCPU).
  long off_cycles = 0;
  double off_max = 0.0;
  for (const CycleSteps& c : steps) {
    const double off = c.total_ms - c.on_cpu_ms;
    off_cycles += off > 0.1;
    off_max = std::max(off_max, off);
  }
  out["off_cpu"] = {{"cycles_over_0.1ms", off_cycles}, {"max_ms", off_max}};
  for (std::size_t c = 0; c < steps.size(); ++c) v[c] = steps[c].on_cpu_ms;
  out["on_cpu_ms"] = summary_json(v);
  std::fprintf(text, "    off CPU (wall - thread CPU time): %ld cycles over 0.1 ms, at most %.3f ms; on CPU p50 %.3f p99 %.3f "
               "p99.999 %.3f max %.3f ms\n", off_cycles, off_max, v.empty() ? 0.0 : gnep_stats::percentile(v, 50),
               v.empty() ? 0.0 : gnep_stats::percentile(v, 99), v.empty() ? 0.0 : gnep_stats::percentile(v, 99.999),
               gnep_stats::max_of(v));
  if (n > 0)
    std::fprintf(text, "    worst cycles [ms]: plan() = matching + hypotheses + game states + solve + safety + output\n");
  for (std::size_t q = 0; q < n; ++q) {
    const CycleSteps& c = steps[order[q]];
    const std::array<double, 6> sv = step_values(c.ms);
    json row = {{"cycle", c.n}, {"run", replays[c.run].run->run}, {"recorded_cycle", c.at},
                {"status", gnep::to_string(c.status)}, {"time_ms", c.total_ms}, {"on_cpu_ms", c.on_cpu_ms}};
    for (std::size_t k = 0; k < 6; ++k) row["steps_ms"][kStepNames[k]] = sv[k];
    out["worst_cycles"].push_back(row);
    std::fprintf(text, "      %7.3f = %6.3f + %6.3f + %6.3f + %6.3f + %6.3f + %6.3f  (run %s, recorded cycle %zu, %s; "
                 "on CPU %.3f ms)\n", c.total_ms, sv[0], sv[1], sv[2], sv[3], sv[4], sv[5],
                 replays[c.run].run->run.c_str(), c.at, gnep::to_string(c.status), c.on_cpu_ms);
  }
  return out;
}

// The largest played game of the timed cycles (agents, the ego included; 2 when none was played).
int max_agents(const Times& t) {
  for (int k = gnep::kMaxAgents; k >= 2; --k)
    if (t.agents[static_cast<std::size_t>(k)] > 0) return k;
  return 2;
}

// Timed cycles by the played game's agents: {"0": cycles without a solve, "2": ..., "4": ...}.
json agents_json(const Times& t) {
  json j = json::object();
  for (int k = 0; k <= gnep::kMaxAgents; ++k)
    if (t.agents[static_cast<std::size_t>(k)] > 0) j[std::to_string(k)] = t.agents[static_cast<std::size_t>(k)];
  return j;
}

// The recording's built-in scenario ("paper-case1", "four-cars", ...) and its paper case (2 for a
// case-2 intersection: paper-case2, three-cars-case2, four-cars-case2; else 1).
std::string scenario_of(const gnep_sim::SnapshotRun& run) { return run.scenario.value("base", std::string()); }
int case_of(const gnep_sim::SnapshotRun& run) {
  const std::string base = scenario_of(run);
  return base.size() >= 5 && base.compare(base.size() - 5, 5, "case2") == 0 ? 2 : 1;
}

void print_row(std::FILE* text, const std::string& file, int grid, const Times& t, long allocations, int case_no) {
  auto p = [](const std::vector<double>& v, double q) { return v.empty() ? 0.0 : gnep_stats::percentile(v, q); };
  std::fprintf(text, "%-26s %4d %3dx%-3d %8zu | %7.3f %7.3f %8.3f %7.3f | %7.3f %7.3f | %7.3f %7.3f | %7.3f %7.3f | %6ld\n",
               file.c_str(), case_no, grid, grid, t.cycle.size(), p(t.cycle, 50), p(t.cycle, 99), p(t.cycle, 99.999),
               gnep_stats::max_of(t.cycle), p(t.set_states, 50), p(t.set_states, 99), p(t.solve, 50), p(t.solve, 99),
               p(t.full_sampling, 50), p(t.full_sampling, 99), allocations);
}

}  // namespace

std::string run_cycle_bench(const CycleOptions& o, std::FILE* text, json* rows, bool* failed) {
  *failed = false;
  const std::string where = (o.pin_cpu >= 0 ? "pinned to CPU " + std::to_string(o.pin_cpu) : std::string("not pinned")) +
                            (o.rt_priority > 0 ? ", SCHED_FIFO " + std::to_string(o.rt_priority) + ", mlockall" : "") +
                            (o.rest_us > 0 ? ", " + std::to_string(o.rest_us) + " us rest after each cycle" : "") +
                            (o.plan_only ? ", plan() only" : "");
  std::fprintf(text, "gnep-bench --cycle: recorded closed-loop states through gnep::plan (steady_clock; %ld warm-up cycles; "
               "solver threads %d; planning thread %s)\n", o.warmup, o.threads, where.c_str());
  std::fprintf(text, "%-26s %4s %-7s %8s | %-33s | %-15s | %-15s | %-15s | %s\n", "recording", "case", "grid", "cycles",
               "plan() ms p50 p99 p99.999 max", "set_states p50 p99", "solve p50 p99", "full sampling", "allocs");
  const CpuMask unpinned = current_mask();  // every replay's solver made with it (its worker inherits it)
  for (const std::string& file : o.files) {
    std::vector<gnep_sim::SnapshotRun> runs;
    try {
      runs = gnep_sim::read_snapshot_file(file);
    } catch (const std::exception& e) {
      return e.what();
    }
    for (int grid : o.grids) {
      // The solvers of this (file, grid) made unpinned: made after the last one's --pin, each worker
      // would inherit that single CPU and run every chunk on the caller (bench/README.md, 2026-12-25).
      if (!restore_mask(unpinned)) return std::string("sched_setaffinity (unpin): ") + std::strerror(errno);
      std::vector<Replay> replays(runs.size());
      bool check = o.check_recorded;
      long pass_len = 0;
      for (std::size_t q = 0; q < runs.size(); ++q) {
        std::string e;
        try {
          e = make_replay(runs[q], grid, o, &replays[q]);
        } catch (const std::exception& ex) {
          e = ex.what();
        }
        if (!e.empty()) return file + ": run \"" + runs[q].run + "\": " + e;
        check = check && recording_grid(runs[q]) == grid;
        pass_len += static_cast<long>(runs[q].cycles.size());
      }
      if (o.pin_cpu >= 0 && !pin_to(o.pin_cpu))  // the planning thread only: the solver's worker keeps its own mask
        return "--pin " + std::to_string(o.pin_cpu) + ": sched_setaffinity: " + std::strerror(errno);
      if (o.rt_priority > 0) {  // as on the car: no page faults, not preempted by SCHED_OTHER work
        if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return std::string("--rt: mlockall: ") + std::strerror(errno);
        if (!set_fifo_self(o.rt_priority))
          return "--rt " + std::to_string(o.rt_priority) + ": sched_setscheduler(SCHED_FIFO): " + std::strerror(errno);
      }
      const long timed = o.cycles > 0 ? o.cycles : pass_len;
      Times t;
      long allocations = 0;
      replay(replays, o, timed, check, &t, &allocations);
      if (o.rt_priority > 0) {
        set_fifo_self(0);
        munlockall();
      }
      const std::string name = std::filesystem::path(file).filename().string();
      print_row(text, name, grid, t, allocations, case_of(runs[0]));
      json statuses;
      for (int s = 0; s < gnep::kNumPlanStatuses; ++s)
        if (t.statuses[static_cast<std::size_t>(s)] > 0)
          statuses[gnep::to_string(static_cast<gnep::PlanStatus>(s))] = t.statuses[static_cast<std::size_t>(s)];
      json row = {{"kind", "cycle"}, {"case", case_of(runs[0])}, {"scenario", scenario_of(runs[0])}, {"recording", name}, {"runs", runs.size()},
                  {"grid", {grid, grid}}, {"agents", max_agents(t)}, {"threads", o.threads}, {"cycles", t.cycle.size()},
                  {"warmup", o.warmup}, {"clock", "steady_clock"}, {"pinned_cpu", o.pin_cpu},
                  {"sched", o.rt_priority > 0 ? "SCHED_FIFO " + std::to_string(o.rt_priority) + ", mlockall" : "SCHED_OTHER"},
                  {"rest_us", o.rest_us}, {"plan_only", o.plan_only}, {"cycles_by_agents", agents_json(t)},
                  {"time_ms", summary_json(t.cycle)}, {"set_states_ms", summary_json(t.set_states)},
                  {"solve_ms", summary_json(t.solve)},
                  {"full_sampling_ms", summary_json(t.full_sampling)}, {"allocations", allocations},
                  {"counting_allocator", gnep_testing::counting_available()}, {"statuses", statuses},
                  {"cycles_without_plan", t.no_plan}};
      {
        auto p = [](const std::vector<double>& v, double q) { return v.empty() ? 0.0 : gnep_stats::percentile(v, q); };
        std::vector<double> v(t.steps.size());
        std::fprintf(text, "    plan() by step, p50 / p99 / max [ms]:");
        for (std::size_t q = 0; q < 6; ++q) {
          for (std::size_t c = 0; c < t.steps.size(); ++c) v[c] = step_values(t.steps[c].ms)[q];
          std::fprintf(text, "%s %s %.3f / %.3f / %.3f", q == 0 ? "" : ";", kStepNames[q], p(v, 50), p(v, 99),
                       gnep_stats::max_of(v));
        }
        std::fprintf(text, "\n");
        const json st = steps_json(t.steps, replays, o.worst_cycles, text);
        row["steps_ms"] = st["steps_ms"];
        row["worst_cycles"] = st["worst_cycles"];
        row["off_cpu"] = st["off_cpu"];
        row["on_cpu_ms"] = st["on_cpu_ms"];
      }
      if (check) {
        row["recorded_checked"] = t.checked;
        row["recorded_mismatches"] = t.mismatches;
        std::fprintf(text, "    first pass vs the recording: %ld of %ld cycles with Ego's strategy as recorded\n",
                     t.checked - t.mismatches, t.checked);
        if (t.mismatches > 0) *failed = true;
      }
      if (o.compare_threads) {
        row["solve_1_thread_ms"] = summary_json(t.solve_by_threads[0]);
        row["solve_2_threads_ms"] = summary_json(t.solve_by_threads[1]);
        row["thread_mismatches"] = t.thread_mismatches;
        auto p = [](const std::vector<double>& v, double q) { return v.empty() ? 0.0 : gnep_stats::percentile(v, q); };
        std::fprintf(text, "    solve alone, 1 thread: p50 %.3f p99 %.3f max %.3f ms; 2 threads: p50 %.3f p99 %.3f max %.3f ms; "
                     "%ld cycles with different answers\n", p(t.solve_by_threads[0], 50), p(t.solve_by_threads[0], 99),
                     gnep_stats::max_of(t.solve_by_threads[0]), p(t.solve_by_threads[1], 50), p(t.solve_by_threads[1], 99),
                     gnep_stats::max_of(t.solve_by_threads[1]), t.thread_mismatches);
        if (t.thread_mismatches > 0) *failed = true;
      }
      if (allocations > 0) *failed = true;
      // Every recorded cycle knows Ego: each must get a plan's status, never ESTOP.
      if (t.statuses[static_cast<std::size_t>(gnep::PlanStatus::kEstop)] > 0) *failed = true;
      rows->push_back(row);
    }
  }
  return {};
}

}  // namespace bench
