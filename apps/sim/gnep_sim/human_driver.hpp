// The human driver of Opp (see HumanParams): not the planner's prediction of Opp but an
// independent behaviour model with its own perception delay and seeded randomness. The one human
// model of gnep-sim and gnep-sim-car (library gnep_sim_world).
#pragma once

#include "gnep_sim/conflict.hpp"
#include "gnep_sim/frenet.hpp"
#include "gnep_sim/kinematic_car.hpp"

#include <gnep/model/vehicle.hpp>

#include <array>
#include <cstdint>
#include <random>

namespace gnep_sim {

// The human driver of Opp. Longitudinal: a speed law towards min(desired speed, curve speed,
// stopping speed) with comfortable acceleration/braking, a reaction delay on every decision and a
// noisy acceleration; lateral: an Ornstein-Uhlenbeck wander of the lane offset; interaction: a
// gap-acceptance decision at the conflict zone on the (delayed) perception of the other car.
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
  double critical_gap = 1.5;       // time margin it wants over the other car at the zone [s]
  // 0: goes first only if it can clear the zone before the other car arrives (cautious);
  // 1: goes first as soon as it arrives first (assertive); in between: interpolated.
  double assertiveness = 0.5;
  bool attentive = true;           // false: ignores the other car entirely
};

struct DriverCommand {
  double accel = 0.0;   // [m/s^2]
  double kappa = 0.0;   // path curvature [1/m]
};

class HumanDriver {
 public:
  // `zone` is seen from this driver: self = its own path's interval, other = the other car's.
  HumanDriver(const HumanParams& p, const gnep::ReferencePath& path, const gnep::Vehicle& self,
              const gnep::Vehicle& other, const ConflictIntervals& zone, std::uint64_t seed);

  // One step of dt [s] at time t [s]: own map-matched pose and speed, the other car's arc length
  // on its own path and speed as they are now (the driver sees them reaction_time late).
  DriverCommand step(double t, const Frenet& self, double v, double other_s, double other_v, double dt);

  bool yielding() const noexcept { return yielding_; }
  bool committed() const noexcept { return committed_; }
  double offset_target() const noexcept { return offset_; }
  double speed_reference() const noexcept { return v_ref_; }
  // Centre arc length where it stops when it yields [m].
  double stop_s() const noexcept;

 private:
  struct Seen {
    double t = -1e9, s = 0.0, v = 0.0;
  };
  Seen perceived(double t) const noexcept;
  void decide(const Frenet& self, double v, const Seen& other) noexcept;
  double curve_speed_limit(double s) const noexcept;

  HumanParams p_;
  const gnep::ReferencePath* path_ = nullptr;
  gnep::Vehicle self_, other_;
  ConflictIntervals zone_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  static constexpr int kHistory = 256;  // 5.1 s of 0.02 s steps
  std::array<Seen, kHistory> history_{};
  int head_ = 0, count_ = 0;
  double offset_ = 0.0, accel_noise_ = 0.0, v_ref_ = 0.0;
  bool yielding_ = false, committed_ = false;
};

}  // namespace gnep_sim
