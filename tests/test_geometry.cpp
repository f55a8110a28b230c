// Geometry: the analytic ellipse metric against FCL, oriented boxes, reference paths, road area.
#include <gnep/gnep.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

using namespace gnep;

namespace {

constexpr double kPi = 3.141592653589793;

Ellipse random_ellipse(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Ellipse e{(U(rng) - 0.5) * spread, (U(rng) - 0.5) * spread, U(rng) * 2 * kPi, 0.5 + 4.5 * U(rng), 0.0};
  e.b = 0.3 + (e.a - 0.3) * U(rng);
  return e;
}

}  // namespace

TEST_CASE("contact scale and signed distance agree with FCL on 100,000 random ellipse pairs", "[geometry][fcl]") {
  std::mt19937_64 rng(20261213);
  constexpr int kPairs = 100000;
  constexpr double kTangency = 1e-6;  // |mu - 1| below this: verdicts may differ
  int overlaps = 0, disagreements = 0, distances = 0;
  double max_distance_error = 0.0, max_lower_violation = -1e9, max_upper_violation = -1e9;
  for (int n = 0; n < kPairs; ++n) {
    const Ellipse A = random_ellipse(rng, 4.0), B = random_ellipse(rng, 12.0);
    const double mu = contact_scale(A, B);
    REQUIRE(std::isfinite(mu));
    const bool fcl_hit = fcl_collide(A, B);
    overlaps += fcl_hit;
    if ((mu < 1.0) != fcl_hit && std::fabs(mu - 1.0) > kTangency) ++disagreements;
    if (!fcl_hit && mu > 1.0 + kTangency) {
      const double d_fcl = fcl_distance(A, B);
      const double d = signed_distance(A, B);
      max_distance_error = std::max(max_distance_error, std::fabs(d - d_fcl));
      const GapBounds gb = gap_bounds_from_scale(mu, A, B);
      max_lower_violation = std::max(max_lower_violation, gb.lower - d_fcl);
      max_upper_violation = std::max(max_upper_violation, d_fcl - gb.upper);
      ++distances;
    }
  }
  std::printf("FCL agreement: %d pairs, %d overlapping, %d verdict disagreements beyond |mu-1| > %g; "
              "%d distances, max |d - d_fcl| = %.3g m\n",
              kPairs, overlaps, disagreements, kTangency, distances, max_distance_error);
  CHECK(overlaps > kPairs / 5);  // both verdicts are well represented
  CHECK(overlaps < kPairs * 4 / 5);
  CHECK(disagreements == 0);
  CHECK(max_distance_error < 1e-6);
  CHECK(max_lower_violation <= 1e-7);
  CHECK(max_upper_violation <= 1e-7);
}

TEST_CASE("signed distance matches FCL's penetration depth on overlapping pairs", "[geometry][fcl]") {
  std::mt19937_64 rng(7);
  int checked = 0;
  double max_err = 0.0;
  while (checked < 1000) {
    const Ellipse A = random_ellipse(rng, 4.0), B = random_ellipse(rng, 6.0);
    if (contact_scale(A, B) > 0.98) continue;
    const double d = signed_distance(A, B);
    REQUIRE(d < 0.0);
    max_err = std::max(max_err, std::fabs(d - fcl_signed_distance(A, B)));
    ++checked;
  }
  std::printf("FCL penetration: %d pairs, max error %.3g m\n", checked, max_err);
  CHECK(max_err < 1e-4);
}

