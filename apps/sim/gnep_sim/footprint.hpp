// The footprint check of two simulated cars, with the library's FCL box verifier
// (gnep::fcl_boxes, as fcl_verify_pair): the one checker of gnep-sim and gnep-sim-car.
#pragma once

#include "gnep_sim/kinematic_car.hpp"

#include <gnep/model/vehicle.hpp>
#include <gnep/verify/fcl_check.hpp>

#include <cmath>

namespace gnep_sim {

class FootprintChecker {
 public:
  static constexpr double kExactDistanceRange = 12.0;  // centre distance below which FCL measures [m]

  FootprintChecker(const gnep::Vehicle& a, const gnep::Vehicle& b)
      : va_(a), vb_(b), reach_(a.half_diagonal() + b.half_diagonal()) {}

  // Footprint distance [m] of the two cars, 0 when they collide (*collide set). Beyond
  // kExactDistanceRange between centres: the lower bound centre distance - both half diagonals.
  double distance(const CarState& ca, const CarState& cb, bool* collide) const {
    const double centre = std::hypot(cb.x - ca.x, cb.y - ca.y);
    *collide = false;
    if (centre > kExactDistanceRange) return centre - reach_;  // lower bound, far from the minimum
    const gnep::FclBoxResult r = gnep::fcl_boxes({ca.x, ca.y, ca.yaw, 0.5 * va_.length, 0.5 * va_.width},
                                                 {cb.x, cb.y, cb.yaw, 0.5 * vb_.length, 0.5 * vb_.width});
    *collide = r.collide;
    return r.collide ? 0.0 : r.distance;
  }

 private:
  gnep::Vehicle va_, vb_;
  double reach_;  // sum of half diagonals [m]
};

}  // namespace gnep_sim
