// Inline bodies of the hot-path geometry in ellipse.hpp (included from there only).
#pragma once

#include <algorithm>
#include <cmath>

namespace gnep {

inline double contact_scale_if_below(double rx, double ry, const EllipseShape& A, const EllipseShape& B,
                                     double mu_skip) noexcept {
  const double r2 = rx * rx + ry * ry;
  if (!(r2 > 0.0)) return 0.0;  // coincident centres: overlap at any scale
  // Support radii along r: the axis r separates the scaled ellipses unless
  // mu (h_A(r) + h_B(r)) >= |r|, so mu >= |r|^2 / (sqrt(qa) + sqrt(qb)) (cheap lower bound).
  const double qa = A.m11 * rx * rx + 2.0 * A.m12 * rx * ry + A.m22 * ry * ry;
  const double qb = B.m11 * rx * rx + 2.0 * B.m12 * rx * ry + B.m22 * ry * ry;
  const double ra = std::sqrt(qa), rb = std::sqrt(qb);
  const double mu_lower = r2 / (ra + rb);
  if (mu_lower >= mu_skip) return mu_lower;
  // r^T adj(M) r is linear in M for 2x2 matrices; det((1-l)A + lB) is quadratic in l.
  const double pA = A.m22 * rx * rx - 2.0 * A.m12 * rx * ry + A.m11 * ry * ry;
  const double pB = B.m22 * rx * rx - 2.0 * B.m12 * rx * ry + B.m11 * ry * ry;
  const double c = A.m11 * B.m22 + A.m22 * B.m11 - 2.0 * A.m12 * B.m12;
  const double dp = pB - pA;
  // F = N / D with N = l(1-l)(pA + dp l) = n1 l + n2 l^2 + n3 l^3, D = d0 + d1 l + d2 l^2.
  // dF/dl has the sign of the quartic H = N'D - ND', H(0) = pA detA > 0 > H(1) = -pB detB,
  // with one root in (0,1): safeguarded Newton on H, one division per iteration.
  const double n1 = pA, n2 = dp - pA, n3 = -dp;
  const double d0 = A.det, d1 = c - 2.0 * A.det, d2 = A.det + B.det - c;
  const double h0 = n1 * d0, h1 = 2.0 * n2 * d0, h2 = 3.0 * n3 * d0 + n2 * d1 - n1 * d2, h3 = 2.0 * n3 * d1,
               h4 = n3 * d2;
  double l = ra / (ra + rb);  // the circle solution, with radii along r
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 40; ++it) {
    const double h = (((h4 * l + h3) * l + h2) * l + h1) * l + h0;
    const double hp = ((4.0 * h4 * l + 3.0 * h3) * l + 2.0 * h2) * l + h1;
    if (h > 0.0) lo = l; else hi = l;
    double next = l - h / hp;
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
    const bool done = std::fabs(next - l) < 1e-8 || hi - lo < 1e-10;  // F is flat at its maximum
    l = next;
    if (done) break;
  }
  const double F = l * (1.0 - l) * (pA + dp * l) / (d0 + (d1 + d2 * l) * l);
  return std::sqrt(std::max(F, 0.0));
}

inline double contact_scale(double rx, double ry, const EllipseShape& A, const EllipseShape& B) noexcept {
  return contact_scale_if_below(rx, ry, A, B, 1e300);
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
