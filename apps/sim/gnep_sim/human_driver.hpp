// The human driver of Opp (see HumanParams): not the planner's prediction of Opp but an
// independent behaviour model with its own perception delay and seeded randomness.
#pragma once

#include "gnep_sim/conflict.hpp"
#include "gnep_sim/frenet.hpp"
#include "gnep_sim/kinematic_car.hpp"
#include "gnep_sim/scenario.hpp"

#include <gnep/model/vehicle.hpp>

#include <array>
#include <cstdint>
#include <random>

namespace gnep_sim {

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
