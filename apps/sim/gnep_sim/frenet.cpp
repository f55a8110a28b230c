#include "gnep_sim/frenet.hpp"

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

void frenet_to_world(const gnep::ReferencePath& path, double s, double d, double* x, double* y) noexcept {
  const gnep::PathPoint p = path.at(s);
  *x = p.x - d * std::sin(p.yaw);
  *y = p.y + d * std::cos(p.yaw);
}

}  // namespace gnep_sim
