// The human driver of a car other than Ego (see HumanParams): not the planner's prediction but an
// independent behaviour model with its own perception delay and seeded randomness, reacting to
// every other car. The one human model of gnep-sim and gnep-sim-car (library gnep_sim_world).
#pragma once

#include "gnep_sim/conflict.hpp"
#include "gnep_sim/frenet.hpp"
#include "gnep_sim/kinematic_car.hpp"

#include <gnep/model/vehicle.hpp>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace gnep_sim {

// A human driver. Longitudinal: a speed law towards min(desired speed, curve speed, stopping
// speed) with comfortable acceleration/braking, a reaction delay on every decision and a noisy
// acceleration; lateral: an Ornstein-Uhlenbeck wander of the lane offset; interaction: a
// gap-acceptance decision at each conflict zone on the (delayed) perception of the car whose path
// crosses there (it yields when any of them says yield), a car-following term (IDM's) behind
// a car in its own lane, and in a merge with another human who goes first (merge_accel).
struct HumanParams {
  double desired_speed = 8.0;      // cruising speed [m/s]
  double lat_accel_comfort = 2.0;  // lateral acceleration it accepts in the turn [m/s^2]
  double accel = 1.5;              // comfortable acceleration [m/s^2]
  double decel = 2.0;              // comfortable braking [m/s^2]
  double max_decel = 6.0;          // hardest braking it will use [m/s^2]
  double speed_gain = 0.8;         // a = gain (v_ref - v), clamped [1/s]
  double reaction_time = 0.8;      // delay of perception and of the pedal response [s]
  double accel_noise = 0.15;       // std of a white acceleration disturbance [m/s^2]
  double lateral_sigma = 0.12;     // stationary std of the lane offset [m]
  double lateral_tau = 2.5;        // correlation time of the offset wander [s]
  double critical_gap = 1.5;       // time margin it wants over a crossing car at the zone [s]
  // 0: goes first only if it can clear the zone before the other car arrives (cautious);
  // 1: goes first as soon as it arrives first (assertive); in between: interpolated.
  double assertiveness = 0.5;
  bool attentive = true;           // false: ignores every other car (crossing ones and the one ahead)
};

// Where two cars' paths share a lane (the same arm in, or the same arm out): its arc length plus
// `offset` is on this driver's path while both are within [from, until] of this path.
struct SharedLane {
  bool shared = false;
  double offset = 0.0, from = 0.0, until = 0.0;  // [m]
};

// Another car as one driver sees it: a car whose path crosses or merges into its own (a conflict
// zone), a car in a shared lane (followed), both (a merge), or neither.
struct OtherCar {
  gnep::Vehicle vehicle;
  ConflictIntervals zone;  // self = this driver's path; none: has_conflict(zone) false
  SharedLane lane;
  // It has the right of way when it waits at its line (a human from this driver's right: humans
  // settle a standstill between them by the right-hand rule; never set towards Ego).
  bool priority = false;
  // A merge with another human (never set towards Ego: towards Ego the human is the two-car model,
  // unchanged): from its stop line of the merge on, committed or not, it settles with that car who
  // goes first and lets it go first (stops before the merge zone or falls in behind) when it is
  // (HumanDriver::merge_accel): a driver merging still watches the car beside it.
  bool merge_watch = false;
  bool merge_first = false;  // in a tie the other car goes first (Traffic::merge_first)
};
inline constexpr int kMaxOtherCars = gnep::kMaxAgents - 1;

struct DriverCommand {
  double accel = 0.0;   // [m/s^2]
  double kappa = 0.0;   // path curvature [1/m]
};

class HumanDriver {
 public:
  // Every other car (at most kMaxOtherCars; std::invalid_argument otherwise), in the order step()
  // receives their states.
  HumanDriver(const HumanParams& p, const gnep::ReferencePath& path, const gnep::Vehicle& self,
              std::vector<OtherCar> others, std::uint64_t seed);
  // One other car crossing at `zone` (seen from this driver: self = its own path's interval).
  HumanDriver(const HumanParams& p, const gnep::ReferencePath& path, const gnep::Vehicle& self,
              const gnep::Vehicle& other, const ConflictIntervals& zone, std::uint64_t seed);

  // One step of dt [s] at time t [s]: own map-matched pose and speed, every other car's arc length
  // on its own path and speed as they are now (others_s[j], others_v[j] for others[j]; the driver
  // sees them reaction_time late).
  DriverCommand step(double t, const Frenet& self, double v, const double* others_s, const double* others_v, double dt);
  DriverCommand step(double t, const Frenet& self, double v, double other_s, double other_v, double dt) {
    return step(t, self, v, &other_s, &other_v, dt);
  }

  bool yielding() const noexcept;   // to any crossing car
  bool committed() const noexcept;  // to every conflict zone
  bool yielding_to(int j) const noexcept { return yielding_[static_cast<std::size_t>(j)]; }
  double offset_target() const noexcept { return offset_; }
  double speed_reference() const noexcept { return v_ref_; }
  // Centre arc length where it stops when it yields: its nearest line of a zone it yields at [m].
  double stop_s() const noexcept;

 private:
  struct Seen {
    double t = -1e9;
    std::array<double, kMaxOtherCars> s{}, v{};
  };
  const Seen& perceived(double t, double delay) const noexcept;
  void decide(const Frenet& self, double v, const Seen& seen) noexcept;
  void decide_crossing(int j, const Frenet& self, double v, double other_s, double other_v) noexcept;
  double follow_accel(const Frenet& self, double v, const Seen& seen) const noexcept;
  double merge_accel(const Frenet& self, double v, const Seen& seen, const Seen& before) noexcept;
  double idm_accel(double v, double gap, double lead_v) const noexcept;
  double stop_accel(double dist, double v) const noexcept;
  double curve_speed_limit(double s) const noexcept;

  HumanParams p_;
  const gnep::ReferencePath* path_ = nullptr;
  gnep::Vehicle self_;
  std::vector<OtherCar> others_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  static constexpr int kHistory = 256;  // 5.1 s of 0.02 s steps
  std::array<Seen, kHistory> history_{};
  int head_ = 0, count_ = 0;
  double offset_ = 0.0, accel_noise_ = 0.0, v_ref_ = 0.0;
  std::array<bool, kMaxOtherCars> yielding_{}, committed_{};  // per other car (crossing ones)
  std::array<bool, kMaxOtherCars> merge_held_{};  // per other car: it lets that one go first in their merge
};

}  // namespace gnep_sim
