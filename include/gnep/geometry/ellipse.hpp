// Planar ellipses for the adaptive safety zones: the analytic overlap metric used on the solver's
// hot path (Perram-Wertheim contact scale) and an exact signed distance for verification.
#pragma once

#include "gnep/common.hpp"

namespace gnep {

// An ellipse with centre (x, y) [m], heading yaw [rad] and semi-axes a (along yaw) and b [m].
struct Ellipse {
  double x = 0.0, y = 0.0, yaw = 0.0, a = 1.0, b = 1.0;
};

// Shape matrix M = R diag(a^2, b^2) R^T of an ellipse {p : (p-c)^T M^-1 (p-c) <= 1}, stored as
// its three distinct entries; det = a^2 b^2. Precomputed per trajectory sample.
struct EllipseShape {
  double m11 = 1.0, m12 = 0.0, m22 = 1.0, det = 1.0;
};

inline EllipseShape shape_of_cs(double c, double s, double a, double b) noexcept {  // c, s: cos, sin of yaw
  const double a2 = a * a, b2 = b * b;
  return {a2 * c * c + b2 * s * s, (a2 - b2) * c * s, a2 * s * s + b2 * c * c, a2 * b2};
}
inline EllipseShape shape_of(double yaw, double a, double b) noexcept {
  return shape_of_cs(std::cos(yaw), std::sin(yaw), a, b);
}
inline EllipseShape shape_of(const Ellipse& e) noexcept { return shape_of(e.yaw, e.a, e.b); }

// Perram-Wertheim contact scale mu >= 0 of two ellipses with centre offset (rx, ry) = cB - cA:
// mu^2 = max over lambda in [0,1] of lambda (1-lambda) r^T [(1-lambda) A + lambda B]^-1 r.
// Both ellipses scaled about their centres by mu just touch: mu < 1 overlap, mu > 1 clearance.
// Scalar, branch-light, no allocation; about 20-40 ns.
inline double contact_scale(double rx, double ry, const EllipseShape& A, const EllipseShape& B) noexcept;
double contact_scale(const Ellipse& A, const Ellipse& B) noexcept;
// The same, but returns early with a lower bound (>= mu_skip) of mu when mu >= mu_skip for sure.
inline double contact_scale_if_below(double rx, double ry, const EllipseShape& A, const EllipseShape& B,
                                     double mu_skip) noexcept;

inline bool overlaps(const Ellipse& A, const Ellipse& B) noexcept { return contact_scale(A, B) < 1.0; }

// Euclidean signed distance [m]: the gap between the ellipses when apart, minus the penetration
// depth (minimum translation distance) when they overlap. Computed as the maximum over unit
// directions u of u.r - h_A(u) - h_B(-u) (support functions), which is exact for convex sets;
// grid + golden-section refinement to about 1e-9 m. About 2 us; for verification and reports.
double signed_distance(const Ellipse& A, const Ellipse& B) noexcept;

// Bounds on the Euclidean gap d of two disjoint ellipses from their contact scale mu > 1:
// (mu-1)(bA+bB) <= d <= (mu-1)(aA+aB), with a the larger and b the smaller semi-axis.
struct GapBounds {
  double lower = 0.0, upper = 0.0;
};
GapBounds gap_bounds_from_scale(double mu, const Ellipse& A, const Ellipse& B) noexcept;

// Oriented rectangle (vehicle footprint): centre, heading, half length along yaw, half width.
struct OrientedBox {
  double x = 0.0, y = 0.0, yaw = 0.0, half_length = 1.0, half_width = 0.5;
};

// Separating-axis gap [m] of two oriented boxes: the largest gap over the four face normals.
// > 0: apart (a lower bound of the distance); <= 0: overlapping (minus the smallest overlap).
double box_separation(const OrientedBox& A, const OrientedBox& B) noexcept;
// Same, with the boxes' heading cosines and sines given (hot path).
inline double box_separation(double ax, double ay, double ac, double as, double ahl, double ahw,
                             double bx, double by, double bc, double bs, double bhl, double bhw) noexcept;

}  // namespace gnep

#include "gnep/geometry/ellipse_inl.hpp"

