#include "gnep_sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace gnep_sim {

McRuns run_monte_carlo(const SimScenario& base, PlannerKind planner, const McOptions& opt) {
  const int n = std::max(opt.runs, 0);
  std::vector<RunRecord> recs(static_cast<std::size_t>(n));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    for (int i = next++; i < n; i = next++) {
      try {
        const std::uint64_t seed = opt.seed + static_cast<std::uint64_t>(i);
        RunOptions ro = opt.run;
        ro.keep_trace = false;
        recs[i] = run_closed_loop(perturbed(base, seed), planner, seed, ro);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int threads = std::clamp(opt.threads, 1, 16);
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  McRuns out;
  for (RunRecord& r : recs) {
    out.summaries.push_back(std::move(r.summary));
    out.cycle_ms.insert(out.cycle_ms.end(), r.cycle_ms.begin(), r.cycle_ms.end());
  }
  return out;
}

McTable tabulate(const McRuns& runs) {
  McTable t;
  const auto& s = runs.summaries;
  t.runs = static_cast<int>(s.size());
  if (s.empty()) return t;
  t.scenario = s.front().scenario;
  t.planner = s.front().planner;
  t.cars = s.front().cars;
  std::vector<double> clear, done, jl, jt, st, sr;
  std::vector<std::vector<double>> by_car(static_cast<std::size_t>(t.cars));
  t.completion_by_car.assign(static_cast<std::size_t>(t.cars), CarCompletion{});
  for (const RunSummary& r : s) {
    t.collisions += r.collision ? 1 : 0;
    bool ego_hit = false;
    for (const std::string& pair : r.collision_pairs) ego_hit = ego_hit || pair.rfind("0-", 0) == 0;
    t.ego_collisions += ego_hit ? 1 : 0;
    t.deadlocks += r.deadlocks;
    t.deadlock_runs += r.deadlocks > 0 ? 1 : 0;
    t.order_flips += r.order_flips;
    t.order_flip_runs += r.order_flips > 0 ? 1 : 0;
    for (std::size_t i = 0; i < r.completion_s.size() && i < by_car.size(); ++i) {
      if (std::isnan(r.completion_s[i])) ++t.completion_by_car[i].incomplete;
      else by_car[i].push_back(r.completion_s[i]);
    }
    t.stops += r.ego_stopped ? 1 : 0;
    clear.push_back(r.min_clearance_m);
    if (std::isnan(r.ego_completion_s)) ++t.incomplete;
    else done.push_back(r.ego_completion_s);
    jl.push_back(r.ego_max_jerk_long);
    jt.push_back(r.ego_max_jerk_lat);
    st.push_back(r.ego_max_steer);
    sr.push_back(r.ego_max_steer_rate);
    t.plans_checked += r.plans_checked;
    t.plans_undrivable += r.plans_undrivable;
    for (const auto& [k, v] : r.status_counts) t.status_counts[k] += v;
  }
  t.collision_rate = static_cast<double>(t.collisions) / t.runs;
  t.clearance_p5 = percentile(clear, 5.0);
  t.clearance_median = percentile(clear, 50.0);
  t.completion_median = percentile(done, 50.0);
  t.completion_p95 = percentile(done, 95.0);
  t.jerk_long_p95 = percentile(jl, 95.0);
  t.jerk_long_max = *std::max_element(jl.begin(), jl.end());
  t.jerk_lat_p95 = percentile(jt, 95.0);
  t.steer_p95 = percentile(st, 95.0);
  t.steer_rate_p95 = percentile(sr, 95.0);
  for (std::size_t i = 0; i < by_car.size(); ++i) {
    t.completion_by_car[i].median = percentile(by_car[i], 50.0);
    t.completion_by_car[i].p95 = percentile(by_car[i], 95.0);
  }
  t.solver_p99 = percentile(runs.cycle_ms, 99.0);
  t.solver_max = runs.cycle_ms.empty() ? 0.0 : *std::max_element(runs.cycle_ms.begin(), runs.cycle_ms.end());
  return t;
}

namespace {
nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json to_json(const McTable& t) {
  nlohmann::json by_car = nlohmann::json::array();
  for (const CarCompletion& c : t.completion_by_car)
    by_car.push_back({{"median", num(c.median)}, {"p95", num(c.p95)}, {"incomplete", c.incomplete}});
  return {{"scenario", t.scenario},
          {"cars", t.cars},
          {"ego_collisions", t.ego_collisions},
          {"deadlocks", t.deadlocks},
          {"deadlock_runs", t.deadlock_runs},
          {"order_flips", t.order_flips},
          {"order_flip_runs", t.order_flip_runs},
          {"completion_s_by_car", by_car},
          {"planner", t.planner},
          {"runs", t.runs},
          {"collisions", t.collisions},
          {"collision_rate", t.collision_rate},
          {"min_clearance_m", {{"p5", num(t.clearance_p5)}, {"median", num(t.clearance_median)}}},
          {"ego_completion_s", {{"median", num(t.completion_median)}, {"p95", num(t.completion_p95)}}},
          {"incomplete", t.incomplete},
          {"stops", t.stops},
          {"ego_max_jerk_long", {{"p95", num(t.jerk_long_p95)}, {"max", num(t.jerk_long_max)}}},
          {"ego_max_jerk_lat", {{"p95", num(t.jerk_lat_p95)}}},
          {"ego_max_steer", {{"p95", num(t.steer_p95)}}},
          {"ego_max_steer_rate", {{"p95", num(t.steer_rate_p95)}}},
          {"plans", {{"checked", t.plans_checked}, {"undrivable", t.plans_undrivable}}},
          {"solver_ms", {{"p99", num(t.solver_p99)}, {"max", num(t.solver_max)}}},
          {"status_counts", t.status_counts}};
}

std::string markdown_table(const std::vector<McTable>& rows) {
  std::string out =
      "| scenario | planner | runs | collision rate | min clearance p5 / median [m] | completion median / p95 [s] "
      "| incomplete | stops | max jerk long p95 / max [m/s^3] | max jerk lat p95 [m/s^3] | max steer p95 [rad] "
      "| max steer rate p95 [rad/s] | undrivable plans | solver p99 [ms] | deadlocks (runs) | order flips (runs) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[640];
  bool crowded = false;
  for (const McTable& t : rows) {
    crowded = crowded || t.cars > 2;
    char flips[64];
    if (t.planner == "gnep") std::snprintf(flips, sizeof flips, "%d (%d)", t.order_flips, t.order_flip_runs);
    else std::snprintf(flips, sizeof flips, "n/a");
    std::snprintf(buf, sizeof buf, "| %s | %s | %d | %.4f (%d) | %.2f / %.2f | %.2f / %.2f | %d | %d | %.2f / %.2f | %.2f | %.3f | %.3f | %d / %d | %.2f | %d (%d) | %s |\n",
                  t.scenario.c_str(), t.planner.c_str(), t.runs, t.collision_rate, t.collisions, t.clearance_p5,
                  t.clearance_median, t.completion_median, t.completion_p95, t.incomplete, t.stops, t.jerk_long_p95,
                  t.jerk_long_max, t.jerk_lat_p95, t.steer_p95, t.steer_rate_p95, t.plans_undrivable,
                  t.plans_checked, t.solver_p99, t.deadlocks, t.deadlock_runs, flips);
    out += buf;
  }
  if (!crowded) return out;
  out += "\n| scenario | planner | runs | Ego collisions | completion median / p95 [s] (incomplete) by car: 0 = Ego, 1, 2, ... |\n"
         "|---|---|---|---|---|\n";
  for (const McTable& t : rows) {
    std::string cars;
    for (std::size_t i = 0; i < t.completion_by_car.size(); ++i) {
      const CarCompletion& c = t.completion_by_car[i];
      std::snprintf(buf, sizeof buf, "%s%zu: %.2f / %.2f (%d)", i == 0 ? "" : "; ", i, c.median, c.p95, c.incomplete);
      cars += buf;
    }
    std::snprintf(buf, sizeof buf, "| %s | %s | %d | %d | ", t.scenario.c_str(), t.planner.c_str(), t.runs, t.ego_collisions);
    out += buf + cars + " |\n";
  }
  return out;
}

}  // namespace gnep_sim
