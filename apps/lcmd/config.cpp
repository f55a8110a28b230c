#include "config.hpp"

#include "cli.hpp"
#include "scenario_json.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <utility>
#include <vector>
#include <fstream>
#include <sstream>

namespace gnep::lcmd {

bool parse_manoeuvre(const std::string& name, Manoeuvre& out) {
  if (name == "left") out = Manoeuvre::kLeft;
  else if (name == "straight") out = Manoeuvre::kStraight;
  else if (name == "right") out = Manoeuvre::kRight;
  else return false;
  return true;
}

IntersectionSpec intersection_from_json(const nlohmann::json& j) {
  IntersectionSpec spec;
  Error err;
  io::parse_intersection(j, "map", &spec, &err);
  if (err.code != Errc::kOk) throw std::runtime_error(err.message);
  return spec;
}

nlohmann::json to_json(const DaemonConfig& c) {
  return nlohmann::json{
      {"lcm-url", c.lcm_url},
      {"object-list-channel", c.object_list_channel},
      {"trajectory-channel", c.trajectory_channel},
      {"prediction-channel", c.prediction_channel},
      {"status-channel", c.status_channel},
      {"map", c.map_file},
      {"ego-arm", c.ego_arm},
      {"ego-manoeuvre", c.ego_manoeuvre},
      {"deadline-ms", c.deadline_ms},
      {"watchdog-ms", c.watchdog_ms},
      {"plan-hold-ms", c.plan_hold_ms},
      {"stale-ms", c.gate.stale_age_ms},
      {"seq-reset-ms", c.gate.seq_reset_ms},
      {"max-bytes", c.caps.max_bytes},
      {"max-objects", c.caps.max_objects},
      {"max-frame-id", c.caps.max_frame_id},
      {"queue-slots", c.queue_slots},
      {"verbose", c.verbose},
      {"lock-memory", c.lock_memory},
      {"ego-strategies", c.planner.ego_strategies},
      {"opp-strategies", c.planner.opp_strategies},
      {"solver", c.planner.solver},
      {"threads", c.planner.solver_threads},
      {"max-players", c.planner.max_players},
      {"stop-decel", c.stop.decel},
      {"stop-jerk", c.stop.jerk},
      {"match-lateral", c.planner.match.max_lateral},
      {"max-ttc", c.planner.match.max_ttc},
      {"wheelbase", c.planner.ego_vehicle.wheelbase},
      {"a-max", c.planner.ego_vehicle.limits.a_max},
      {"d-max", c.planner.ego_vehicle.limits.d_max},
      {"a-lat-max", c.planner.ego_vehicle.limits.a_lat_max},
      {"j-lon-max", c.planner.ego_vehicle.limits.j_lon_max},
      {"j-lat-max", c.planner.ego_vehicle.limits.j_lat_max},
      {"steer-max", c.planner.ego_vehicle.limits.steer_max},
      {"steer-rate-max", c.planner.ego_vehicle.limits.steer_rate_max},
  };
}

namespace {

// Every option of the daemon except --config and --print-config, bound to `out`; the config
// file's keys go through the same options (same names, same ranges). ~80 lines: one flat table.
void add_options(CLI::App& app, DaemonConfig& out) {
  app.add_option("--lcm-url", out.lcm_url,
                 "LCM provider URL; empty: $LCM_DEFAULT_URL, else LCM's default udpm://239.255.76.67:7667")
      ->capture_default_str();
  app.add_option("--object-list-channel", out.object_list_channel, "input channel (object_list_t)")
      ->capture_default_str();
  app.add_option("--trajectory-channel", out.trajectory_channel, "ego plan channel (trajectory_t)")
      ->capture_default_str();
  app.add_option("--prediction-channel", out.prediction_channel,
                 "opponent's equilibrium trajectory channel (trajectory_t)")
      ->capture_default_str();
  app.add_option("--status-channel", out.status_channel, "status channel (planner_status_t)")->capture_default_str();
  app.add_option("--map", out.map_file,
                 "intersection JSON {lane_width, path_ds, right_before_left, arms[4]{heading_deg, length, turn_start, stop, give_way, stop_line}} "
                 "(a scenario file's \"intersection\", docs/scenario-schema.md); empty: the paper's test track")
      ->capture_default_str();
  app.add_option("--ego-arm", out.ego_arm, "arm the ego arrives on: 0 NE, 1 NW, 2 SW, 3 SE")
      ->capture_default_str()
      ->check(cli::integer_in(0, 3));
  app.add_option("--ego-manoeuvre", out.ego_manoeuvre, "the ego's route: left | straight | right")
      ->capture_default_str()
      ->check(CLI::IsMember({"left", "straight", "right"}));
  app.add_option("--deadline-ms", out.deadline_ms, "planning deadline from a list's reception [ms]")
      ->capture_default_str()
      ->check(cli::real_in(1.0, 10000.0));
  app.add_option("--stale-ms", out.gate.stale_age_ms,
                 "lists older (or further ahead) than this are refused [ms]; up to 1e12 to replay an old log")
      ->capture_default_str()
      ->check(cli::real_in(0.001, 1e12));
  app.add_option("--seq-reset-ms", out.gate.seq_reset_ms,
                 "after this long without a valid list any seq is accepted [ms]; up to 1e12 (log replay)")
      ->capture_default_str()
      ->check(cli::real_in(0.0, 1e12));
  app.add_option("--watchdog-ms", out.watchdog_ms, "no valid list for this long: publish the fallback, repeatedly [ms]")
      ->capture_default_str()
      ->check(cli::real_in(10.0, 1e6));
  app.add_option("--plan-hold-ms", out.plan_hold_ms,
                 "after a refused input, a NORMAL plan younger than this stands (no fallback) [ms]")
      ->capture_default_str()
      ->check(cli::real_in(0.0, 1e6));
  app.add_option("--max-bytes", out.caps.max_bytes, "size cap of an object list message [bytes]")
      ->capture_default_str()
      ->check(cli::integer_in(64, 1 << 24));
  app.add_option("--max-objects", out.caps.max_objects, "capacity: objects per list")
      ->capture_default_str()
      ->check(cli::integer_in(0, kMaxObjectsHard));
  app.add_option("--max-frame-id", out.caps.max_frame_id, "cap on frame_id's length [chars]")
      ->capture_default_str()
      ->check(cli::integer_in(0, 4096));
  app.add_option("--queue-slots", out.queue_slots, "slots of the ring of refusal notes between the LCM and planner threads (valid lists go through a latest-value slot)")
      ->capture_default_str()
      ->check(cli::integer_in(1, 1024));
  app.add_option("--ego-strategies", out.planner.ego_strategies, "ego's strategy grid size")
      ->capture_default_str()
      ->check(cli::integer_in(1, 1024));
  app.add_option("--opp-strategies", out.planner.opp_strategies, "opponent's strategy grid size")
      ->capture_default_str()
      ->check(cli::integer_in(1, 1024));
  app.add_option("--solver", out.planner.solver,
                 "equilibrium solver: pso (gnep's) | pso-paper | ibr | exhaustive")
      ->capture_default_str()
      ->check(CLI::IsMember({"pso", "pso-paper", "ibr", "exhaustive"}));
  app.add_option("--threads,--solver-threads", out.planner.solver_threads, "solver threads (1 or 2)")
      ->capture_default_str()
      ->check(cli::integer_in(1, 2));
  app.add_option("--max-players", out.planner.max_players,
                 "agents of the planned game: the ego and up to this - 1 road users, the most urgent (2: one opponent)")
      ->capture_default_str()
      ->check(cli::integer_in(2, kMaxPlayers));
  app.add_option("--stop-decel", out.stop.decel, "fallback stop deceleration [m/s^2]")
      ->capture_default_str()
      ->check(cli::real_in(0.1, 20.0));
  // The ego's limits: every published plan respects them (gnep/planner/drivability.hpp).
  VehicleLimits& lim = out.planner.ego_vehicle.limits;
  app.add_option("--wheelbase", out.planner.ego_vehicle.wheelbase, "ego wheelbase (single-track model) [m]")
      ->capture_default_str()->check(cli::real_in(0.5, 10.0));
  app.add_option("--a-max", lim.a_max, "ego max acceleration [m/s^2]")->capture_default_str()->check(cli::real_in(0.1, 20.0));
  app.add_option("--d-max", lim.d_max, "ego max deceleration [m/s^2]")->capture_default_str()->check(cli::real_in(0.1, 20.0));
  app.add_option("--a-lat-max", lim.a_lat_max, "ego max lateral acceleration [m/s^2]")
      ->capture_default_str()->check(cli::real_in(0.1, 20.0));
  app.add_option("--j-lon-max", lim.j_lon_max, "ego max longitudinal jerk [m/s^3]")
      ->capture_default_str()->check(cli::real_in(0.1, 100.0));
  app.add_option("--j-lat-max", lim.j_lat_max, "ego max lateral jerk [m/s^3]")
      ->capture_default_str()->check(cli::real_in(0.1, 100.0));
  app.add_option("--steer-max", lim.steer_max, "ego max road-wheel steering angle [rad]")
      ->capture_default_str()->check(cli::real_in(0.05, 1.4));
  app.add_option("--steer-rate-max", lim.steer_rate_max, "ego max road-wheel steering rate [rad/s]")
      ->capture_default_str()->check(cli::real_in(0.01, 10.0));
  app.add_option("--stop-jerk", out.stop.jerk, "fallback stop jerk [m/s^3]")->capture_default_str()->check(cli::real_in(0.1, 100.0));
  app.add_option("--match-lateral", out.planner.match.max_lateral, "map matching: max lateral offset [m]")
      ->capture_default_str()
      ->check(cli::real_in(0.0, 100.0));
  app.add_option("--max-ttc", out.planner.match.max_ttc, "road users further than this from the conflict are ignored [s]")
      ->capture_default_str()
      ->check(cli::real_in(0.0, 1000.0));
  app.add_flag("--verbose", out.verbose, "print every status other than OK to stderr");
  app.add_flag("--lock-memory", out.lock_memory,
               "lock all memory (mlockall) and prefault the stacks at start: no page faults, resident memory "
               "flat (needs CAP_IPC_LOCK or RLIMIT_MEMLOCK; exits 1 when refused)");
}

// The config file's keys as arguments of those options ({"deadline-ms": 25} -> --deadline-ms 25).
std::vector<std::string> config_args(const nlohmann::json& j, const CLI::App& app) {
  if (!j.is_object()) throw std::runtime_error(std::string("expected a JSON object of options, got ") + j.type_name());
  std::vector<std::string> args{"gnep-lcmd"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    if (app.get_option_no_throw("--" + key) == nullptr)
      throw std::runtime_error(key + ": unknown key (the keys are the long option names, e.g. deadline-ms)");
    const nlohmann::json& v = it.value();
    if (v.is_boolean()) {
      args.push_back("--" + key + "=" + (v.get<bool>() ? "true" : "false"));
    } else if (v.is_string()) {
      args.push_back("--" + key);
      args.push_back(v.get<std::string>());
    } else if (v.is_number()) {
      args.push_back("--" + key);
      args.push_back(v.dump());
    } else {
      throw std::runtime_error(key + ": expected a number, a string or true/false, got " + v.type_name());
    }
  }
  return args;
}

// Applies `j` to `c` through the options; throws std::runtime_error naming the key.
void apply_config_json(const nlohmann::json& j, DaemonConfig& c) {
  CLI::App app{"gnep-lcmd config", "gnep-lcmd"};
  app.set_help_flag();
  add_options(app, c);
  std::vector<std::string> args = config_args(j, app);
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace

void from_json_into(const nlohmann::json& j, DaemonConfig& c) { apply_config_json(j, c); }

namespace {

// Pass 1 of parse_daemon_config: only --config, so that the file's values become the defaults of
// pass 2 (the command line). Returns 0, or kExitUsage with *message naming the file and key.
int apply_config_file(int argc, const char* const* argv, DaemonConfig& out, std::string& message) {
  std::string config_file;
  CLI::App pre;
  pre.allow_extras();
  pre.set_help_flag();
  pre.add_option("--config", config_file);
  try {
    pre.parse(argc, argv);
  } catch (const CLI::ParseError&) {
  }
  if (config_file.empty()) return 0;
  nlohmann::json doc;
  std::string error;
  if (!cli::read_json_file(config_file, &doc, &error)) {
    message = "gnep-lcmd: --config " + error + "\n";
    return cli::kExitUsage;
  }
  try {
    apply_config_json(doc, out);
  } catch (const std::exception& e) {
    message = "gnep-lcmd: --config " + config_file + ": " + e.what() + "\n";
    return cli::kExitUsage;
  }
  return 0;
}

constexpr const char* kDaemonDescription =
    "gnep-lcmd: plans the ego's trajectory as a Generalized Nash Equilibrium of the intersection game "
    "against the most critical road user, over LCM.\n"
    "Subscribes to the object list channel (gnep_lcm.object_list_t); answers every list with one "
    "gnep_lcm.planner_status_t and, when it has a plan or must fall back, one gnep_lcm.trajectory_t "
    "(and the opponent's predicted trajectory). Bad input never stops it: each kind gets its own "
    "status code and, without a recent valid plan, a jerk-limited FALLBACK stop.";

// --print-config: the checked configuration as JSON (returns 1: print and exit 0), or kExitUsage.
int print_config_of(const DaemonConfig& out, std::string& message) {
  DaemonConfig checked = out;
  std::string error;
  if (!finalize_daemon_config(checked, error)) {
    message = "gnep-lcmd: " + error + "\n";
    return cli::kExitUsage;
  }
  message = to_json(out).dump(2);
  return 1;
}

}  // namespace

int parse_daemon_config(int argc, const char* const* argv, DaemonConfig& out, std::string& message) {
  if (const int rc = apply_config_file(argc, argv, out, message); rc != 0) return rc;
  CLI::App app{kDaemonDescription, "gnep-lcmd"};
  std::string config_file;
  app.add_option("--config", config_file,
                 "JSON file of these options (keys = long option names, same ranges; unknown keys are errors); "
                 "flags win");
  add_options(app, out);
  bool print_config = false;
  app.add_flag("--print-config", print_config, "check and print the effective configuration as JSON and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    message = app.help();
    return 1;  // print and exit 0
  } catch (const CLI::ParseError& e) {
    message = cli::parse_error_line(app, e) + "\n";
    return cli::kExitUsage;
  }
  return print_config ? print_config_of(out, message) : 0;
}

bool finalize_daemon_config(DaemonConfig& c, std::string& error) {
  if (!parse_manoeuvre(c.ego_manoeuvre, c.planner.ego_route.manoeuvre)) {
    error = "ego-manoeuvre: left, straight or right";
    return false;
  }
  if (c.ego_arm < 0 || c.ego_arm > 3) {
    error = "ego-arm: 0..3";
    return false;
  }
  c.planner.ego_route.from_arm = c.ego_arm;
  if (!std::isfinite(c.stop.decel) || !std::isfinite(c.stop.jerk) || c.stop.decel <= 0.0 || c.stop.jerk <= 0.0) {
    error = "stop-decel, stop-jerk: must be > 0";
    return false;
  }
  if (!(c.gate.stale_age_ms > 0.0)) {
    error = "stale-ms: must be > 0";
    return false;
  }
  if (!c.map_file.empty()) {
    nlohmann::json doc;
    if (!cli::read_json_file(c.map_file, &doc, &error)) {
      error = "--map " + error;
      return false;
    }
    try {
      c.planner.map = intersection_from_json(doc);
    } catch (const std::exception& e) {
      error = "--map " + c.map_file + ": " + e.what();
      return false;
    }
  }
  return true;
}

PlannerOptions daemon_planner_options(const DaemonConfig& config) {
  PlannerOptions planner = config.planner;
  planner.fallback.decel = config.stop.decel;  // one stop profile: the planner's and the daemon's own
  planner.fallback.jerk = config.stop.jerk;
  return planner;
}

}  // namespace gnep::lcmd
