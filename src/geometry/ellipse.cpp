#include "gnep/geometry/ellipse.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

double contact_scale(const Ellipse& A, const Ellipse& B) noexcept {
  return contact_scale(B.x - A.x, B.y - A.y, shape_of(A), shape_of(B));
}

namespace {

constexpr double kPi = 3.141592653589793;

// f(theta) = u.r - h_A(u) - h_B(-u) for u = (cos theta, sin theta); h(u) = sqrt(u^T M u).
struct SupportGap {
  double rx, ry;
  EllipseShape A, B;
  double operator()(double t) const noexcept {
    const double c = std::cos(t), s = std::sin(t);
    const double qa = A.m11 * c * c + 2.0 * A.m12 * c * s + A.m22 * s * s;
    const double qb = B.m11 * c * c + 2.0 * B.m12 * c * s + B.m22 * s * s;
    return c * rx + s * ry - std::sqrt(std::max(qa, 0.0)) - std::sqrt(std::max(qb, 0.0));
  }
};

double golden_max(const SupportGap& f, double lo, double hi) noexcept {
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 80 && hi - lo > 1e-12; ++it) {
    if (f1 < f2) {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + kInvPhi * (hi - lo); f2 = f(x2);
    } else {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - kInvPhi * (hi - lo); f1 = f(x1);
    }
  }
  return std::max(f1, f2);
}

}  // namespace

double signed_distance(const Ellipse& A, const Ellipse& B) noexcept {
  const SupportGap f{B.x - A.x, B.y - A.y, shape_of(A), shape_of(B)};
  constexpr int kGrid = 96;
  constexpr double kStep = 2.0 * kPi / kGrid;
  double vals[kGrid];
  for (int i = 0; i < kGrid; ++i) vals[i] = f(i * kStep);
  // Refine every local maximum of the grid (at most a few): exact for apart ellipses, where f is
  // unimodal, and robust for overlapping ones, where the depth can have several local optima.
  double best = -1e300;
  for (int i = 0; i < kGrid; ++i) {
    const double prev = vals[(i + kGrid - 1) % kGrid], next = vals[(i + 1) % kGrid];
    if (vals[i] >= prev && vals[i] >= next) {
      best = std::max(best, golden_max(f, (i - 1) * kStep, (i + 1) * kStep));
    }
  }
  return best;
}

GapBounds gap_bounds_from_scale(double mu, const Ellipse& A, const Ellipse& B) noexcept {
  const double k = std::max(mu - 1.0, 0.0);
  return {k * (std::min(A.a, A.b) + std::min(B.a, B.b)), k * (std::max(A.a, A.b) + std::max(B.a, B.b))};
}

double box_separation(const OrientedBox& A, const OrientedBox& B) noexcept {
  return box_separation(A.x, A.y, std::cos(A.yaw), std::sin(A.yaw), A.half_length, A.half_width, B.x, B.y,
                        std::cos(B.yaw), std::sin(B.yaw), B.half_length, B.half_width);
}

}  // namespace gnep
