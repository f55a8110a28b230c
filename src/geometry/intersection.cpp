#include "gnep/geometry/intersection.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace gnep {

namespace {

constexpr double kPi = 3.141592653589793;

Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }
Vec2 left_normal(double a) { return {-std::sin(a), std::cos(a)}; }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Septic Hermite curve with zero second and third derivatives at both ends: P(0)=p0, P'(0)=t0,
// P(1)=p1, P'(1)=t1. Curvature and its slope are therefore zero at both joins with the straight
// segments: heading, curvature and lateral jerk are continuous along the path.
struct TurnCurve {
  Vec2 p0, t0, p1, t1;
  Vec2 pos(double u) const {
    const double u4 = u * u * u * u, u5 = u4 * u, u6 = u5 * u, u7 = u6 * u;
    const double h0 = 1 - 35 * u4 + 84 * u5 - 70 * u6 + 20 * u7;
    return h0 * p0 + (u - 20 * u4 + 45 * u5 - 36 * u6 + 10 * u7) * t0 + (-15 * u4 + 39 * u5 - 34 * u6 + 10 * u7) * t1 +
           (1 - h0) * p1;
  }
  Vec2 d1(double u) const {
    const double u3 = u * u * u, u4 = u3 * u, u5 = u4 * u, u6 = u5 * u;
    const double h0 = -140 * u3 + 420 * u4 - 420 * u5 + 140 * u6;
    return h0 * (p0 - p1) + (1 - 80 * u3 + 225 * u4 - 216 * u5 + 70 * u6) * t0 +
           (-60 * u3 + 195 * u4 - 204 * u5 + 70 * u6) * t1;
  }
  Vec2 d2(double u) const {
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    const double h0 = -420 * u2 + 1680 * u3 - 2100 * u4 + 840 * u5;
    return h0 * (p0 - p1) + (-240 * u2 + 900 * u3 - 1080 * u4 + 420 * u5) * t0 +
           (-180 * u2 + 780 * u3 - 1020 * u4 + 420 * u5) * t1;
  }
  double kappa(double u) const {
    const Vec2 a = d1(u), b = d2(u);
    const double n = a.norm();
    return cross(a, b) / (n * n * n);
  }
};

double max_abs_kappa(const TurnCurve& q) {
  double m = 0.0;
  for (int i = 0; i <= 200; ++i) m = std::max(m, std::fabs(q.kappa(i / 200.0)));
  return m;
}

// A clothoid-arc-clothoid turn in its own frame (start at the origin, heading 0): the signed
// curvature ramps linearly from 0 to kappa over lc [m], stays at kappa over la [m] and ramps back
// to 0 over lc. Curvature is continuous and |dkappa/ds| = |kappa| / lc everywhere on the ramps.
struct ClothoidTurn {
  double kappa = 0.0, lc = 0.0, la = 0.0;
  double length() const { return 2.0 * lc + la; }
  double curvature(double s) const {
    if (s <= 0.0 || s >= length()) return 0.0;
    if (s < lc) return kappa * s / lc;
    if (s <= lc + la) return kappa;
    return kappa * (length() - s) / lc;
  }
  double dcurvature(double s) const {
    if (s <= 0.0 || s >= length()) return 0.0;
    if (s < lc) return kappa / lc;
    if (s <= lc + la) return 0.0;
    return -kappa / lc;
  }
  double heading(double s) const {  // integral of the curvature [rad]
    s = std::clamp(s, 0.0, length());
    if (s < lc) return 0.5 * kappa * s * s / lc;
    if (s <= lc + la) return kappa * (0.5 * lc + (s - lc));
    const double r = length() - s;
    return kappa * (lc + la) - 0.5 * kappa * r * r / lc;
  }
};

// The turn from the incoming lane centre line (direction yaw_in) to the outgoing one (direction
// yaw_out), symmetric about the two lines' intersection I (`corner`), with arc radius r_arc [m]:
// its clothoids are at least half the sweep and long enough that |dkappa/ds| <= rate_max where
// the sweep allows. `apex`: the distance from I to the turn's midpoint [m].
struct TurnPlacement {
  ClothoidTurn turn;
  Vec2 start{0.0, 0.0};  // world position of the clothoid's start [m]
  double apex = 0.0;
};

