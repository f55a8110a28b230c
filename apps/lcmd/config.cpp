#include "config.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace gnep::lcmd {

namespace {

template <class T>
void get_if(const nlohmann::json& j, const char* key, T& value) {
  if (j.contains(key)) value = j.at(key).get<T>();
}

}  // namespace

bool parse_manoeuvre(const std::string& name, Manoeuvre& out) {
  if (name == "left") out = Manoeuvre::kLeft;
  else if (name == "straight") out = Manoeuvre::kStraight;
  else if (name == "right") out = Manoeuvre::kRight;
  else return false;
  return true;
}

IntersectionSpec intersection_from_json(const nlohmann::json& j) {
  IntersectionSpec spec;
  get_if(j, "lane_width", spec.lane_width);
  get_if(j, "path_ds", spec.path_ds);
  if (j.contains("arms")) {
    const nlohmann::json& arms = j.at("arms");
    if (!arms.is_array() || arms.size() != 4) throw std::runtime_error("map: \"arms\" must be an array of 4 arms");
    for (std::size_t i = 0; i < 4; ++i) {
      get_if(arms[i], "heading", spec.arms[i].heading);
      get_if(arms[i], "length", spec.arms[i].length);
      get_if(arms[i], "turn_start", spec.arms[i].turn_start);
    }
  }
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
      {"solver-threads", c.planner.solver_threads},
      {"stop-decel", c.stop.decel},
      {"stop-jerk", c.stop.jerk},
      {"match-lateral", c.planner.match.max_lateral},
      {"max-ttc", c.planner.match.max_ttc},
  };
}

void from_json_into(const nlohmann::json& j, DaemonConfig& c) {
  get_if(j, "lcm-url", c.lcm_url);
  get_if(j, "object-list-channel", c.object_list_channel);
  get_if(j, "trajectory-channel", c.trajectory_channel);
  get_if(j, "prediction-channel", c.prediction_channel);
  get_if(j, "status-channel", c.status_channel);
  get_if(j, "map", c.map_file);
  get_if(j, "ego-arm", c.ego_arm);
  get_if(j, "ego-manoeuvre", c.ego_manoeuvre);
  get_if(j, "deadline-ms", c.deadline_ms);
  get_if(j, "watchdog-ms", c.watchdog_ms);
  get_if(j, "plan-hold-ms", c.plan_hold_ms);
  get_if(j, "stale-ms", c.gate.stale_age_ms);
  get_if(j, "seq-reset-ms", c.gate.seq_reset_ms);
  get_if(j, "max-bytes", c.caps.max_bytes);
  get_if(j, "max-objects", c.caps.max_objects);
  get_if(j, "max-frame-id", c.caps.max_frame_id);
  get_if(j, "queue-slots", c.queue_slots);
  get_if(j, "verbose", c.verbose);
  get_if(j, "lock-memory", c.lock_memory);
  get_if(j, "ego-strategies", c.planner.ego_strategies);
  get_if(j, "opp-strategies", c.planner.opp_strategies);
  get_if(j, "solver", c.planner.solver);
  get_if(j, "solver-threads", c.planner.solver_threads);
  get_if(j, "stop-decel", c.stop.decel);
  get_if(j, "stop-jerk", c.stop.jerk);
  get_if(j, "match-lateral", c.planner.match.max_lateral);
  get_if(j, "max-ttc", c.planner.match.max_ttc);
}

