// Map matching on a reference path: a world pose to arc length s [m] and lateral offset d [m]
// (> 0 left), by a local search around the previous arc length (O(1), no allocation).
#pragma once

#include <gnep/geometry/reference_path.hpp>

namespace gnep_sim {

struct Frenet {
  double s = 0.0;        // arc length of the nearest path point [m]
  double d = 0.0;        // signed lateral offset [m], > 0 left
  double yaw_err = 0.0;  // heading minus path heading, wrapped [rad]
};

// Projects (x, y, yaw) onto `path` starting from the guess s_hint (within a few metres).
Frenet project_local(const gnep::ReferencePath& path, double x, double y, double yaw, double s_hint) noexcept;

// Highest speed [m/s] at arc length s, at most v_cap, from which every curve within the next 40 m
// can be taken at lat_accel [m/s^2] braking at decel [m/s^2] (checked every 0.5 m).
double curve_speed_limit(const gnep::ReferencePath& path, double s, double v_cap, double lat_accel,
                         double decel) noexcept;

}  // namespace gnep_sim
