// The fallback: a jerk-limited stop (-2.5 m/s^2 at -1.5 m/s^3 by default) that ends at rest with
// a = 0, along the lane when known.
#include "fallback.hpp"

#include <gnep/geometry/intersection.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

using namespace gnep;
using namespace gnep::lcmd;

namespace {
void check_profile(const PlanTrajectory& p, const StopProfile& sp, double v0) {
  REQUIRE(p.num_points >= 2);
  CHECK(p.points[0].v == Approx(v0));
  const PlanPoint& last = p.points[static_cast<std::size_t>(p.num_points - 1)];
  CHECK(last.v == 0.0);
  CHECK(last.a == 0.0);
  for (int i = 1; i < p.num_points; ++i) {
    const PlanPoint& a = p.points[static_cast<std::size_t>(i - 1)];
    const PlanPoint& b = p.points[static_cast<std::size_t>(i)];
    CHECK(b.t == Approx(a.t + sp.dt));
    CHECK(b.v <= a.v + 1e-12);                             // never speeds up
    CHECK(b.a >= -sp.decel - 1e-9);                        // deceleration bound
    CHECK(std::fabs(b.a - a.a) <= sp.jerk * sp.dt + 1e-4);  // jerk bound (sampled; 1e-4: the ease-out switch)
    CHECK(b.s >= a.s - 1e-12);
  }
}
}  // namespace

TEST_CASE("the stop is jerk-limited and ends at rest", "[lcm][fallback]") {
  const StopProfile sp;  // Autoware's defaults
  CHECK(sp.decel == 2.5);
  CHECK(sp.jerk == 1.5);
  for (double v0 : {0.0, 0.5, 3.0, 7.0, 13.9}) {
    DYNAMIC_SECTION("v0 = " << v0) {
      auto p = std::make_unique<PlanTrajectory>();
      make_stop_trajectory(EgoKinematics{1.0, 2.0, 0.3, v0, 0.0}, nullptr, 0.0, 0.0, sp, *p);
      check_profile(*p, sp, v0);
      if (v0 >= 7.0) {
        double min_a = 0.0;
        for (int i = 0; i < p->num_points; ++i) min_a = std::min(min_a, p->points[static_cast<std::size_t>(i)].a);
        CHECK(min_a == Approx(-2.5).margin(1e-6));  // reaches the full deceleration
      }
      // Straight along the heading.
      const PlanPoint& last = p->points[static_cast<std::size_t>(p->num_points - 1)];
      CHECK(last.x == Approx(1.0 + last.s * std::cos(0.3)));
      CHECK(last.y == Approx(2.0 + last.s * std::sin(0.3)));
    }
  }
}

TEST_CASE("an accelerating car first ramps its acceleration down", "[lcm][fallback]") {
  const StopProfile sp;
  auto p = std::make_unique<PlanTrajectory>();
  make_stop_trajectory(EgoKinematics{0, 0, 0, 8.0, 1.5}, nullptr, 0.0, 0.0, sp, *p);
  CHECK(p->points[0].a == 0.0);  // a positive acceleration is dropped at once, never continued
  check_profile(*p, sp, 8.0);
  // Stopping distance of the profile: about v^2 / (2 d) + the jerk ramps; bounded well.
  const double s_end = p->points[static_cast<std::size_t>(p->num_points - 1)].s;
  CHECK(s_end > 8.0 * 8.0 / (2.0 * 2.5));
  CHECK(s_end < 8.0 * 8.0 / (2.0 * 2.5) + 8.0 * 2.5 / 1.5);
}

TEST_CASE("with a lane the stop follows it", "[lcm][fallback]") {
  const Intersection map = Intersection::create(IntersectionSpec{}).value();
  const ReferencePath path = map.reference_path(Route{0, Manoeuvre::kLeft}).value();
  const double s0 = path.turn_begin_s;
  const PathPoint p0 = path.at(s0);
  auto p = std::make_unique<PlanTrajectory>();
  make_stop_trajectory(EgoKinematics{p0.x, p0.y, p0.yaw, 6.0, 0.0}, &path, s0, 0.0, StopProfile{}, *p);
  for (int i = 0; i < p->num_points; ++i) {
    const PlanPoint& q = p->points[static_cast<std::size_t>(i)];
    const ReferencePath::Projection pr = path.project(Vec2(q.x, q.y));
    CHECK(std::fabs(pr.lateral) < 0.02);
    CHECK(map.on_road(Vec2(q.x, q.y)));
  }
  CHECK(std::fabs(p->points[static_cast<std::size_t>(p->num_points - 1)].kappa) > 0.0);  // in the turn
}

TEST_CASE("custom deceleration and jerk are honoured", "[lcm][fallback]") {
  StopProfile sp;
  sp.decel = 4.0;
  sp.jerk = 3.0;
  auto p = std::make_unique<PlanTrajectory>();
  make_stop_trajectory(EgoKinematics{0, 0, 0, 10.0, 0.0}, nullptr, 0.0, 0.0, sp, *p);
  check_profile(*p, sp, 10.0);
}