TurnPlacement place_turn(const Vec2& corner, double yaw_in, double yaw_out, double r_arc, double rate_max) {
  const double theta = wrap_angle(yaw_out - yaw_in);
  ClothoidTurn t;
  const double kappa = 1.0 / r_arc, sweep = std::fabs(theta) * r_arc;  // arc length of a pure arc [m]
  t.lc = std::min(sweep, kappa / rate_max);
  t.la = sweep - t.lc;
  t.kappa = theta > 0.0 ? kappa : -kappa;
  // Midpoint and end of the turn in its own frame (Simpson), then the tangent length back to I.
  constexpr int kSteps = 2000;
  const double h = t.length() / kSteps;
  Vec2 e(0.0, 0.0), mid(0.0, 0.0);
  for (int i = 0; i < kSteps; ++i) {
    const double a = i * h, m = a + 0.5 * h, b = a + h;
    e += (h / 6.0) * (unit(t.heading(a)) + 4.0 * unit(t.heading(m)) + unit(t.heading(b)));
    if (i + 1 == kSteps / 2) mid = e;
  }
  // I on the start's tangent line (the local x axis): e - (e.y / sin theta) (cos theta, sin theta).
  const double tangent_in = e.x() - e.y() * std::cos(theta) / std::sin(theta);
  TurnPlacement p;
  p.turn = t;
  p.start = corner - tangent_in * unit(yaw_in);
  p.apex = (mid - Vec2(tangent_in, 0.0)).norm();
  return p;
}

// The turn whose midpoint is `apex` [m] from the corner I: bisection on the arc radius (the
// midpoint moves away from I as the radius grows).
TurnPlacement place_turn_at_apex(const Vec2& corner, double yaw_in, double yaw_out, double apex, double rate_max) {
  double lo = 0.5, hi = 200.0;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (place_turn(corner, yaw_in, yaw_out, mid, rate_max).apex < apex ? lo : hi) = mid;
  }
  return place_turn(corner, yaw_in, yaw_out, 0.5 * (lo + hi), rate_max);
}

