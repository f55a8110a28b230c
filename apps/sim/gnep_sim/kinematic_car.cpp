#include "gnep_sim/kinematic_car.hpp"

#include <algorithm>
#include <cmath>

namespace gnep_sim {

void KinematicCar::reset(const gnep::ReferencePath& path, double s, double d, double v) {
  const gnep::PathPoint p = path.at(s);
  st_ = CarState{};
  const gnep::Vec2 w = path.point(s, d);
  st_.x = w.x();
  st_.y = w.y();
  st_.yaw = p.yaw;
  st_.v = std::max(v, 0.0);
  st_.steer = std::atan(car_.wheelbase * p.kappa);
}

double KinematicCar::curvature() const noexcept { return std::tan(st_.steer) / car_.wheelbase; }

void KinematicCar::step(double accel_cmd, double kappa_cmd, double dt) noexcept {
  const gnep::VehicleLimits& lim = car_.limits;
  const double a_cmd = std::clamp(accel_cmd, -lim.d_max, lim.a_max);
  const double a_prev = st_.a;
  // First-order lag, exact discretisation.
  const double alpha = 1.0 - std::exp(-dt / act_.accel_lag);
  double a = a_prev + alpha * (a_cmd - a_prev);
  // Steering: rate-limited move towards the commanded wheel angle.
  const double steer_cmd = std::clamp(std::atan(car_.wheelbase * kappa_cmd), -act_.steer_max, act_.steer_max);
  const double max_move = act_.steer_rate_max * dt;
  const double steer = st_.steer + std::clamp(steer_cmd - st_.steer, -max_move, max_move);
  // Speed: no reversing, no more than v_max.
  double v = st_.v + a * dt;
  if (v < 0.0) {
    v = 0.0;
    a = std::max(a, -st_.v / dt);
  }
  if (v > lim.v_max) v = lim.v_max;
  // Midpoint integration of the pose.
  const double v_mid = 0.5 * (st_.v + v);
  const double kap = 0.5 * (std::tan(st_.steer) + std::tan(steer)) / car_.wheelbase;
  const double yaw_mid = st_.yaw + 0.5 * v_mid * kap * dt;
  st_.x += v_mid * std::cos(yaw_mid) * dt;
  st_.y += v_mid * std::sin(yaw_mid) * dt;
  st_.yaw += v_mid * kap * dt;
  st_.jerk = (a - a_prev) / dt;
  st_.a = v == 0.0 && a_cmd <= 0.0 ? 0.0 : a;
  st_.v = v;
  st_.steer = steer;
}

double tracking_curvature(const gnep::PathPoint& ref, const Frenet& at, double d_target, double d_target_slope,
                          double length) noexcept {
  const double L = std::max(length, 1.0);
  const double k1 = 1.0 / (L * L), k2 = 2.0 / L;
  const double e_d = at.d - d_target;
  const double e_yaw = gnep::wrap_angle(at.yaw_err - std::atan(d_target_slope));
  // Curvature of the offset curve d_t: kappa / (1 - kappa d) to first order.
  const double denom = std::max(1.0 - ref.kappa * d_target, 0.2);
  return ref.kappa / denom - k1 * e_d - k2 * e_yaw;
}

}  // namespace gnep_sim
