// A reference path: the lane centre line of one manoeuvre, resampled at uniform arc length.
#pragma once

#include "gnep/common.hpp"

#include <vector>

namespace gnep {

struct PathPoint {
  double x = 0.0, y = 0.0;  // [m]
  double yaw = 0.0;         // heading [rad], continuous (unwrapped) along the path
  double kappa = 0.0;       // curvature [1/m], > 0 turning left
  double dkappa = 0.0;      // d kappa / ds [1/m^2]
  // The world position at lateral offset d [m] (> 0 left) from this point: the one Frenet -> world.
  Vec2 offset(double d) const noexcept { return offset(d, std::sin(yaw), std::cos(yaw)); }
  // The same with sin and cos of yaw already at hand.
  Vec2 offset(double d, double sin_yaw, double cos_yaw) const noexcept { return Vec2(x - d * sin_yaw, y + d * cos_yaw); }
};

// Arc-length table with constant spacing ds; queries are O(1) and never allocate. Beyond either
// end the path continues as a straight line along the end heading.
class ReferencePath {
 public:
  ReferencePath() = default;

  // Builds the path from dense samples (x, y, yaw, kappa at increasing arc length s, s[0] = 0).
  static ReferencePath from_samples(const std::vector<double>& s, const std::vector<PathPoint>& pts, double ds);

  double length() const noexcept { return length_; }
  double ds() const noexcept { return ds_; }
  bool empty() const noexcept { return x_.empty(); }
  PathPoint at(double s) const noexcept;
  // World position [m] of arc length s [m] and lateral offset d [m] (> 0 left of the path): the
  // one Frenet -> world conversion (beyond either end, along the straight continuation).
  Vec2 point(double s, double d) const noexcept;

  // Nearest arc length to p and the signed lateral offset [m] (> 0 left of the path).
  struct Projection {
    double s = 0.0, lateral = 0.0, distance = 0.0;
  };
  Projection project(const Vec2& p) const noexcept;

  // Landmarks set by the builder: where the turn begins and ends, and the point nearest to the
  // intersection centre [m of arc length].
  double turn_begin_s = 0.0, turn_end_s = 0.0, center_s = 0.0;

 private:
  std::vector<double> x_, y_, yaw_, kappa_, dkappa_;
  double ds_ = 0.1, length_ = 0.0;
};

}  // namespace gnep
