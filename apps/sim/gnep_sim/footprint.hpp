// The footprint check of simulated cars, with the library's FCL box verifier (gnep::fcl_boxes, as
// fcl_verify_pair): of two cars, and of every pair of N; the one checker of gnep-sim and gnep-sim-car.
#pragma once

#include "gnep_sim/kinematic_car.hpp"

#include <gnep/model/vehicle.hpp>
#include <gnep/verify/fcl_check.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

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

// The footprints of every pair of N cars (car i: vehicles[i], states[i]).
class PairChecker {
 public:
  explicit PairChecker(const std::vector<gnep::Vehicle>& vehicles) {
    const int n = static_cast<int>(vehicles.size());
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        pairs_.push_back({i, j, FootprintChecker(vehicles[static_cast<std::size_t>(i)], vehicles[static_cast<std::size_t>(j)])});
  }
  // Every pair at these states; on_collision(i, j) (i < j) for each pair whose footprints overlap.
  // Returns the smallest footprint distance of any pair [m] (0 when some collide).
  template <class OnCollision>
  double step(const CarState* states, OnCollision&& on_collision) const {
    double best = 1e9;
    for (const Pair& p : pairs_) {
      bool collide = false;
      best = std::min(best, p.checker.distance(states[p.i], states[p.j], &collide));
      if (collide) on_collision(p.i, p.j);
    }
    return best;
  }
  // Smallest footprint distance of car 0 (Ego) to another car [m].
  double ego_clearance(const CarState* states) const {
    double best = 1e9;
    for (const Pair& p : pairs_) {
      if (p.i != 0) continue;
      bool collide = false;
      best = std::min(best, p.checker.distance(states[0], states[p.j], &collide));
    }
    return best;
  }

 private:
  struct Pair {
    int i, j;
    FootprintChecker checker;
  };
  std::vector<Pair> pairs_;
};

}  // namespace gnep_sim
