// gnep-sim-car: a gnep-sim scenario (built-in or file, 2..8 cars) in a closed loop with gnep-lcmd
// over LCM. Exit codes (docs/cli.md): 0 when every object list got exactly one trajectory and one
// status and no two cars' footprints overlapped; 5 otherwise (a collision, or lists missed); 2 on a
// bad option or scenario; 1 on an LCM or file error.
#include "cli.hpp"
#include "sim_car.hpp"

#include "gnep_sim/scenario_json.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace {
volatile bool g_stop = false;
extern "C" void on_signal(int) { g_stop = true; }

// The report as JSON (--json): counts, latencies, the collision verdict, silences, status codes.
nlohmann::json report_json(const std::string& scenario, int cars, const gnep::lcmd::SimReport& report) {
  nlohmann::json j{{"scenario", scenario}, {"cars", cars}, {"lists", report.lists},
                   {"missing_trajectory", report.missing_trajectory}, {"missing_status", report.missing_status},
                   {"duplicate_trajectory", report.duplicate_trajectory},
                   {"duplicate_status", report.duplicate_status}, {"p50_ms", report.p50_ms},
                   {"p99_ms", report.p99_ms}, {"max_ms", report.max_ms}, {"latency_ms", report.latency_ms},
                   {"min_gap_m", report.min_gap_m}, {"collision", report.collision},
                   {"collision_pairs", report.collision_pairs},
                   {"collision_steps", report.collision_steps}, {"min_clearance_m", report.min_clearance_m},
                   {"superseded", report.superseded}, {"deadline_missed", report.deadline_missed},
                   {"plans_out_of_order", report.plans_out_of_order}, {"lost_in_silence", report.lost_in_silence}};
  nlohmann::json silences = nlohmann::json::array();
  for (const gnep::lcmd::Silence& s : report.silences)
    silences.push_back({{"last_status_utime", s.last_status_utime}, {"detected_utime", s.detected_utime},
                        {"resumed_utime", s.resumed_utime}, {"first_code", s.first_code},
                        {"first_source_seq", s.first_source_seq}, {"last_seq_before", s.last_seq_before},
                        {"v_detected", s.v_detected}, {"v_resumed", s.v_resumed}});
  j["silences"] = silences;
  nlohmann::json codes = nlohmann::json::object();
  for (const auto& [c, n] : report.status_codes) codes[std::to_string(c)] = n;
  j["status_codes"] = codes;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::lcmd;
  using namespace gnep::cli;
  SimOptions o;
  std::string scenario = "paper-case1";
  JsonTarget json_out;
  CLI::App app{"gnep-sim-car: publishes object lists of a gnep-sim scenario with every other car, drives the ego "
               "along the received trajectories and every other car by gnep-sim's human driver model; reports how "
               "every list was answered, the latency (list published -> trajectory received) and a collision verdict "
               "from the footprints of every pair of cars.",
               "gnep-sim-car"};
  app.add_option("--scenario", scenario,
                 "a built-in (paper-case1, paper-case2, three-cars, four-cars, three-cars-case2, four-cars-case2) or "
                 "a gnep-sim scenario file (docs/sim.md)")
      ->capture_default_str();
  app.add_option("--lcm-url", o.lcm_url, "LCM provider URL; empty: $LCM_DEFAULT_URL")->capture_default_str();
  app.add_option("--object-list-channel", o.object_list_channel, "channel the lists go to")->capture_default_str();
  app.add_option("--trajectory-channel", o.trajectory_channel, "ego plan channel")->capture_default_str();
  app.add_option("--status-channel", o.status_channel, "planner status channel")->capture_default_str();
  app.add_option("--rate-hz", o.rate_hz, "object lists per second")->capture_default_str()->check(real_in(1.0, 200.0));
  app.add_option("--lists", o.lists, "0: one scenario; N > 0: repeat scenarios until N lists are sent")
      ->capture_default_str()
      ->check(integer_in(0, 10000000));
  app.add_option("--scenario-max-s", o.scenario_max_s, "a scenario ends at the latest after this long [s]")
      ->capture_default_str()
      ->check(real_in(0.1, 3600.0));
  app.add_option("--answer-timeout-ms", o.answer_timeout_ms, "wait for answers after the last list [ms]")
      ->capture_default_str()
      ->check(real_in(0.0, 600000.0));
  app.add_option("--objects", o.objects,
                 "objects per list: the scenario's other cars, then (two-car scenarios) up to 16 standing cars on arms "
                 "1, 3; 0: the other cars only")
      ->capture_default_str()
      ->check(integer_in(0, 17));
  app.add_option("--status-timeout-ms", o.status_timeout_ms,
                 "heartbeat: no GNEP_STATUS for this long (after the first) and the car stops by itself [ms]")
      ->capture_default_str()
      ->check(real_in(1.0, 600000.0));
  bool inattentive = false;
  app.add_flag("--inattentive-human", inattentive,
               "the other car's human driver ignores the ego (never yields; default: gnep-sim's gap acceptance)");
  add_json(app, &json_out, "the report with every latency as JSON");
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  o.human_attentive = !inattentive;
  try {  // gnep-sim's resolver: the same names and files (the daemon plans, so the small grid)
    o.scenario = gnep_sim::resolve_scenario(scenario, gnep_sim::GridSize::kMonteCarlo);
  } catch (const std::exception& e) {
    return fail(app, kExitUsage, e.what());
  }
  const int others = o.scenario.cars() - 1;
  if (o.objects > 0 && o.objects < others)
    return fail(app, kExitUsage, "--objects " + std::to_string(o.objects) + ": scenario " + o.scenario.name + " has " +
                                     std::to_string(others) + " other cars, all of them in every list");
  if (o.objects > others && others > 1)
    return fail(app, kExitUsage, "--objects " + std::to_string(o.objects) + ": standing cars are queued on arms 1 and 3, "
                                     "which scenario " + o.scenario.name + "'s cars drive on (two-car scenarios only)");
  std::string error;
  if (json_out.to_file() && !check_output_file(json_out.path, &error)) return fail(app, kExitIo, "--json " + error);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  lcm_t* lcm = lcm_create(o.lcm_url.empty() ? nullptr : o.lcm_url.c_str());
  if (lcm == nullptr) return fail(app, kExitIo, "--lcm-url: lcm_create failed (udpm needs a multicast route)");
  SimReport report;
  try {
    SimCar car(o, lcm);
    if (!car.ok()) {
      lcm_destroy(lcm);
      return fail(app, kExitIo, "setup failed (LCM subscriptions)");
    }
    report = car.run(&g_stop);
  } catch (const std::exception& e) {  // a scenario whose routes cannot be set up
    lcm_destroy(lcm);
    return fail(app, kExitUsage, std::string("--scenario: ") + e.what());
  }
  lcm_destroy(lcm);
  if (!json_out.to_stdout()) std::printf("gnep-sim-car %s (%d cars): %s\n", o.scenario.name.c_str(), o.scenario.cars(), report.text().c_str());
  if (json_out.enabled) {
    const nlohmann::json j = report_json(o.scenario.name, o.scenario.cars(), report);
    if (json_out.to_file()) {
      if (!write_text_file(json_out.path, j.dump(1) + "\n", &error)) return fail(app, kExitIo, error);
    } else {
      std::cout << j.dump() << "\n";
    }
  }
  if (report.collision) return fail(app, kExitCheckFailed, "collision: the cars' footprints overlapped");  // pairs: in the report
  if (!report.complete())
    return fail(app, kExitCheckFailed, "not every object list was answered by exactly one trajectory and one status");
  return kExitOk;
}