TEST_CASE("contact scale: circles, symmetry, scaling and the early-exit bound", "[geometry]") {
  // Two circles of radii 1 and 2 at distance 6 touch when scaled by 2.
  CHECK(contact_scale(Ellipse{0, 0, 0, 1, 1}, Ellipse{6, 0, 0.3, 2, 2}) == Approx(2.0).epsilon(1e-9));
  CHECK(contact_scale(Ellipse{0, 0, 0, 1, 1}, Ellipse{0, 0, 0, 2, 2}) == 0.0);
  std::mt19937_64 rng(3);
  for (int n = 0; n < 2000; ++n) {
    const Ellipse A = random_ellipse(rng, 5.0), B = random_ellipse(rng, 10.0);
    const double mu = contact_scale(A, B);
    CHECK(contact_scale(B, A) == Approx(mu).epsilon(1e-9));
    // Scaling both shapes by s divides mu by s.
    const Ellipse As{A.x, A.y, A.yaw, 2 * A.a, 2 * A.b}, Bs{B.x, B.y, B.yaw, 2 * B.a, 2 * B.b};
    CHECK(contact_scale(As, Bs) == Approx(mu / 2).epsilon(1e-8));
    const double lb = contact_scale_if_below(B.x - A.x, B.y - A.y, shape_of(A), shape_of(B), 0.0);
    CHECK(lb <= mu * (1 + 1e-12));
    CHECK(contact_scale_if_below(B.x - A.x, B.y - A.y, shape_of(A), shape_of(B), 1e300) == Approx(mu).epsilon(1e-12));
  }
}

TEST_CASE("box separation agrees with FCL boxes", "[geometry][fcl]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int disagreements = 0, hits = 0;
  double max_lower_bound_violation = -1e9;
  for (int n = 0; n < 20000; ++n) {
    const OrientedBox a{(U(rng) - 0.5) * 4, (U(rng) - 0.5) * 4, U(rng) * 6.3, 0.5 + 2 * U(rng), 0.3 + U(rng)};
    const OrientedBox b{(U(rng) - 0.5) * 10, (U(rng) - 0.5) * 10, U(rng) * 6.3, 0.5 + 2 * U(rng), 0.3 + U(rng)};
    const double sep = box_separation(a, b);
    const FclBoxResult ref = fcl_boxes(a, b);
    if (std::fabs(sep) > 1e-9 && (sep < 0.0) != ref.collide) ++disagreements;
    if (!ref.collide) max_lower_bound_violation = std::max(max_lower_bound_violation, sep - ref.distance);
    hits += ref.collide;
  }
  CHECK(hits > 1000);
  CHECK(disagreements == 0);
  CHECK(max_lower_bound_violation <= 1e-6);  // the separating-axis gap never exceeds the distance
}

TEST_CASE("reference paths are continuous in position, heading and curvature", "[geometry][paths]") {
  for (int layout = 0; layout < 2; ++layout) {
    IntersectionSpec spec;
    if (layout == 1) {  // a skewed track: arms not at right angles
      spec.arms = {{{0.2}, {1.9}, {3.3}, {4.9}}};
      spec.lane_width = 3.5;
    }
    auto x = Intersection::create(spec);
    REQUIRE(x.ok());
    for (int arm = 0; arm < 4; ++arm)
      for (Manoeuvre m : {Manoeuvre::kLeft, Manoeuvre::kStraight, Manoeuvre::kRight}) {
        auto p = x->reference_path({arm, m});
        REQUIRE(p.ok());
        const ReferencePath& path = p.value();
        CAPTURE(layout, arm, to_string(m));
        CHECK(path.length() > 100.0);
        CHECK(x->exit_arm({arm, m}) != arm);
        double max_kappa = 0.0;
        PathPoint prev = path.at(0.0);
        const double ds = 0.05;
        for (double s = ds; s <= path.length(); s += ds) {
          const PathPoint q = path.at(s);
          REQUIRE(std::hypot(q.x - prev.x, q.y - prev.y) == Approx(ds).margin(2e-3));  // unit speed
          REQUIRE(std::fabs(q.yaw - prev.yaw) < 0.02);                                 // no heading jump
          REQUIRE(std::fabs(q.kappa - prev.kappa) < 0.02);  // no curvature jump (|dkappa/ds| < 0.4 /m^2)
          // Heading agrees with the direction of travel.
          const double dir = std::atan2(q.y - prev.y, q.x - prev.x);
          REQUIRE(std::fabs(wrap_angle(dir - 0.5 * (q.yaw + prev.yaw))) < 5e-3);
          max_kappa = std::max(max_kappa, std::fabs(q.kappa));
          prev = q;
        }
        CHECK(max_kappa < 0.35);  // bounded curvature (radius > 2.9 m)
        // Curvature is zero at both joins with the straight segments.
        CHECK(std::fabs(path.at(path.turn_begin_s).kappa) < 5e-3);
        CHECK(std::fabs(path.at(path.turn_end_s).kappa) < 5e-3);
        // The whole lane centre is on the road, away from the curbs.
        for (double s = 1.0; s <= path.length() - 1.0; s += 0.5) {
          const PathPoint q = path.at(s);
          REQUIRE(x->road_margin(Vec2(q.x, q.y)) > 0.9);
        }
        // Map matching recovers arc length and lateral offset.
        const auto pr = path.project(path.point(37.0, 0.4));
        CHECK(pr.s == Approx(37.0).margin(0.02));
        CHECK(pr.lateral == Approx(0.4).margin(0.01));
      }
  }
}