// Intersection of the lines a + t u and b + s w (not parallel).
Vec2 line_intersection(const Vec2& a, const Vec2& u, const Vec2& b, const Vec2& w) {
  return a + (cross(b - a, w) / cross(u, w)) * u;
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

const char* to_string(Manoeuvre m) noexcept {
  switch (m) {
    case Manoeuvre::kLeft: return "left";
    case Manoeuvre::kStraight: return "straight";
    case Manoeuvre::kRight: return "right";
  }
  return "?";
}

Expected<Intersection> Intersection::create(const IntersectionSpec& spec) {
  const double w = spec.lane_width;
  if (!all_finite(w)) return make_error(Errc::kNonFinite, "intersection.lane_width: must be finite");
  if (w <= 0.0) return make_error(Errc::kNonPositive, "intersection.lane_width: must be > 0");
  if (w > 10.0) return make_error(Errc::kOutOfRange, "intersection.lane_width: must be <= 10 m");
  if (!all_finite(spec.path_ds) || spec.path_ds <= 0.0 || spec.path_ds > 1.0)
    return make_error(Errc::kOutOfRange, "intersection.path_ds: must be in (0, 1] m");
  if (!all_finite(spec.turn_curvature_rate) || spec.turn_curvature_rate <= 0.0 || spec.turn_curvature_rate > 10.0)
    return make_error(Errc::kOutOfRange, "intersection.turn_curvature_rate: must be in (0, 10] 1/m^2");
  if (!all_finite(spec.left_turn_past_centre) || std::fabs(spec.left_turn_past_centre) > 0.5 * w)
    return make_error(Errc::kOutOfRange, "intersection.left_turn_past_centre: must be within half a lane width");
  Intersection x;
  x.spec_ = spec;
  for (int k = 0; k < 4; ++k) {
    const ArmSpec& a = spec.arms[k];
    const std::string f = "intersection.arms[" + std::to_string(k) + "]";
    if (!all_finite(a.heading, a.length, a.turn_start)) return make_error(Errc::kNonFinite, f + ": must be finite");
    const double ts = a.turn_start > 0.0 ? a.turn_start : 2.0 * w;
    if (a.turn_start < 0.0) return make_error(Errc::kOutOfRange, f + ".turn_start: must be >= 0");
    if (a.length < ts + 5.0) return make_error(Errc::kOutOfRange, f + ".length: must exceed turn_start by 5 m");
    if (a.length > 1000.0) return make_error(Errc::kOutOfRange, f + ".length: must be <= 1000 m");
    if (!all_finite(a.stop_line)) return make_error(Errc::kNonFinite, f + ".stop_line: must be finite");
    if ((a.stop || a.give_way) && (a.stop_line < ts || a.stop_line >= a.length))  // only a sign's line is used
      return make_error(Errc::kOutOfRange, f + ".stop_line: must be within the straight approach, [turn_start, length)");
    x.turn_start_[k] = ts;
    x.arm_dir_[k] = unit(a.heading);
    x.arm_normal_[k] = left_normal(a.heading);
  }
  // Arms counter-clockwise, each gap between 30 and 180 degrees.
  for (int k = 0; k < 4; ++k) {
    double gap = spec.arms[(k + 1) % 4].heading - spec.arms[k].heading;
    gap = std::fmod(std::fmod(gap, 2 * kPi) + 2 * kPi, 2 * kPi);
    if (gap < kPi / 6.0 || gap > kPi - 1e-6)
      return make_error(Errc::kOutOfRange, "intersection.arms: headings must be counter-clockwise, 30..180 deg apart");
  }
  // Boundary polygon: per arm, its right edge outwards, the arm's end, its left edge inwards to
  // the curb fillet, and the fillet arc to the next arm's right edge.
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    const ArmSpec& a = spec.arms[k];
    const Vec2 uk = unit(a.heading), nk = left_normal(a.heading);
    const Vec2 uj = unit(spec.arms[j].heading), nj = left_normal(spec.arms[j].heading);
    if (x.boundary_.empty()) x.boundary_.push_back(a.length * uk - w * nk);
    x.boundary_.push_back(a.length * uk + w * nk);
    // Corner O where arm k's left edge meets arm j's right edge: rho uk + w nk = rho uj - w nj.
    const Vec2 rhs = -w * nj - w * nk;
    const Vec2 d = uk - uj;
    const double rho_o = std::fabs(d.x()) > std::fabs(d.y()) ? rhs.x() / d.x() : rhs.y() / d.y();
    double gap = std::fmod(std::fmod(spec.arms[j].heading - a.heading, 2 * kPi) + 2 * kPi, 2 * kPi);
    const double ts = std::min(x.turn_start_[k], x.turn_start_[j]);
    const double t = ts - rho_o;
    if (t <= 0.05) return make_error(Errc::kOutOfRange, "intersection.arms: turn_start too small for the road width");
    const double radius = t * std::tan(gap / 2.0);
    const Vec2 t1 = (rho_o + t) * uk + w * nk;
    const Vec2 t2 = (rho_o + t) * uj - w * nj;
    const Vec2 c = t1 + radius * nk;
    const double a0 = std::atan2(t1.y() - c.y(), t1.x() - c.x());
    double a1 = std::atan2(t2.y() - c.y(), t2.x() - c.x());
    // The arc turns clockwise (the fillet bulges into the corner away from the road).
    while (a1 > a0) a1 -= 2 * kPi;
    constexpr int kArc = 24;
    for (int i = 0; i <= kArc; ++i) {
      const double ang = a0 + (a1 - a0) * i / kArc;
      x.boundary_.push_back(c + radius * Vec2(std::cos(ang), std::sin(ang)));
    }
    x.boundary_.push_back(spec.arms[j].length * uj - w * nj);
  }
  x.boundary_.pop_back();  // the first arm's right edge start is already the first vertex
  // Raster of the exact margin around the centre.
  double half = 0.0;
  for (int k = 0; k < 4; ++k) half = std::max(half, x.turn_start_[k]);
  half += 2.0 * w;
  x.raster_half_ = half;
  x.cell_ = 0.1;
  x.raster_n_ = static_cast<int>(std::ceil(2.0 * half / x.cell_)) + 1;
  x.raster_.resize(static_cast<std::size_t>(x.raster_n_) * x.raster_n_);
  for (int iy = 0; iy < x.raster_n_; ++iy)
    for (int ix = 0; ix < x.raster_n_; ++ix)
      x.raster_[static_cast<std::size_t>(iy) * x.raster_n_ + ix] = static_cast<float>(
          x.road_margin_exact(Vec2(-half + ix * x.cell_, -half + iy * x.cell_)));
  return x;
}

