// gnep-sim-car: the paper's scenarios in a closed loop with gnep-lcmd over LCM. Exit code 0 when
// every object list got exactly one trajectory and one status (3 otherwise).
#include "sim_car.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <fstream>

namespace {
volatile bool g_stop = false;
extern "C" void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::lcmd;
  SimOptions o;
  std::string scenario = "paper-case1", json_out;
  CLI::App app{"gnep-sim-car: publishes object lists of the paper's scenarios, drives the ego along the "
               "received trajectories and the other car by a simple human model; reports how every list was "
               "answered and the latency (list published -> trajectory received).",
               "gnep-sim-car"};
  app.add_option("--scenario", scenario, "paper-case1 | paper-case2")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper-case1", "paper-case2"}));
  app.add_option("--lcm-url", o.lcm_url, "LCM provider URL; empty: $LCM_DEFAULT_URL")->capture_default_str();
  app.add_option("--object-list-channel", o.object_list_channel, "channel the lists go to")->capture_default_str();
  app.add_option("--trajectory-channel", o.trajectory_channel, "ego plan channel")->capture_default_str();
  app.add_option("--status-channel", o.status_channel, "planner status channel")->capture_default_str();
  app.add_option("--rate-hz", o.rate_hz, "object lists per second")->capture_default_str()->check(CLI::Range(1.0, 200.0));
  app.add_option("--lists", o.lists, "0: one scenario; N > 0: repeat scenarios until N lists are sent")
      ->capture_default_str();
  app.add_option("--scenario-max-s", o.scenario_max_s, "a scenario ends at the latest after this long [s]")
      ->capture_default_str();
  app.add_option("--answer-timeout-ms", o.answer_timeout_ms, "wait for answers after the last list [ms]")
      ->capture_default_str();
  app.add_option("--objects", o.objects, "objects per list: the other car plus up to 16 standing cars on arms 1, 3")
      ->capture_default_str()
      ->check(CLI::Range(1, 17));
  app.add_option("--status-timeout-ms", o.status_timeout_ms,
                 "heartbeat: no GNEP_STATUS for this long (after the first) and the car stops by itself [ms]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--json", json_out, "write the report (with every latency) to this JSON file");
  CLI11_PARSE(app, argc, argv);
  o.scenario = scenario == "paper-case2" ? gnep::PaperCase::kEarlyCrossing : gnep::PaperCase::kSimultaneousCrossing;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  lcm_t* lcm = lcm_create(o.lcm_url.empty() ? nullptr : o.lcm_url.c_str());
  if (lcm == nullptr) {
    std::fprintf(stderr, "gnep-sim-car: lcm_create failed (udpm needs a multicast route)\n");
    return 1;
  }
  SimReport report;
  {
    SimCar car(o, lcm);
    if (!car.ok()) {
      std::fprintf(stderr, "gnep-sim-car: setup failed\n");
      lcm_destroy(lcm);
      return 1;
    }
    report = car.run(&g_stop);
  }
  lcm_destroy(lcm);
  std::printf("gnep-sim-car %s: %s\n", scenario.c_str(), report.text().c_str());
  if (!json_out.empty()) {
    nlohmann::json j{{"scenario", scenario}, {"lists", report.lists},
                     {"missing_trajectory", report.missing_trajectory}, {"missing_status", report.missing_status},
                     {"duplicate_trajectory", report.duplicate_trajectory},
                     {"duplicate_status", report.duplicate_status}, {"p50_ms", report.p50_ms},
                     {"p99_ms", report.p99_ms}, {"max_ms", report.max_ms}, {"latency_ms", report.latency_ms},
                     {"min_gap_m", report.min_gap_m}, {"superseded", report.superseded},
                     {"deadline_missed", report.deadline_missed}, {"plans_out_of_order", report.plans_out_of_order},
                     {"lost_in_silence", report.lost_in_silence}};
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
    std::ofstream(json_out) << j.dump(1) << '\n';
  }
  return report.complete() ? 0 : 3;
}
