#include "gnep/model/vehicle.hpp"

namespace gnep {

Error validate(const Vehicle& v, const std::string& f) {
  const VehicleLimits& l = v.limits;
  if (!all_finite(v.length, v.width, v.wheelbase, l.v_max, l.a_max, l.d_max, l.a_lat_max, l.j_lon_max, l.j_lat_max, l.steer_max,
                  l.steer_rate_max))
    return make_error(Errc::kNonFinite, f + ": every size and limit must be finite");
  if (v.length <= 0.0 || v.width <= 0.0 || v.wheelbase <= 0.0)
    return make_error(Errc::kNonPositive, f + ": length, width and wheelbase must be > 0");
  if (v.length > 30.0 || v.width > 5.0 || v.wheelbase > v.length)
    return make_error(Errc::kOutOfRange, f + ": length <= 30 m, width <= 5 m, wheelbase <= length");
  if (l.v_max <= 0.0 || l.a_max <= 0.0 || l.d_max <= 0.0 || l.a_lat_max <= 0.0 || l.j_lon_max <= 0.0 || l.j_lat_max <= 0.0)
    return make_error(Errc::kNonPositive, f + ".limits: every limit must be > 0");
  if (l.steer_max <= 0.0 || l.steer_max > 1.4 || l.steer_rate_max <= 0.0)
    return make_error(Errc::kOutOfRange, f + ".limits: steer_max must be in (0, 1.4] rad, steer_rate_max > 0 rad/s");
  return {};
}

Error validate(const SafetyZone& z, const std::string& f) {
  if (!all_finite(z.long_margin, z.lat_margin, z.long_headway, z.lat_headway, z.mu_cut))
    return make_error(Errc::kNonFinite, f + ": must be finite");
  if (z.long_margin < 0.0 || z.lat_margin < 0.0 || z.long_headway < 0.0 || z.lat_headway < 0.0)
    return make_error(Errc::kOutOfRange, f + ": margins and headways must be >= 0");
  if (z.mu_cut <= 1.0 || z.mu_cut > 10.0) return make_error(Errc::kOutOfRange, f + ".mu_cut: must be in (1, 10]");
  return {};
}

}  // namespace gnep