int parse_daemon_config(int argc, const char* const* argv, DaemonConfig& out, std::string& message) {
  // Pass 1: only --config, so that the file's values become the defaults of pass 2.
  std::string config_file;
  {
    CLI::App pre;
    pre.allow_extras();
    pre.set_help_flag();
    pre.add_option("--config", config_file);
    try {
      pre.parse(argc, argv);
    } catch (const CLI::ParseError&) {
    }
  }
  if (!config_file.empty()) {
    std::ifstream in(config_file);
    if (!in) {
      message = "cannot read --config " + config_file;
      return 2;
    }
    try {
      from_json_into(nlohmann::json::parse(in), out);
    } catch (const std::exception& e) {
      message = "--config " + config_file + ": " + e.what();
      return 2;
    }
  }

  CLI::App app{
      "gnep-lcmd: plans the ego's trajectory as a Generalized Nash Equilibrium of the intersection game "
      "against the most critical road user, over LCM.\n"
      "Subscribes to the object list channel (gnep_lcm.object_list_t); answers every list with one "
      "gnep_lcm.planner_status_t and, when it has a plan or must fall back, one gnep_lcm.trajectory_t "
      "(and the opponent's predicted trajectory). Bad input never stops it: each kind gets its own "
      "status code and, without a recent valid plan, a jerk-limited FALLBACK stop.",
      "gnep-lcmd"};
  app.add_option("--config", config_file, "JSON file of these options (keys = long option names); flags win");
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
                 "intersection JSON {lane_width, path_ds, arms[4]{heading, length, turn_start}}; "
                 "empty: the paper's test track")
      ->capture_default_str();
  app.add_option("--ego-arm", out.ego_arm, "arm the ego arrives on: 0 NE, 1 NW, 2 SW, 3 SE")
      ->capture_default_str()
      ->check(CLI::Range(0, 3));
  app.add_option("--ego-manoeuvre", out.ego_manoeuvre, "the ego's route: left | straight | right")
      ->capture_default_str()
      ->check(CLI::IsMember({"left", "straight", "right"}));
  app.add_option("--deadline-ms", out.deadline_ms, "planning deadline from a list's reception [ms]")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option("--stale-ms", out.gate.stale_age_ms, "lists older (or further ahead) than this are refused [ms]")
      ->capture_default_str();
  app.add_option("--seq-reset-ms", out.gate.seq_reset_ms, "after this long without a valid list any seq is accepted [ms]")
      ->capture_default_str();
  app.add_option("--watchdog-ms", out.watchdog_ms, "no valid list for this long: publish the fallback, repeatedly [ms]")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 1e6));
  app.add_option("--plan-hold-ms", out.plan_hold_ms,
                 "after a refused input, a NORMAL plan younger than this stands (no fallback) [ms]")
      ->capture_default_str();
  app.add_option("--max-bytes", out.caps.max_bytes, "size cap of an object list message [bytes]")
      ->capture_default_str()
      ->check(CLI::Range(64, 1 << 24));
  app.add_option("--max-objects", out.caps.max_objects, "capacity: objects per list")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxObjectsHard));
  app.add_option("--max-frame-id", out.caps.max_frame_id, "cap on frame_id's length [chars]")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
  app.add_option("--queue-slots", out.queue_slots, "hand-off queue slots between the LCM and planner threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--ego-strategies", out.planner.ego_strategies, "ego's strategy grid size")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--opp-strategies", out.planner.opp_strategies, "opponent's strategy grid size")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--solver", out.planner.solver,
                 "equilibrium solver: pso (gnep's) | pso-paper | ibr | exhaustive")
      ->capture_default_str()
      ->check(CLI::IsMember({"pso", "pso-paper", "ibr", "exhaustive"}));
  app.add_option("--solver-threads", out.planner.solver_threads, "solver threads (1 or 2)")
      ->capture_default_str()
      ->check(CLI::Range(1, 2));
  app.add_option("--stop-decel", out.stop.decel, "fallback stop deceleration [m/s^2]")->capture_default_str();
  app.add_option("--stop-jerk", out.stop.jerk, "fallback stop jerk [m/s^3]")->capture_default_str();
  app.add_option("--match-lateral", out.planner.match.max_lateral, "map matching: max lateral offset [m]")
      ->capture_default_str();
  app.add_option("--max-ttc", out.planner.match.max_ttc, "road users further than this from the conflict are ignored [s]")
      ->capture_default_str();
  app.add_flag("--verbose", out.verbose, "print every status other than OK to stderr");
  app.add_flag("--lock-memory", out.lock_memory,
               "lock all memory (mlockall) and prefault the stacks at start: no page faults, resident memory "
               "flat (needs CAP_IPC_LOCK or RLIMIT_MEMLOCK; exits 1 when refused)");
  bool print_config = false;
  app.add_flag("--print-config", print_config, "print the effective configuration as JSON and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    std::ostringstream os, es;
    const int rc = app.exit(e, os, es);
    message = os.str() + es.str();
    return rc == 0 ? 1 : rc;  // --help: print and exit 0 (caller maps 1 to exit 0)
  }
  if (print_config) {
    message = to_json(out).dump(2);
    return 1;
  }
  return 0;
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
    std::ifstream in(c.map_file);
    if (!in) {
      error = "cannot read --map " + c.map_file;
      return false;
    }
    try {
      c.planner.map = intersection_from_json(nlohmann::json::parse(in));
    } catch (const std::exception& e) {
      error = "--map " + c.map_file + ": " + e.what();
      return false;
    }
  }
  return true;
}

}  // namespace gnep::lcmd