TEST_CASE("turns: continuous curvature, bounded curvature rate, ending on the exit lane's centre line",
          "[geometry][paths]") {
  for (int layout = 0; layout < 2; ++layout) {
    IntersectionSpec spec;
    if (layout == 1) {  // skewed, wider lanes, a tighter curvature-rate bound
      spec.arms = {{{0.2}, {1.9}, {3.3}, {4.9}}};
      spec.lane_width = 3.5;
      spec.turn_curvature_rate = 0.03;
    }
    auto x = Intersection::create(spec);
    REQUIRE(x.ok());
    for (int arm = 0; arm < 4; ++arm)
      for (Manoeuvre m : {Manoeuvre::kLeft, Manoeuvre::kStraight, Manoeuvre::kRight}) {
        auto p = x->reference_path({arm, m});
        REQUIRE(p.ok());
        const ReferencePath& path = p.value();
        CAPTURE(layout, arm, to_string(m));
        const double ds = spec.path_ds;
        double max_rate = 0.0, max_jump = 0.0, max_kappa = 0.0;
        for (double s = ds; s <= path.length(); s += ds) {
          const double k0 = path.at(s - ds).kappa, k1 = path.at(s).kappa;
          max_jump = std::max(max_jump, std::fabs(k1 - k0));
          max_rate = std::max(max_rate, std::fabs(path.at(s).dkappa));
          max_kappa = std::max(max_kappa, std::fabs(k1));
        }
        if (m == Manoeuvre::kStraight) {
          CHECK(max_kappa < 0.02);  // the track's straight on is a line or a gentle S
          continue;
        }
        // Continuous: the curvature moves by no more than the rate bound over one sample.
        CHECK(max_jump <= max_rate * ds + 1e-6);
        if (layout == 0) {
          // The default map: every turn keeps the bound; the radii come from the lane geometry:
          // a right turn concentric with the curb fillet (radius 1.5 lane widths), a left turn
          // left_turn_past_centre beyond the intersection's centre, within the Zoe's steering
          // (radius >= 3.87 m).
          // (where the sweep is too short for the bound: two clothoids, rate kappa^2 / sweep; the
          // table samples the peak within 1 %)
          CHECK(max_rate <= std::max(spec.turn_curvature_rate, 1.01 * max_kappa * max_kappa / (0.5 * kPi)) + 1e-6);
          if (m == Manoeuvre::kRight) CHECK(1.0 / max_kappa == Approx(1.5 * spec.lane_width).margin(0.05));
          double centre = 1e9;
          for (double s = 0.0; s <= path.length(); s += ds) centre = std::min(centre, Vec2(path.at(s).x, path.at(s).y).norm());
          if (m == Manoeuvre::kLeft) CHECK(centre == Approx(spec.left_turn_past_centre).margin(0.02));
          CHECK(max_kappa < std::tan(0.59) / 2.59);
        } else {
          CHECK(max_rate <= 0.12);
          CHECK(max_kappa < 0.35);
        }
        // The turn sweeps the heading change between the arms and ends on the exit lane's centre
        // line, parallel to it.
        const ArmSpec& out = spec.arms[x->exit_arm({arm, m})];
        const Vec2 ub(std::cos(out.heading), std::sin(out.heading)), nb(-ub.y(), ub.x());
        for (double s : {path.turn_end_s, path.turn_end_s + 5.0, path.length()}) {
          const PathPoint q = path.at(s);
          CHECK(Vec2(q.x, q.y).dot(nb) == Approx(-0.5 * spec.lane_width).margin(2e-3));
          CHECK(std::fabs(wrap_angle(q.yaw - out.heading)) < 1e-3);
          CHECK(std::fabs(q.kappa) <= max_rate * ds + 1e-9);  // the table's last sample of the ramp
        }
        const ArmSpec& in = spec.arms[arm];
        const Vec2 ua(std::cos(in.heading), std::sin(in.heading)), na(-ua.y(), ua.x());
        const PathPoint q0 = path.at(path.turn_begin_s);
        CHECK(Vec2(q0.x, q0.y).dot(na) == Approx(0.5 * spec.lane_width).margin(1e-6));
        // The lateral-offset strategies keep the curvature continuous: the curvature of the
        // curve at constant offset d, kappa / (1 - kappa d), moves at most at the rate scaled by
        // 1 / (1 - |kappa| |d|)^2 over the samples.
        for (double d : {-0.6, 0.6}) {
          double jump = 0.0;
          for (double s = path.turn_begin_s; s <= path.turn_end_s + ds; s += ds) {
            const double k0 = path.at(s - ds).kappa, k1 = path.at(s).kappa;
            jump = std::max(jump, std::fabs(k1 / (1.0 - k1 * d) - k0 / (1.0 - k0 * d)));
          }
          const double amp = 1.0 / ((1.0 - max_kappa * 0.6) * (1.0 - max_kappa * 0.6));
          CHECK(jump <= amp * max_rate * ds + 1e-6);
        }
      }
  }
}

