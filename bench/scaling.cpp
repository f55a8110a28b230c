#include "scaling.hpp"

#include "bench_support.hpp"
#include "cli.hpp"
#include "counting_allocator.hpp"

#include <gnep/gnep.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

namespace bench {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using gnep::SolverKind;

constexpr SolverKind kSolvers[] = {SolverKind::kPso, SolverKind::kIbr, SolverKind::kExhaustive};

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Point {
  std::string sweep;  // "grid" or "agents"
  int scenario = 1, agents = 2, strategies = 0;
  std::string solver, note;  // note: why it was not run (empty: it was)
  int runs = 0, certified = 0;
  double evaluations_mean = 0;
  long allocations = 0;
  std::size_t memory_bytes = 0, workspace_bytes = 0, game_bytes = 0;
  Summary solve, set_states, cycle;  // cycle: set_states + solve, back to back
};

json summary_json(const Summary& s) { return {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}, {"mean", s.mean}}; }

// One point: the game built once, then `runs` cycles of set_states (the initial states, moved by
// 1 mm every cycle so that nothing can be reused) and solve, each timed alone and together.
std::string measure(const ScalingOptions& o, const gnep::ScenarioSpec& spec, SolverKind kind, Point* p, bool* failed) {
  gnep::GameCapacity cap;
  int most = 0;
  for (const auto& a : spec.agents) most = std::max(most, a.grid.size());
  cap.max_strategies = std::max(cap.max_strategies, most);
  auto game = gnep::GameModel::create(spec, cap);
  if (!game) return spec.name + ": " + game.error().message;
  gnep::GameData data = game->create_data();
  gnep::SolverOptions opt = gnep::SolverOptions::of(kind);
  opt.threads = o.threads;
  auto solver = gnep::Solver::create(*game, opt);
  if (!solver) {  // enumeration refuses games of more than its profile limit
    p->note = solver.error().message;
    return {};
  }
  p->workspace_bytes = solver->workspace_bytes();
  p->game_bytes = data.memory_bytes();
  p->memory_bytes = p->workspace_bytes + p->game_bytes;
  std::vector<gnep::AgentState> states;
  for (const auto& a : spec.agents) states.push_back(a.initial);
  {  // one solve first: too slow to repeat?
    const auto t0 = Clock::now();
    solver->solve(*game, data, gnep::SolveRequest{});
    const double t = ms_since(t0);
    if (t > o.limit_ms) {
      char note[96];
      std::snprintf(note, sizeof note, "one solve took %.0f ms > %.0f ms", t, o.limit_ms);
      p->note = note;
      return {};
    }
  }
  std::vector<double> solve_ms, set_ms, cycle_ms;
  for (int r = 0; r < o.runs; ++r) {
    for (std::size_t i = 0; i < states.size(); ++i) states[i].s = spec.agents[i].initial.s + 0.001 * (r % 2);
    gnep::SolveRequest req;
    req.seed = 1 + static_cast<std::uint64_t>(r);
    gnep_testing::arm_allocation_counter();
    const auto t0 = Clock::now();
    const gnep::Errc e = gnep::set_states(*game, data, states.data(), static_cast<int>(states.size()));
    const auto t1 = Clock::now();
    const gnep::SolveResult res = solver->solve(*game, data, req);
    const auto t2 = Clock::now();
    p->allocations += gnep_testing::disarm_allocation_counter();
    if (e != gnep::Errc::kOk) return spec.name + ": set_states failed";
    set_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    solve_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    cycle_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
    const bool certified = res.status == gnep::SolveStatus::kCertified;
    if (certified && gnep::exact_criterion(*game, data, res.profile) > opt.tolerance) *failed = true;  // a false certificate
    p->certified += certified;
    p->evaluations_mean += static_cast<double>(res.evaluations);
    ++p->runs;
  }
  if (p->allocations != 0) *failed = true;
  p->evaluations_mean /= std::max(1, p->runs);
  p->solve = summarize(solve_ms);
  p->set_states = summarize(set_ms);
  p->cycle = summarize(cycle_ms);
  return {};
}

gnep::PaperCase paper_case(int c) { return c == 1 ? gnep::PaperCase::kSimultaneousCrossing : gnep::PaperCase::kEarlyCrossing; }

void print_point(std::FILE* text, const Point& p) {
  if (!p.note.empty()) {
    std::fprintf(text, "%-6s %4d %6d %6d %-10s not run: %s\n", p.sweep.c_str(), p.scenario, p.agents, p.strategies, p.solver.c_str(),
                 p.note.c_str());
    return;
  }
  std::fprintf(text, "%-6s %4d %6d %6d %-10s %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %6d/%-3d %7ld %10.1f\n", p.sweep.c_str(), p.scenario,
               p.agents, p.strategies, p.solver.c_str(), p.solve.p50, p.solve.p99, p.solve.max, p.set_states.p50, p.cycle.p50,
               p.cycle.p99, p.certified, p.runs, p.allocations, static_cast<double>(p.memory_bytes) / (1024.0 * 1024.0));
  std::fflush(text);
}

}  // namespace