int Intersection::exit_arm(const Route& route) const noexcept {
  const double in = spec_.arms[route.from_arm].heading + kPi;  // direction of travel on arrival
  const double target = route.manoeuvre == Manoeuvre::kLeft    ? in + kPi / 2
                        : route.manoeuvre == Manoeuvre::kRight ? in - kPi / 2
                                                               : in;
  int best = -1;
  double best_err = 1e9;
  for (int k = 0; k < 4; ++k) {
    if (k == route.from_arm) continue;
    const double err = std::fabs(wrap_angle(spec_.arms[k].heading - target));
    if (err < best_err) { best_err = err; best = k; }
  }
  return best;
}

Expected<ReferencePath> Intersection::reference_path(const Route& route) const {
  if (route.from_arm < 0 || route.from_arm > 3) return make_error(Errc::kOutOfRange, "route.from_arm: must be 0..3");
  const int to = exit_arm(route);
  const double w = spec_.lane_width;
  const ArmSpec& a = spec_.arms[route.from_arm];
  const ArmSpec& b = spec_.arms[to];
  const Vec2 ua = unit(a.heading), na = left_normal(a.heading);
  const Vec2 ub = unit(b.heading), nb = left_normal(b.heading);
  const double ra = turn_start_[route.from_arm], rb = turn_start_[to];
  const Vec2 start = a.length * ua + 0.5 * w * na;  // incoming lane: right of -ua is +na
  const Vec2 p0 = ra * ua + 0.5 * w * na;
  const Vec2 p1 = rb * ub - 0.5 * w * nb;             // outgoing lane: right of ub is -nb
  const Vec2 end = b.length * ub - 0.5 * w * nb;
  std::vector<double> s;
  std::vector<PathPoint> pts;
  const double yaw_in = a.heading + kPi;
  auto push = [&](const Vec2& p, double yaw, double kappa) {
    if (!pts.empty()) {
      s.push_back(s.back() + std::hypot(p.x() - pts.back().x, p.y() - pts.back().y));
    } else {
      s.push_back(0.0);
    }
    pts.push_back({p.x(), p.y(), yaw, kappa, 0.0});
  };
  auto push_line = [&](const Vec2& from, const Vec2& until, double yaw, bool first) {
    const int n = std::max(2, static_cast<int>((until - from).norm() / 0.05));
    for (int i = first ? 0 : 1; i <= n; ++i) push(from + (until - from) * (static_cast<double>(i) / n), yaw, 0.0);
  };
  const double theta = wrap_angle(b.heading - yaw_in);
  double turn_begin = 0.0, turn_end = 0.0;
  if (route.manoeuvre != Manoeuvre::kStraight && std::fabs(theta) > 10.0 * kPi / 180.0) {
    // Clothoid-arc-clothoid about the lane centre lines' intersection I (see place_turn). A right
    // turn: the arc radius of the circular arc tangent to both centre lines from where both arms'
    // turns may start (turn_start); concentric with the curb fillet on the default map. A left
    // turn: its midpoint left_turn_past_centre further from I than the intersection's centre.
    const Vec2 corner = line_intersection(p0, -ua, p1, ub);
    const double room = std::min((corner - p0).dot(-ua), (p1 - corner).dot(ub));
    const double r_arc = room / std::tan(0.5 * std::fabs(theta));
    if (!(r_arc > 0.5)) return make_error(Errc::kOutOfRange, "intersection.arms: turn_start too small for a turn");
    const TurnPlacement placed =
        route.manoeuvre == Manoeuvre::kRight
            ? place_turn(corner, yaw_in, b.heading, r_arc, spec_.turn_curvature_rate)
            : place_turn_at_apex(corner, yaw_in, b.heading, corner.norm() + spec_.left_turn_past_centre,
                                 spec_.turn_curvature_rate);
    const ClothoidTurn& t = placed.turn;
    const Vec2 c0 = placed.start;
    if ((c0 - start).dot(-ua) < 1.0) return make_error(Errc::kOutOfRange, "intersection.arms: arm too short for its turn");
    push_line(start, c0, yaw_in, true);
    turn_begin = s.back();
    constexpr double kStep = 0.005;  // [m]
    const int n = std::max(8, static_cast<int>(std::ceil(t.length() / kStep)));
    const double h = t.length() / n;
    Vec2 q = c0;
    for (int i = 1; i <= n; ++i) {  // Simpson along the turn's heading
      const double s0 = (i - 1) * h, sm = s0 + 0.5 * h, s1 = s0 + h;
      q += (h / 6.0) * (unit(yaw_in + t.heading(s0)) + 4.0 * unit(yaw_in + t.heading(sm)) + unit(yaw_in + t.heading(s1)));
      push(q, yaw_in + t.heading(s1), t.curvature(s1));
    }
    turn_end = s.back();
    const double yaw_out = yaw_in + t.heading(t.length());
    // The turn ends on the outgoing centre line (by symmetry about the corner).
    if ((end - q).dot(ub) < 1.0) return make_error(Errc::kOutOfRange, "intersection.arms: arm too short for its turn");
    push_line(q, end, yaw_out, false);
  } else {
    // Straight on (or nearly): a septic Hermite curve, tangent scale minimising the peak curvature.
    const double chord = (p1 - p0).norm();
    TurnCurve best_q{p0, -ua * chord, p1, ub * chord};
    double best_k = 1e300;
    for (int i = 0; i <= 30; ++i) {
      const double scale = 0.5 + 0.04 * i;
      const TurnCurve q{p0, -ua * (scale * chord), p1, ub * (scale * chord)};
      const double k = max_abs_kappa(q);
      if (k < best_k) { best_k = k; best_q = q; }
    }
    const double l_in = (p0 - start).norm();
    const int n_in = std::max(2, static_cast<int>(l_in / 0.05));
    for (int i = 0; i < n_in; ++i) push(start + (p0 - start) * (static_cast<double>(i) / n_in), yaw_in, 0.0);
    turn_begin = l_in;
    constexpr int kTurn = 4000;
    double yaw_prev = yaw_in;
    for (int i = 0; i <= kTurn; ++i) {
      const double u = static_cast<double>(i) / kTurn;
      const Vec2 d = best_q.d1(u);
      double yaw = std::atan2(d.y(), d.x());
      yaw = yaw_prev + wrap_angle(yaw - yaw_prev);
      yaw_prev = yaw;
      push(best_q.pos(u), yaw, best_q.kappa(u));
    }
    turn_end = s.back();
    push_line(p1, end, yaw_prev, false);
  }
  ReferencePath path;
  path = ReferencePath::from_samples(s, pts, spec_.path_ds);
  path.turn_begin_s = turn_begin;
  path.turn_end_s = turn_end;
  path.center_s = path.project(Vec2(0.0, 0.0)).s;
  return path;
}