TEST_CASE("point(s, d): Frenet -> world, inverse of project, perpendicular, left positive", "[geometry][paths]") {
  auto x = Intersection::create(IntersectionSpec{});
  REQUIRE(x.ok());
  auto p = x->reference_path({0, Manoeuvre::kLeft});
  REQUIRE(p.ok());
  const ReferencePath& path = p.value();
  // d = 0 is the path itself.
  for (double s : {-5.0, 0.0, 12.3, path.turn_begin_s, path.center_s, path.length(), path.length() + 4.0}) {
    const PathPoint q = path.at(s);
    CHECK(path.point(s, 0.0).x() == q.x);
    CHECK(path.point(s, 0.0).y() == q.y);
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> S(1.0, path.length() - 1.0), D(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double s = S(rng), d = D(rng);
    const Vec2 w = path.point(s, d);
    const PathPoint q = path.at(s);
    CAPTURE(s, d);
    // |offset| = |d|, perpendicular to the heading, on the left for d > 0 (cross product > 0).
    const Vec2 off(w.x() - q.x, w.y() - q.y);
    CHECK(off.norm() == Approx(std::fabs(d)).margin(1e-12));
    CHECK(off.x() * std::cos(q.yaw) + off.y() * std::sin(q.yaw) == Approx(0.0).margin(1e-12));
    const double cross = std::cos(q.yaw) * off.y() - std::sin(q.yaw) * off.x();
    CHECK(cross == Approx(d).margin(1e-12));
    // Map matching inverts it (the radius of the turn is far larger than |d|).
    const auto pr = path.project(w);
    CHECK(pr.s == Approx(s).margin(0.02));
    CHECK(pr.lateral == Approx(d).margin(0.01));
  }
  // Beyond the end: along the straight continuation of the last heading.
  const PathPoint end = path.at(path.length());
  const Vec2 past = path.point(path.length() + 10.0, 0.5);
  CHECK(past.x() == Approx(end.x + 10.0 * std::cos(end.yaw) - 0.5 * std::sin(end.yaw)).margin(1e-3));
  CHECK(past.y() == Approx(end.y + 10.0 * std::sin(end.yaw) + 0.5 * std::cos(end.yaw)).margin(1e-3));
}

TEST_CASE("road margin: raster agrees with the exact polygon distance", "[geometry]") {
  auto x = Intersection::create(IntersectionSpec{});
  REQUIRE(x.ok());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-25.0, 25.0);
  double max_err = 0.0;
  int inside = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec2 p(U(rng), U(rng));
    const double exact = x->road_margin_exact(p), fast = x->road_margin(p);
    if (std::fabs(exact) > 0.05) REQUIRE((exact > 0) == (fast > 0));
    max_err = std::max(max_err, std::fabs(exact - fast));
    inside += exact > 0;
  }
  CHECK(inside > 2000);
  CHECK(max_err < 0.05);  // bilinear interpolation of a 0.1 m raster near the polygon's corners
  CHECK(x->on_road(Vec2(0, 0)));
  CHECK_FALSE(x->on_road(Vec2(20, 0)));  // between the NE and SE arms, off the road
}