std::string run_scaling_bench(const ScalingOptions& o, std::FILE* text, bool* failed) {
  *failed = false;
  std::string error;
  if (!gnep::cli::prepare_output_dir(o.out_dir, &error)) return error;
  std::fprintf(text, "gnep-bench --scaling: %d runs per point, %d solver thread(s), stop past %.0f ms per solve; %s, %d cores\n\n", o.runs,
               o.threads, o.limit_ms, cpu_model().c_str(), cores());
  std::fprintf(text, "%-6s %4s %6s %6s %-10s %9s %9s %9s %9s %9s %9s %10s %7s %10s\n", "sweep", "case", "agents", "K", "solver", "solve p50",
               "solve p99", "solve max", "set p50", "cycle p50", "cycle p99", "certified", "allocs", "memory MiB");
  std::vector<Point> points;
  // stopped[(sweep, case, K-or-agents key, solver)]: a solver past its limit skips the larger sizes.
  std::map<std::string, std::string> stopped;
  const auto run_point = [&](const std::string& sweep, int c, int agents, int K, SolverKind kind, const std::string& key) -> std::string {
    Point p;
    p.sweep = sweep;
    p.scenario = c;
    p.agents = agents;
    p.strategies = K;
    p.solver = gnep::to_string(kind);
    if (auto it = stopped.find(key); it != stopped.end()) {
      p.note = "not grown further: " + it->second;
    } else {
      const gnep::ScenarioSpec spec = agents > 2 ? gnep::crowded_scenario(paper_case(c), agents, K, K) : gnep::paper_scenario(paper_case(c), K, K);
      if (std::string e = measure(o, spec, kind, &p, failed); !e.empty()) return e;
      if (!p.note.empty()) stopped[key] = p.note + " at " + (sweep == "grid" ? std::to_string(K) + " strategies" : std::to_string(agents) + " agents");
    }
    print_point(text, p);
    points.push_back(p);
    return {};
  };
  const auto wanted = [&](const char* sweep) { return std::find(o.sweeps.begin(), o.sweeps.end(), sweep) != o.sweeps.end(); };
  for (int c : o.cases)
    for (int K : wanted("grid") ? o.grid_sizes : std::vector<int>{})
      for (SolverKind kind : kSolvers)
        if (std::string e = run_point("grid", c, 2, K, kind, "grid/" + std::to_string(c) + "/" + gnep::to_string(kind)); !e.empty()) return e;
  for (int c : o.cases)
    for (int K : wanted("agents") ? o.agent_grids : std::vector<int>{})
      for (int n : o.agent_counts)
        for (SolverKind kind : kSolvers)
          if (std::string e = run_point("agents", c, n, K, kind, "agents/" + std::to_string(c) + "/" + std::to_string(K) + "/" + gnep::to_string(kind));
              !e.empty())
            return e;

  json rows = json::array();
  std::ostringstream csv;
  csv << "sweep,case,agents,strategies,solver,runs,certified,evaluations_mean,solve_p50_ms,solve_p99_ms,solve_max_ms,"
         "set_states_p50_ms,set_states_p99_ms,cycle_p50_ms,cycle_p99_ms,cycle_max_ms,allocations,memory_bytes,workspace_bytes,game_bytes,note\n";
  for (const Point& p : points) {
    json r = {{"kind", "scaling"}, {"sweep", p.sweep}, {"case", p.scenario}, {"agents", p.agents}, {"strategies", p.strategies},
              {"solver", p.solver}, {"threads", o.threads}};
    if (!p.note.empty()) {
      r["not_run"] = p.note;
    } else {
      r.update({{"runs", p.runs}, {"certified", p.certified}, {"evaluations_mean", p.evaluations_mean}, {"solve_ms", summary_json(p.solve)},
                {"set_states_ms", summary_json(p.set_states)}, {"cycle_ms", summary_json(p.cycle)}, {"allocations", p.allocations},
                {"memory_bytes", p.memory_bytes}, {"workspace_bytes", p.workspace_bytes}, {"game_bytes", p.game_bytes}});
    }
    rows.push_back(r);
    csv << p.sweep << ',' << p.scenario << ',' << p.agents << ',' << p.strategies << ',' << p.solver << ',';
    if (p.note.empty()) {
      csv << p.runs << ',' << p.certified << ',' << p.evaluations_mean << ',' << p.solve.p50 << ',' << p.solve.p99 << ',' << p.solve.max << ','
          << p.set_states.p50 << ',' << p.set_states.p99 << ',' << p.cycle.p50 << ',' << p.cycle.p99 << ',' << p.cycle.max << ','
          << p.allocations << ',' << p.memory_bytes << ',' << p.workspace_bytes << ',' << p.game_bytes << ",\n";
    } else {
      std::string note = p.note;
      std::replace(note.begin(), note.end(), ',', ';');
      csv << ",,,,,,,,,,,,,,," << note << '\n';
    }
  }
  const json doc = {{"machine", {{"cores", cores()}, {"cpu", cpu_model()}, {"compiler", std::string("gcc ") + __VERSION__}}},
                    {"runs_per_point", o.runs}, {"threads", o.threads}, {"limit_ms", o.limit_ms}, {"clock", "steady_clock"}, {"rows", rows}};
  if (!gnep::cli::write_text_file(o.out_dir + "/scaling.json", doc.dump(2) + "\n", &error)) return error;
  if (!gnep::cli::write_text_file(o.out_dir + "/scaling.csv", csv.str(), &error)) return error;
  std::fprintf(text, "\nwrote %s/scaling.json and %s/scaling.csv\n", o.out_dir.c_str(), o.out_dir.c_str());
  return {};
}

}  // namespace bench
