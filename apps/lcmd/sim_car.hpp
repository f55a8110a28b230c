// gnep-sim-car: a gnep-sim scenario (the paper cases, three-cars, four-cars, ..., or a scenario
// file; gnep_sim::resolve_scenario) as a closed loop over LCM. Publishes object lists at a fixed
// rate with every other car, moves the ego along the trajectories it receives (at constant speed
// along its lane before the first one) and every other car by gnep-sim's human driver model
// (gnep_sim::HumanDriver on a gnep_sim::KinematicCar, each reacting to every other car as in
// gnep-sim), checks the footprints of every pair (gnep_sim::PairChecker), and measures how every
// list was answered (one status each; one trajectory each unless superseded by a newer list) and
// how fast (list published -> trajectory received). A heartbeat on GNEP_STATUS: no status for
// --status-timeout-ms and the car drops the last plan and stops by itself.
#pragma once

#include "snapshot.hpp"

#include "gnep_sim/footprint.hpp"
#include "gnep_sim/human_driver.hpp"
#include "gnep_sim/scenario.hpp"
#include "gnep_sim/traffic.hpp"

#include <gnep/geometry/intersection.hpp>
#include <gnep/model/game.hpp>
#include <gnep/model/scenarios.hpp>

#include <lcm/lcm.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gnep::lcmd {

struct SimOptions {
  gnep_sim::SimScenario scenario;      // 2..8 cars (gnep_sim::resolve_scenario); agent 0: the ego
  std::string lcm_url;                 // empty: LCM_DEFAULT_URL
  std::string object_list_channel = "GNEP_OBJECT_LIST";
  std::string trajectory_channel = "GNEP_TRAJECTORY";
  std::string status_channel = "GNEP_STATUS";
  double rate_hz = 20.0;               // object lists per second
  int lists = 0;                       // 0: one scenario run; > 0: repeat scenarios until this many lists
  double scenario_max_s = 25.0;        // a scenario ends at the latest after this long [s]
  double answer_timeout_ms = 3000.0;   // wait for late answers after the last list [ms]
  bool human_attentive = true;         // false: every human driver ignores the others (HumanParams::attentive)
  // Objects per list: the scenario's other cars, then standing cars queued on arms 1 and 3 (only
  // in two-car scenarios: arms 1 and 3 are free there); 0: the other cars only.
  int objects = 0;
  // Heartbeat: the daemon publishes a status per list (and one per --watchdog-ms when lists stop);
  // no status for this long means it is gone: the car stops by itself [ms].
  double status_timeout_ms = 500.0;
  double self_stop_decel = 2.5;        // the car's own stop [m/s^2]
};

// A time without any GNEP_STATUS longer than the status timeout.
struct Silence {
  std::int64_t last_status_utime = 0;   // wall clock of the last status before it [us]
  std::int64_t detected_utime = 0;      // when the car noticed it and started its own stop [us]
  std::int64_t resumed_utime = 0;       // first status after it (0: none until the end) [us]
  int first_code = -1;                  // that status's code
  std::int64_t first_source_seq = -1;   // and the list it answers
  std::int64_t last_seq_before = 0;     // last list published before it was noticed
  double v_detected = 0.0, v_resumed = 0.0;  // ego speed when noticed and when answers resumed [m/s]
};

