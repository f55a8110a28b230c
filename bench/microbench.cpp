// gnep-microbench: the parts that set the solver's speed, measured alone on the paper's grids.
//   pair evaluation (ns per pair and per time step, and what the broad phase lets through),
//   the contact scale alone, the per-strategy precomputation (set_states), the certificate
//   alone (exact J at the equilibrium, cold memo: pruned as gnep does it, and the full n + m scan),
//   and the two-thread hand-off.
#include "bench_support.hpp"
#include "cli.hpp"

#include <gnep/gnep.hpp>
#include <gnep/model/diagnostics.hpp>
#include <gnep/solver/detail/criterion.hpp>
#include <gnep/solver/detail/worker.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <fstream>
#include <random>

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void noop_task(void* ctx, int, int) { static_cast<std::atomic<int>*>(ctx)->fetch_add(1, std::memory_order_relaxed); }

}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::cli;
  CLI::App app{"gnep-microbench: the parts that set the solver's speed", "gnep-microbench"};
  int reps = 30, n = 160;
  JsonTarget json_out;
  app.add_option("--reps", reps, "repetitions per measurement")->capture_default_str()->check(integer_in(1, 100000));
  app.add_option("--grid", n, "strategies per agent (N x N)")->capture_default_str()->check(integer_in(2, 1024));
  add_json(app, &json_out, "the figures as JSON");
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  std::FILE* text = json_out.to_stdout() ? stderr : stdout;  // stdout: the JSON document only
  std::string error;
  if (json_out.to_file() && !check_output_file(json_out.path, &error)) return fail(app, kExitIo, error);
  json out;
  out["machine"] = {{"cores", bench::cores()}, {"cpu", bench::cpu_model()}};
  std::fprintf(text, "gnep-microbench on %s (%d cores), %dx%d grids, %d repetitions\n\n", bench::cpu_model().c_str(),
              bench::cores(), n, n, reps);
  for (gnep::PaperCase c : {gnep::PaperCase::kSimultaneousCrossing, gnep::PaperCase::kEarlyCrossing}) {
    const gnep::GameModel g = gnep::GameModel::create(gnep::paper_scenario(c, n, n)).value();
    gnep::GameData data = g.create_data();
    const int K = g.num_strategies(0), M = g.num_strategies(1), T = g.num_steps();
    json row;
    row["scenario"] = static_cast<int>(c);
    // Pair evaluation over every pair of the grid.
    std::vector<double> per_pair;
    double sink = 0;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      for (int a = 0; a < K; ++a)
        for (int b = 0; b < M; ++b) {
          double ci = 0, cj = 0;
          sink += gnep::pair_costs(g, data, 0, 1, a, b, &ci, &cj) ? ci + cj : 1.0;
        }
      per_pair.push_back(ms_since(t0) * 1e6 / (static_cast<double>(K) * M));
    }
    gnep::BroadPhaseCounts bp;
    int feasible_pairs = 0;
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < M; ++b) {
        double ci, cj;
        feasible_pairs += gnep::pair_costs_counted(g, data, 0, 1, a, b, &ci, &cj, &bp);
      }
    const bench::Summary pp = bench::summarize(per_pair);
    std::fprintf(text, "case %d pair evaluation: %.0f ns per pair (p50; p99 %.0f), %.1f ns per time step of %d;\n"
                "       broad phase: %.1f%% of steps in overlapping windows, %.1f%% reach the ellipse metric, "
                "%.1f%% the box test; %d of %d pairs collision-free\n",
                static_cast<int>(c), pp.p50, pp.p99, pp.p50 / T, T,
                100.0 * static_cast<double>(bp.window_steps) / static_cast<double>(bp.steps),
                100.0 * static_cast<double>(bp.ellipse_steps) / static_cast<double>(bp.steps),
                100.0 * static_cast<double>(bp.box_tests) / static_cast<double>(bp.steps), feasible_pairs, K * M);
    row["pair_ns"] = {{"p50", pp.p50}, {"p99", pp.p99}, {"per_step_p50", pp.p50 / T}};
    row["broad_phase"] = {{"steps", bp.steps}, {"window_share", static_cast<double>(bp.window_steps) / static_cast<double>(bp.steps)},
                          {"ellipse_share", static_cast<double>(bp.ellipse_steps) / static_cast<double>(bp.steps)},
                          {"box_share", static_cast<double>(bp.box_tests) / static_cast<double>(bp.steps)}};
    // Per-strategy precomputation: one planning cycle's set_states.
    std::vector<double> prep;
    gnep::AgentState st[2] = {data.state(0), data.state(1)};
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      gnep::set_states(g, data, st, 2);
      prep.push_back(ms_since(t0));
    }
    const bench::Summary ps = bench::summarize(prep);
    std::fprintf(text, "       per-strategy precomputation (set_states, %d + %d strategies x %d steps): %.3f ms p50, %.3f ms p99\n",
                K, M, T, ps.p50, ps.p99);
    row["set_states_ms"] = {{"p50", ps.p50}, {"p99", ps.p99}};
    // The certificate alone at the equilibrium, with a cold memo.
    auto solver = gnep::Solver::create(g, gnep::SolverOptions{});
    const gnep::SolveResult eq = solver->solve(g, data, gnep::SolveRequest{});
    const gnep::detail::BoundGame<gnep::GameModel> bound{&g, &data};
    gnep::detail::Criterion<gnep::detail::BoundGame<gnep::GameModel>> crit;
    crit.setup(bound);
    for (bool prune : {true, false}) {
      std::vector<double> t;
      long long evals = 0;
      for (int r = 0; r < reps; ++r) {
        crit.begin(bound, gnep::Clock::time_point::max(), 0);
        const auto t0 = Clock::now();
        for (int i = 0; i < 2; ++i) {
          int k;
          double m;
          if (crit.best_response(0, eq.profile, i, prune, &m, &k)) sink += m;
        }
        t.push_back(ms_since(t0));
        evals = crit.evaluations();
      }
      const bench::Summary cs = bench::summarize(t);
      std::fprintf(text, "       certificate at the equilibrium (%s): %lld pair evaluations, %.3f ms p50, %.3f ms p99 (one thread)\n",
                  prune ? "pruned by unary cost, as gnep's PSO does" : "full n + m scan", evals, cs.p50, cs.p99);
      row[prune ? "certificate_pruned" : "certificate_full"] = {{"evaluations", evals}, {"ms_p50", cs.p50}, {"ms_p99", cs.p99}};
    }
    std::fprintf(text, "       gnep's PSO on this grid: %lld evaluations, %.3f ms\n\n", static_cast<long long>(eq.evaluations),
                eq.time_ms);
    out["scenarios"].push_back(row);
    if (sink == 42.0) std::fprintf(text, " ");
  }
  // Contact scale alone, on random ellipses like the safety zones.
  {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> U(0, 1);
    const int N = 100000;
    std::vector<gnep::EllipseShape> A(N), B(N);
    std::vector<double> rx(N), ry(N);
    for (int i = 0; i < N; ++i) {
      A[i] = gnep::shape_of(U(rng) * 6.28, 2.5 + 3 * U(rng), 1.2 + 0.4 * U(rng));
      B[i] = gnep::shape_of(U(rng) * 6.28, 2.5 + 3 * U(rng), 1.2 + 0.4 * U(rng));
      rx[i] = (U(rng) - 0.5) * 14;
      ry[i] = (U(rng) - 0.5) * 14;
    }
    double s = 0;
    const auto t0 = Clock::now();
    for (int i = 0; i < N; ++i) s += gnep::contact_scale(rx[i], ry[i], A[i], B[i]);
    const double ns = ms_since(t0) * 1e6 / N;
    std::fprintf(text, "contact scale (Perram-Wertheim, full solve): %.1f ns per call%s\n", ns, s == 0 ? " " : "");
    out["contact_scale_ns"] = ns;
  }
  // Worker hand-off: an empty two-chunk task.
  {
    gnep::detail::Worker w(true);
    std::atomic<int> counter{0};
    for (int i = 0; i < 1000; ++i) w.run(&noop_task, &counter, 2);
    const int N = 20000;
    const auto t0 = Clock::now();
    for (int i = 0; i < N; ++i) w.run(&noop_task, &counter, 2);
    const double ns = ms_since(t0) * 1e6 / N;
    std::fprintf(text, "two-thread hand-off (empty task, 2 chunks): %.0f ns per run\n", ns);
    out["handoff_ns"] = ns;
  }
  if (json_out.to_file() && !write_text_file(json_out.path, out.dump(2) + "\n", &error)) return fail(app, kExitIo, error);
  if (json_out.to_stdout()) std::cout << out.dump() << "\n";
  return kExitOk;
}