TEST_CASE("intersection: bad input is rejected with a message", "[geometry][bad-input]") {
  IntersectionSpec s;
  s.lane_width = std::nan("");
  CHECK(Intersection::create(s).error().code == Errc::kNonFinite);
  s.lane_width = -1.0;
  CHECK(Intersection::create(s).error().code == Errc::kNonPositive);
  s.lane_width = 0.0;
  CHECK(Intersection::create(s).error().code == Errc::kNonPositive);
  s = IntersectionSpec{};
  s.arms[2].length = 3.0;
  auto e = Intersection::create(s);
  CHECK(e.error().code == Errc::kOutOfRange);
  CHECK(e.error().message.find("arms[2]") != std::string::npos);
  s = IntersectionSpec{};
  s.arms[1].heading = s.arms[0].heading + 0.1;  // arms overlapping
  CHECK_FALSE(Intersection::create(s).ok());
  s = IntersectionSpec{};
  s.arms[3].heading = INFINITY;
  CHECK(Intersection::create(s).error().code == Errc::kNonFinite);
  auto ok = Intersection::create(IntersectionSpec{});
  CHECK_FALSE(ok->reference_path({7, Manoeuvre::kLeft}).ok());
}

TEST_CASE("the paper's opposite left turns meet in a conflict zone near the centre", "[geometry]") {
  auto x = Intersection::create(IntersectionSpec{});
  auto ego = x->reference_path({kArmNorthEast, Manoeuvre::kLeft});
  auto opp = x->reference_path({kArmSouthWest, Manoeuvre::kLeft});
  const ConflictZone z = x->conflict_zone(ego.value(), 1.4, opp.value(), 1.4);
  REQUIRE(z.exists);
  CHECK(z.a_enter < ego->center_s);
  CHECK(z.a_exit > ego->center_s);
  CHECK(z.point.norm() < 3.0);
  // Right turns on opposite corners never meet; a left turn and the opposite right turn merge.
  auto ego_right = x->reference_path({kArmNorthEast, Manoeuvre::kRight});
  auto opp_right = x->reference_path({kArmSouthWest, Manoeuvre::kRight});
  CHECK_FALSE(x->conflict_zone(ego_right.value(), 1.0, opp_right.value(), 1.0).exists);
  CHECK(x->conflict_zone(ego.value(), 1.0, opp_right.value(), 1.0).exists);
}
