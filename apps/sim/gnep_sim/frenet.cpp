#include "gnep_sim/frenet.hpp"

#include <algorithm>
#include <cmath>

namespace gnep_sim {

Frenet project_local(const gnep::ReferencePath& path, double x, double y, double yaw, double s_hint) noexcept {
  double s = s_hint;
  // Newton steps on the tangent: converges in 2-3 steps when the offset is small vs the radius.
  for (int it = 0; it < 6; ++it) {
    const gnep::PathPoint p = path.at(s);
    const double c = std::cos(p.yaw), sn = std::sin(p.yaw);
    const double ex = x - p.x, ey = y - p.y;
    const double along = ex * c + ey * sn, lat = -ex * sn + ey * c;
    const double denom = 1.0 - p.kappa * lat;
    const double step = along / (denom > 0.2 ? denom : 0.2);
    s += step;
    if (std::fabs(step) < 1e-6) break;
  }
  const gnep::PathPoint p = path.at(s);
  Frenet f;
  f.s = s;
  f.d = -(x - p.x) * std::sin(p.yaw) + (y - p.y) * std::cos(p.yaw);
  f.yaw_err = gnep::wrap_angle(yaw - p.yaw);
  return f;
}

double curve_speed_limit(const gnep::ReferencePath& path, double s, double v_cap, double lat_accel,
                         double decel) noexcept {
  constexpr double kPreview = 40.0, kPreviewStep = 0.5;  // [m]
  double v = v_cap;
  for (double ds = 0.0; ds <= kPreview; ds += kPreviewStep) {
    const double k = std::fabs(path.at(s + ds).kappa);
    if (k < 1e-6) continue;
    const double vc = std::sqrt(lat_accel / k);
    v = std::min(v, std::sqrt(vc * vc + 2.0 * decel * ds));
  }
  return v;
}

}  // namespace gnep_sim