double Intersection::strip_margin(const Vec2& p) const noexcept {
  double best = -1e300;
  const double w = spec_.lane_width;
  for (int k = 0; k < 4; ++k) {
    const double rho = p.dot(arm_dir_[k]), lat = p.dot(arm_normal_[k]);
    // Inside: w - |lat| to the side edges, length - rho to the arm's end.
    const double m = std::min(w - std::fabs(lat), spec_.arms[k].length - rho);
    if (rho >= 0.0) best = std::max(best, m);
  }
  return best;
}

double Intersection::road_margin_exact(const Vec2& p) const noexcept {
  // Point in polygon (even-odd) and distance to the nearest edge.
  bool inside = false;
  double dmin = 1e300;
  const std::size_t n = boundary_.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = boundary_[i];
    const Vec2& b = boundary_[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
    dmin = std::min(dmin, segment_distance(p, a, b));
  }
  return inside ? dmin : -dmin;
}

double Intersection::road_margin(const Vec2& p) const noexcept {
  const double fx = (p.x() + raster_half_) / cell_, fy = (p.y() + raster_half_) / cell_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < raster_n_ - 1 && fy < raster_n_ - 1)) return strip_margin(p);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const double wx = fx - ix, wy = fy - iy;
  const std::size_t i0 = static_cast<std::size_t>(iy) * raster_n_ + ix;
  const double v00 = raster_[i0], v10 = raster_[i0 + 1];
  const double v01 = raster_[i0 + raster_n_], v11 = raster_[i0 + raster_n_ + 1];
  return (1 - wy) * ((1 - wx) * v00 + wx * v10) + wy * ((1 - wx) * v01 + wx * v11);
}

