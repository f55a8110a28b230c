#include "gnep/planner/drivability.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

const char* to_string(DriveLimit l) noexcept {
  switch (l) {
    case DriveLimit::kNone: return "drivable";
    case DriveLimit::kAccel: return "accel";
    case DriveLimit::kDecel: return "decel";
    case DriveLimit::kLatAccel: return "lat-accel";
    case DriveLimit::kJerkLon: return "jerk-lon";
    case DriveLimit::kJerkLat: return "jerk-lat";
    case DriveLimit::kSteer: return "steer";
    case DriveLimit::kSteerRate: return "steer-rate";
    case DriveLimit::kBadSamples: return "bad-samples";
  }
  return "?";
}

namespace {

// Sample q of a plan (t, v, a, kappa), from published points or a game trajectory.
struct Sample {
  double t, v, a, kappa;
};
struct PointSamples {
  const TrajectoryPoint* p;
  Sample operator[](int q) const noexcept { return {p[q].t, p[q].v, p[q].a, p[q].kappa}; }
};
struct ViewSamples {
  const TrajectoryView* tv;
  Sample operator[](int q) const noexcept { return {tv->t[q], tv->v[q], tv->a[q], tv->kappa[q]}; }
};

template <class Samples>
Drivability check(const Samples& p, int n, const Vehicle& car, double slack) noexcept {
  Drivability d;
  const VehicleLimits& lim = car.limits;
  const double f = 1.0 + std::max(slack, 0.0);
  auto note = [&](DriveLimit what, int q, double value, double bound) {
    if (d.limit == DriveLimit::kNone && std::fabs(value) > bound * f) {
      d.limit = what;
      d.sample = q;
      d.value = value;
      d.bound = bound;
    }
  };
  double a_lat_prev = 0.0, steer_prev = 0.0;
  for (int q = 0; q < n; ++q) {
    const auto x = p[q];
    if (!std::isfinite(x.t) || !std::isfinite(x.v) || !std::isfinite(x.a) || !std::isfinite(x.kappa) ||
        (q > 0 && !(x.t > p[q - 1].t))) {
      if (d.limit == DriveLimit::kNone) {
        d.limit = DriveLimit::kBadSamples;
        d.sample = q;
      }
      return d;
    }
    const double a_lat = x.v * x.v * x.kappa;
    const double steer = std::atan(car.wheelbase * x.kappa);  // road-wheel angle [rad]
    d.a_max = std::max(d.a_max, x.a);
    d.a_min = std::min(d.a_min, x.a);
    d.a_lat = std::max(d.a_lat, std::fabs(a_lat));
    d.steer = std::max(d.steer, std::fabs(steer));
    if (x.a > 0.0) note(DriveLimit::kAccel, q, x.a, lim.a_max);
    else note(DriveLimit::kDecel, q, x.a, lim.d_max);
    note(DriveLimit::kLatAccel, q, a_lat, lim.a_lat_max);
    note(DriveLimit::kSteer, q, steer, lim.steer_max);
    if (q > 0) {
      const double dt = x.t - p[q - 1].t;
      const double j_lon = (x.a - p[q - 1].a) / dt, j_lat = (a_lat - a_lat_prev) / dt;
      const double rate = (steer - steer_prev) / dt;
      d.j_lon = std::max(d.j_lon, std::fabs(j_lon));
      d.j_lat = std::max(d.j_lat, std::fabs(j_lat));
      d.steer_rate = std::max(d.steer_rate, std::fabs(rate));
      note(DriveLimit::kJerkLon, q, j_lon, lim.j_lon_max);
      note(DriveLimit::kJerkLat, q, j_lat, lim.j_lat_max);
      note(DriveLimit::kSteerRate, q, rate, lim.steer_rate_max);
    }
    a_lat_prev = a_lat;
    steer_prev = steer;
  }
  return d;
}

}  // namespace

Drivability check_drivable(const TrajectoryPoint* points, int n, const Vehicle& car, double slack) noexcept {
  return check(PointSamples{points}, n, car, slack);
}

Drivability check_drivable(const TrajectoryView& tv, int n, const Vehicle& car, double slack) noexcept {
  return check(ViewSamples{&tv}, std::min(n, tv.steps), car, slack);
}

}  // namespace gnep
