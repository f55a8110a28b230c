// A kinematic bicycle (reference point at the vehicle centre) with actuator limits: the
// acceleration follows its command through a first-order lag and is clamped to the vehicle's
// limits; the steering angle is rate- and range-limited. Used for both cars (Ego tracks its
// plan, the human model drives Opp); neither is ever placed onto a trajectory directly.
#pragma once

#include "gnep_sim/frenet.hpp"

#include <gnep/model/vehicle.hpp>

namespace gnep_sim {

struct Actuators {
  double accel_lag = 0.25;       // time constant of the drivetrain / brakes [s]
  double steer_max = 0.6;        // [rad]
  double steer_rate_max = 0.8;   // [rad/s]
};

struct CarState {
  double x = 0.0, y = 0.0, yaw = 0.0;  // centre [m], heading [rad]
  double v = 0.0;                      // speed [m/s], never negative
  double a = 0.0;                      // longitudinal acceleration [m/s^2]
  double steer = 0.0;                  // front wheel angle [rad]
  double jerk = 0.0;                   // da/dt of the last step [m/s^3]
};

class KinematicCar {
 public:
  KinematicCar() = default;
  KinematicCar(const gnep::Vehicle& car, const Actuators& act) : car_(car), act_(act) {}

  // Places the car at (s, d) of `path` with its heading and speed v, at rest in acceleration.
  void reset(const gnep::ReferencePath& path, double s, double d, double v);

  // One step of dt [s] with the commanded acceleration [m/s^2] and path curvature [1/m].
  void step(double accel_cmd, double kappa_cmd, double dt) noexcept;

  const CarState& state() const noexcept { return st_; }
  const gnep::Vehicle& vehicle() const noexcept { return car_; }
  double curvature() const noexcept;        // tan(steer) / wheelbase [1/m]
  double lateral_accel() const noexcept { return st_.v * st_.v * curvature(); }

 private:
  gnep::Vehicle car_;
  Actuators act_;
  CarState st_;
};

// Curvature command that makes the car converge to a target offset curve d_t(s) of the path
// (critically damped in arc length with distance constant `length` [m]): feed-forward of the
// offset curve's curvature plus feedback on lateral and heading errors.
double tracking_curvature(const gnep::PathPoint& ref, const Frenet& at, double d_target, double d_target_slope,
                          double length) noexcept;

}  // namespace gnep_sim
