#include "gnep/geometry/reference_path.hpp"

#include <algorithm>
#include <cmath>

namespace gnep {

ReferencePath ReferencePath::from_samples(const std::vector<double>& s, const std::vector<PathPoint>& pts,
                                          double ds) {
  ReferencePath path;
  path.ds_ = ds;
  path.length_ = s.back();
  const auto n = static_cast<std::size_t>(std::floor(path.length_ / ds)) + 1;
  path.x_.resize(n);
  path.y_.resize(n);
  path.yaw_.resize(n);
  path.kappa_.resize(n);
  path.dkappa_.resize(n);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double si = static_cast<double>(i) * ds;
    while (j + 2 < s.size() && s[j + 1] < si) ++j;
    const double span = s[j + 1] - s[j];
    const double w = span > 0.0 ? std::clamp((si - s[j]) / span, 0.0, 1.0) : 0.0;
    const PathPoint& a = pts[j];
    const PathPoint& b = pts[j + 1];
    path.x_[i] = a.x + w * (b.x - a.x);
    path.y_[i] = a.y + w * (b.y - a.y);
    path.yaw_[i] = a.yaw + w * (b.yaw - a.yaw);
    path.kappa_[i] = a.kappa + w * (b.kappa - a.kappa);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i > 0 ? i - 1 : i, hi = i + 1 < n ? i + 1 : i;
    path.dkappa_[i] = hi > lo ? (path.kappa_[hi] - path.kappa_[lo]) / (static_cast<double>(hi - lo) * ds) : 0.0;
  }
  return path;
}

PathPoint ReferencePath::at(double s) const noexcept {
  const std::size_t n = x_.size();
  PathPoint p;
  if (n == 0) return p;
  const double last_s = static_cast<double>(n - 1) * ds_;
  if (s <= 0.0 || s >= last_s || n == 1) {
    const std::size_t i = (s <= 0.0 || n == 1) ? 0 : n - 1;
    const double extra = (s <= 0.0 || n == 1) ? s : s - last_s;
    p.yaw = yaw_[i];
    p.x = x_[i] + extra * std::cos(p.yaw);
    p.y = y_[i] + extra * std::sin(p.yaw);
    p.kappa = 0.0;
    p.dkappa = 0.0;
    if (extra == 0.0) p.kappa = kappa_[i];
    return p;
  }
  const double f = s / ds_;
  const auto i = std::min(static_cast<std::size_t>(f), n - 2);
  const double w = f - static_cast<double>(i);
  p.x = x_[i] + w * (x_[i + 1] - x_[i]);
  p.y = y_[i] + w * (y_[i + 1] - y_[i]);
  p.yaw = yaw_[i] + w * (yaw_[i + 1] - yaw_[i]);
  p.kappa = kappa_[i] + w * (kappa_[i + 1] - kappa_[i]);
  p.dkappa = dkappa_[i] + w * (dkappa_[i + 1] - dkappa_[i]);
  return p;
}

Vec2 ReferencePath::point(double s, double d) const noexcept {
  return at(s).offset(d);
}

ReferencePath::Projection ReferencePath::project(const Vec2& p) const noexcept {
  Projection best;
  const std::size_t n = x_.size();
  if (n == 0) return best;
  double best_d2 = 1e300;
  std::size_t bi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p.x() - x_[i], dy = p.y() - y_[i];
    const double d2 = dx * dx + dy * dy;
    if (d2 < best_d2) { best_d2 = d2; bi = i; }
  }
  // Refine on the tangent line at the nearest sample (also extends past either end).
  const double c = std::cos(yaw_[bi]), s = std::sin(yaw_[bi]);
  const double dx = p.x() - x_[bi], dy = p.y() - y_[bi];
  double along = dx * c + dy * s;
  const bool interior = bi > 0 && bi + 1 < n;
  if (interior) along = std::clamp(along, -ds_, ds_);
  best.s = static_cast<double>(bi) * ds_ + along;
  const PathPoint q = at(best.s);
  const double ex = p.x() - q.x, ey = p.y() - q.y;
  best.lateral = -ex * std::sin(q.yaw) + ey * std::cos(q.yaw);
  best.distance = std::hypot(ex, ey);
  return best;
}

}  // namespace gnep
