// Inline bodies of the hot-path geometry in ellipse.hpp (included from there only).
#pragma once

#include <algorithm>
#include <cmath>

namespace gnep {

inline double contact_scale(double rx, double ry, const EllipseShape& A, const EllipseShape& B) noexcept {
  const double r2 = rx * rx + ry * ry;
  if (!(r2 > 0.0)) return 0.0;  // coincident centres: overlap at any scale
  // r^T adj(M) r is linear in M for 2x2 matrices; det((1-l)A + lB) is quadratic in l.
  const double pA = A.m22 * rx * rx - 2.0 * A.m12 * rx * ry + A.m11 * ry * ry;
  const double pB = B.m22 * rx * rx - 2.0 * B.m12 * rx * ry + B.m11 * ry * ry;
  const double c = A.m11 * B.m22 + A.m22 * B.m11 - 2.0 * A.m12 * B.m12;
  const double dp = pB - pA, dd2 = 2.0 * (A.det + B.det - c);
  // Start from the circle solution lambda = rA / (rA + rB) with radii along r.
  const double qa = A.m11 * rx * rx + 2.0 * A.m12 * rx * ry + A.m22 * ry * ry;
  const double qb = B.m11 * rx * rx + 2.0 * B.m12 * rx * ry + B.m22 * ry * ry;
  const double ra = std::sqrt(qa), rb = std::sqrt(qb);
  double l = ra / (ra + rb);
  double lo = 0.0, hi = 1.0;
  // Safeguarded Newton on g(l) = d/dl ln F(l), which decreases from +inf to -inf on (0, 1).
  for (int it = 0; it < 24; ++it) {
    const double m = 1.0 - l;
    const double p = m * pA + l * pB;
    const double d = m * m * A.det + l * l * B.det + l * m * c;
    const double dd = -2.0 * m * A.det + 2.0 * l * B.det + (1.0 - 2.0 * l) * c;
    const double ip = 1.0 / p, id = 1.0 / d;
    const double g = 1.0 / l - 1.0 / m + dp * ip - dd * id;
    if (g > 0.0) lo = l; else hi = l;
    const double gp = -1.0 / (l * l) - 1.0 / (m * m) - dp * dp * ip * ip - dd2 * id + dd * dd * id * id;
    double next = l - g / gp;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - l) < 1e-13) { l = next; break; }
    l = next;
  }
  const double m = 1.0 - l;
  const double F = l * m * (m * pA + l * pB) / (m * m * A.det + l * l * B.det + l * m * c);
  return std::sqrt(std::max(F, 0.0));
}

inline double box_separation(double ax, double ay, double ac, double as, double ahl, double ahw,
                             double bx, double by, double bc, double bs, double bhl, double bhw) noexcept {
  const double rx = bx - ax, ry = by - ay;
  // Relative rotation terms |u_A . u_B| etc. for the projection radii.
  const double cc = std::fabs(ac * bc + as * bs);  // |cos(yawA - yawB)|
  const double ss = std::fabs(as * bc - ac * bs);  // |sin(yawA - yawB)|
  // Axes of A: u_A = (ac, as), v_A = (-as, ac).
  const double g1 = std::fabs(rx * ac + ry * as) - ahl - (bhl * cc + bhw * ss);
  const double g2 = std::fabs(-rx * as + ry * ac) - ahw - (bhl * ss + bhw * cc);
  // Axes of B.
  const double g3 = std::fabs(rx * bc + ry * bs) - bhl - (ahl * cc + ahw * ss);
  const double g4 = std::fabs(-rx * bs + ry * bc) - bhw - (ahl * ss + ahw * cc);
  return std::max(std::max(g1, g2), std::max(g3, g4));
}

}  // namespace gnep