struct SimReport {
  std::int64_t lists = 0;
  std::int64_t with_one_trajectory = 0, with_one_status = 0;
  std::int64_t missing_trajectory = 0, missing_status = 0;
  std::int64_t duplicate_trajectory = 0, duplicate_status = 0;
  std::int64_t superseded = 0;          // answered ERR_OVERLOAD: replaced by a newer list (no plan)
  std::int64_t deadline_missed = 0;     // plans with code DEADLINE_MISSED
  std::int64_t plans_out_of_order = 0;  // a trajectory for an older list after one for a newer
  std::int64_t lost_in_silence = 0;     // lists published during a silence, never answered
  std::int64_t scenarios = 0;
  std::vector<Silence> silences;
  std::map<int, std::int64_t> status_codes;       // code -> count (answers to our lists)
  std::map<int, std::int64_t> trajectory_types;   // type -> count
  std::vector<double> latency_ms;                 // per answered list
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
  double min_gap_m = 1e9;                         // closest centre distance of the ego to another car [m]
  // Collision verdict from the footprints of every pair (FCL boxes of length x width, as gnep-sim).
  bool collision = false;
  std::vector<std::string> collision_pairs;       // "i-j" (agent indices, 0 = ego), as gnep-sim's
  double collision_first_s = -1.0;                // scenario time of the first overlap [s]; -1: none
  std::int64_t collision_steps = 0;               // simulation steps with overlapping footprints
  double min_clearance_m = 1e9;                   // smallest footprint distance (0 when colliding) [m]
  // Every list published outside a silence answered by exactly one status, and by exactly one
  // trajectory when that status says it was planned from it; plans in list order.
  bool complete() const noexcept {
    return lists > 0 && missing_trajectory == 0 && missing_status == 0 && duplicate_trajectory == 0 &&
           duplicate_status == 0 && plans_out_of_order == 0;
  }
  std::string text() const;
};

class SimCar {
 public:
  SimCar(const SimOptions& options, lcm_t* lcm);
  ~SimCar();
  bool ok() const noexcept { return ok_; }
  // Runs until the scenario (or list count) ends and the answers are in, or `stop` is set.
  SimReport run(const volatile bool* stop = nullptr);

  void on_trajectory(const void* data, int size) noexcept;
  void on_status(const void* data, int size) noexcept;

 private:
  struct EgoPlan {
    std::int64_t source_utime = 0;
    std::vector<double> t, x, y, yaw, v, a;
  };
  void reset_scenario();
  void step(double dt, std::int64_t now_utime);
  void publish_list(std::int64_t now_utime);
  void check_heartbeat();

  SimOptions options_;
  lcm_t* lcm_ = nullptr;
  bool ok_ = false;
  lcm_subscription_t* sub_traj_ = nullptr;
  lcm_subscription_t* sub_status_ = nullptr;
  gnep_sim::Traffic traffic_;      // every car's path and how they meet (gnep-sim's)
  gnep_sim::PairChecker checker_;  // every pair's footprints
  std::vector<PathPoint> queued_;  // where the standing extra cars are
  // Simulated state.
  double ego_x_ = 0, ego_y_ = 0, ego_yaw_ = 0, ego_v_ = 0, ego_a_ = 0, ego_s_ = 0;
  std::vector<gnep_sim::KinematicCar> cars_;     // cars_[i - 1]: agent i, driven by humans_[i - 1]
  std::vector<gnep_sim::HumanDriver> humans_;    // re-seeded per scenario (seed: its index)
  std::vector<gnep_sim::Frenet> frenet_;         // agent i map-matched on its path (i - 1)
  std::vector<gnep_sim::CarState> states_;       // every car's state for the pair check (0: the ego)
  double scenario_t_ = 0;
  bool have_plan_ = false;
  EgoPlan plan_;
  // Bookkeeping per published seq.
  std::int64_t next_seq_ = 1;
  std::vector<MonoClock::time_point> published_at_;
  std::vector<int> trajectories_, statuses_;
  std::vector<std::int16_t> codes_;  // first status code per list
  std::vector<double> latency_;
  std::int64_t last_plan_seq_ = 0;
  bool have_status_ = false, silent_ = false, self_stop_ = false;
  MonoClock::time_point last_status_{};
  std::int64_t last_status_utime_ = 0;
  std::vector<std::pair<MonoClock::time_point, MonoClock::time_point>> silence_spans_;  // published-in windows
  SimReport report_;
};

}  // namespace gnep::lcmd
