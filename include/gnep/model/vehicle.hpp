// Vehicle footprint and dynamic limits, and the adaptive safety zone an agent draws around cars.
#pragma once

#include "gnep/common.hpp"

#include <string>

namespace gnep {

struct VehicleLimits {
  double v_max = 13.9;      // speed [m/s]
  double a_max = 2.5;       // longitudinal acceleration [m/s^2]
  double d_max = 4.0;       // longitudinal deceleration, positive [m/s^2]
  double a_lat_max = 3.0;   // lateral acceleration [m/s^2]
  double j_lon_max = 2.5;   // longitudinal jerk [m/s^3] (soft: penalised above it)
  double j_lat_max = 2.5;   // lateral jerk [m/s^3] (soft)
  // Steering of a kinematic single-track model, kappa = tan(delta) / wheelbase (what a published
  // plan must respect, gnep/planner/drivability.hpp). steer_max: the Zoe's kerb-to-kerb turning
  // circle 10.6 m at the outer front wheel (track 1.51 m) puts the rear axle's centre on a 3.87 m
  // radius: delta = atan(2.59 / 3.87) = 0.59 rad.
  double steer_max = 0.59;      // road-wheel angle [rad]
  double steer_rate_max = 0.4;  // road-wheel angle rate [rad/s]
};

struct Vehicle {
  double length = 4.09;     // [m] (Renault Zoe)
  double width = 1.73;      // [m]
  double wheelbase = 2.59;  // [m]
  VehicleLimits limits;
  double half_diagonal() const noexcept { return 0.5 * std::hypot(length, width); }
};

inline Vehicle renault_zoe() { return Vehicle{}; }

// Adaptive elliptical safety zone centred on a vehicle, as one agent perceives every vehicle:
// semi-axes a = L/2 + long_margin + long_headway * v (along the heading), b = W/2 + lat_margin +
// lat_headway * v. A cautious driver uses larger margins and headways.
struct SafetyZone {
  double long_margin = 0.5;   // [m]
  double lat_margin = 0.3;    // [m]
  double long_headway = 0.4;  // [s]
  double lat_headway = 0.05;  // [s]
  double mu_cut = 1.6;        // contact scale beyond which the proximity cost is zero (> 1)
  bool operator==(const SafetyZone& o) const noexcept {
    return long_margin == o.long_margin && lat_margin == o.lat_margin && long_headway == o.long_headway &&
           lat_headway == o.lat_headway && mu_cut == o.mu_cut;
  }
  double semi_long(const Vehicle& car, double v) const noexcept { return 0.5 * car.length + long_margin + long_headway * v; }
  double semi_lat(const Vehicle& car, double v) const noexcept { return 0.5 * car.width + lat_margin + lat_headway * v; }
};

// Validation at setup; `field` prefixes the messages (e.g. "agents[0].vehicle").
Error validate(const Vehicle& v, const std::string& field);
Error validate(const SafetyZone& z, const std::string& field);

}  // namespace gnep
