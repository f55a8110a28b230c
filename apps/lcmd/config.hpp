// gnep-lcmd's configuration: defaults, a JSON config file (--config), then command-line flags
// (which win). The map is the paper's intersection unless --map names a JSON file.
#pragma once

#include "fallback.hpp"
#include "inbound.hpp"
#include "input_gate.hpp"
#include "planner.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace gnep::lcmd {

struct DaemonConfig {
  std::string lcm_url;  // empty: LCM_DEFAULT_URL, else LCM's own default
  std::string object_list_channel = "GNEP_OBJECT_LIST";
  std::string trajectory_channel = "GNEP_TRAJECTORY";
  std::string prediction_channel = "GNEP_PREDICTION";
  std::string status_channel = "GNEP_STATUS";
  std::string map_file;                 // empty: the paper's intersection
  int ego_arm = 0;                      // arm the ego arrives on (0 NE, 1 NW, 2 SW, 3 SE)
  std::string ego_manoeuvre = "left";   // left | straight | right
  double deadline_ms = 40.0;            // from reception of a list to the solve's end [ms]
  double watchdog_ms = 300.0;           // no valid list for this long: fallback [ms]
  double plan_hold_ms = 500.0;          // a NORMAL plan younger than this is still followed [ms]
  int queue_slots = 1024;               // hand-off notes (superseded or refused inputs awaiting a status)
  bool verbose = false;                 // one stderr line per status that is not OK
  bool lock_memory = false;             // mlockall + a prefaulted stack: resident memory flat from the start
  PlannerOptions planner;
  InboundCaps caps;
  GateOptions gate;
  StopProfile stop;
};

// Parses argv. Returns 0 to run, or an exit code (e.g. after --help, or 2 on a bad option) with
// the text to print in `message`.
int parse_daemon_config(int argc, const char* const* argv, DaemonConfig& out, std::string& message);

// Checks values and loads the map file; false with a reason when something is off.
bool finalize_daemon_config(DaemonConfig& config, std::string& error);

// The planner's options of a configuration, as gnep-lcmd plans with them (the planner's
// minimum-risk stop is the daemon's --stop-* profile).
PlannerOptions daemon_planner_options(const DaemonConfig& config);

nlohmann::json to_json(const DaemonConfig& c);
void from_json_into(const nlohmann::json& j, DaemonConfig& c);  // throws nlohmann::json::exception
bool parse_manoeuvre(const std::string& name, Manoeuvre& out);

// Reads the --map file: a scenario file's "intersection" object (gnep::io::parse_intersection,
// docs/scenario-schema.md): {"lane_width": m, "path_ds": m, "arms": [{"heading_deg": deg,
// "length": m, "turn_start": m} x 4]}; missing keys keep the paper's values. Throws
// std::runtime_error naming the field ("map.arms[1].heading_deg: expected a number, got string").
IntersectionSpec intersection_from_json(const nlohmann::json& j);

}  // namespace gnep::lcmd