const char* to_string(RightOfWay r) noexcept {
  switch (r) {
    case RightOfWay::kFirst: return "first";
    case RightOfWay::kSecond: return "second";
    case RightOfWay::kNone: break;
  }
  return "none";
}

bool Intersection::has_rules() const noexcept {
  if (spec_.right_before_left) return true;
  for (const ArmSpec& a : spec_.arms)
    if (a.give_way) return true;
  return false;
}

RightOfWay Intersection::right_of_way(const Route& a, const Route& b) const noexcept {
  if (!has_rules() || a.from_arm == b.from_arm) return RightOfWay::kNone;
  const bool a_minor = spec_.arms[static_cast<std::size_t>(a.from_arm)].give_way;
  const bool b_minor = spec_.arms[static_cast<std::size_t>(b.from_arm)].give_way;
  if (a_minor != b_minor) return a_minor ? RightOfWay::kSecond : RightOfWay::kFirst;
  if (spec_.right_before_left) {
    if (b.from_arm == exit_arm(Route{a.from_arm, Manoeuvre::kRight})) return RightOfWay::kSecond;  // b from a's right
    if (a.from_arm == exit_arm(Route{b.from_arm, Manoeuvre::kRight})) return RightOfWay::kFirst;
  }
  if (b.from_arm == exit_arm(Route{a.from_arm, Manoeuvre::kStraight})) {  // oncoming
    const bool a_left = a.manoeuvre == Manoeuvre::kLeft, b_left = b.manoeuvre == Manoeuvre::kLeft;
    if (a_left != b_left) return a_left ? RightOfWay::kSecond : RightOfWay::kFirst;
  }
  return RightOfWay::kNone;
}

ConflictZone Intersection::conflict_zone(const ReferencePath& a, double half_width_a, const ReferencePath& b,
                                         double half_width_b) const {
  ConflictZone z;
  const double step = 0.25, limit = half_width_a + half_width_b;
  const int na = static_cast<int>(a.length() / step) + 1, nb = static_cast<int>(b.length() / step) + 1;
  std::vector<PathPoint> pb(nb);
  for (int j = 0; j < nb; ++j) pb[j] = b.at(j * step);
  double best = 1e300;
  double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
  for (int i = 0; i < na; ++i) {
    const PathPoint pa = a.at(i * step);
    for (int j = 0; j < nb; ++j) {
      const double d = std::hypot(pa.x - pb[j].x, pa.y - pb[j].y);
      if (d < best) {
        best = d;
        z.point = Vec2(0.5 * (pa.x + pb[j].x), 0.5 * (pa.y + pb[j].y));
      }
      if (d < limit) {
        a_lo = std::min(a_lo, i * step); a_hi = std::max(a_hi, i * step);
        b_lo = std::min(b_lo, j * step); b_hi = std::max(b_hi, j * step);
      }
    }
  }
  z.min_distance = best;
  z.exists = a_hi >= a_lo;
  if (z.exists) {
    z.a_enter = a_lo; z.a_exit = a_hi; z.b_enter = b_lo; z.b_exit = b_hi;
  }
  return z;
}

}  // namespace gnep
